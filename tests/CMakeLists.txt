# Every tests/test_*.c is one cmocka executable and one CTest test.
set(WRSIM_TESTS_ONLY "" CACHE STRING "Build only these tests (developer use)")
if(WRSIM_TESTS_ONLY)
  set(WRSIM_TESTS "")
  foreach(t ${WRSIM_TESTS_ONLY})
    list(APPEND WRSIM_TESTS ${CMAKE_CURRENT_SOURCE_DIR}/${t}.c)
  endforeach()
else()
  file(GLOB WRSIM_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.c)
endif()
foreach(t ${WRSIM_TESTS})
  get_filename_component(n ${t} NAME_WE)
  add_executable(${n} ${t})
  target_include_directories(${n} PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${n} PRIVATE WRSIM_DATA_DIR="${CMAKE_SOURCE_DIR}/data"
                             WRSIM_INSTALL_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/wrsim"
                             WRSIM_CLI="$<TARGET_FILE:wrsim_cli>" WRSIM_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  target_link_libraries(${n} PRIVATE wrsim cmocka)
  add_dependencies(${n} wrsim_cli)
  add_test(NAME ${n} COMMAND ${n})
  set_tests_properties(${n} PROPERTIES TIMEOUT 600 ENVIRONMENT "OMP_NUM_THREADS=2")
endforeach()
# CLI tests are shell scripts tests/cli_*.sh, run with the built wrsim.
file(GLOB WRSIM_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli_*.sh)
foreach(t ${WRSIM_CLI_TESTS})
  get_filename_component(n ${t} NAME_WE)
  add_test(NAME ${n} COMMAND bash ${t} $<TARGET_FILE:wrsim_cli> ${CMAKE_SOURCE_DIR})
  set_tests_properties(${n} PROPERTIES TIMEOUT 900)
endforeach()
# wrsim batch over 2 MPI ranks (when built with MPI).
if(WRSIM_MPIEXEC)
  add_test(NAME mpi_batch COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi_batch.sh
           $<TARGET_FILE:wrsim_cli> ${CMAKE_SOURCE_DIR} ${WRSIM_MPIEXEC})
  # Open MPI's own allocations live until exit: no leak report for this test's processes
  set_tests_properties(mpi_batch PROPERTIES TIMEOUT 300
                       ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:exitcode=86")
endif()
# Public headers as C++ (issue 10): the test cxx_headers compiles every include/wrsim/*.h and
# wrsim.h alone (twice, for the include guard) with the C++ compiler, -Wall -Wextra -pedantic
# -Werror; it is a test rather than part of the build so that a header that is not yet
# C++-clean fails a test and not everybody's build. cxx_api runs a C++ program over the API.
enable_language(CXX)
file(GLOB WRSIM_PUBLIC_HEADERS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/include/wrsim/*.h)
list(APPEND WRSIM_PUBLIC_HEADERS ${CMAKE_SOURCE_DIR}/include/wrsim.h)
set(_cxx_sources "")
foreach(h ${WRSIM_PUBLIC_HEADERS})
  get_filename_component(n ${h} NAME_WE)
  set(_cpp ${CMAKE_CURRENT_BINARY_DIR}/cxx_headers/${n}_h.cpp)
  file(CONFIGURE OUTPUT ${_cpp} CONTENT "#include \"${h}\"\n#include \"${h}\"\n")
  list(APPEND _cxx_sources ${_cpp})
endforeach()
add_library(cxx_headers OBJECT EXCLUDE_FROM_ALL ${_cxx_sources})
target_compile_options(cxx_headers PRIVATE -std=c++11 -Wall -Wextra -pedantic -Werror)
target_include_directories(cxx_headers PRIVATE ${CMAKE_SOURCE_DIR}/include)
add_executable(test_cxx_api ${CMAKE_SOURCE_DIR}/examples/cxx_api.cpp)
target_compile_options(test_cxx_api PRIVATE -Wall -Wextra -pedantic -Werror)
target_link_libraries(test_cxx_api PRIVATE wrsim)
add_test(NAME cxx_headers COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target cxx_headers)
add_test(NAME cxx_api COMMAND test_cxx_api)
set_tests_properties(cxx_api PROPERTIES PASS_REGULAR_EXPRESSION "u0_m 4.14445")
# The contact law's fields are read only in src/contact/ (getters elsewhere).
add_test(NAME contact_opaque COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/contact_opaque.sh ${CMAKE_SOURCE_DIR})
# Module boundaries (cmake/modules.cmake): src/ includes match the declared graph; each check
# fails on a broken copy; the build's include roots reject an undeclared internal header.
add_test(NAME module_graph COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/modules.sh ${CMAKE_SOURCE_DIR})
add_test(NAME module_graph_selftest COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/modules.sh --selftest
                                            ${CMAKE_SOURCE_DIR})
if(TARGET wrsim_system AND TARGET wrsim_fit AND TARGET wrsim_model)
  add_test(NAME module_include_enforced COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/modules.sh --compile
           ${CMAKE_C_COMPILER} "$<TARGET_PROPERTY:wrsim_system,INCLUDE_DIRECTORIES>" ${CMAKE_SOURCE_DIR})
endif()
if(NOT WRSIM_MODULES) # docs/architecture.md's "calls into" column against the objects (nm)
  add_test(NAME module_calls_doc COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/modules.sh --calls
           ${CMAKE_BINARY_DIR}/CMakeFiles ${CMAKE_SOURCE_DIR})
endif()
# The CLI uses the public API only: its includes, and the symbols it takes from the library all
# exported by libwrsim.so (docs/architecture.md "The CLI").
if(TARGET wrsim_shared AND NOT WRSIM_MODULES)
  add_test(NAME cli_public_only COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/modules.sh --cli
           ${CMAKE_BINARY_DIR}/CMakeFiles $<TARGET_FILE:wrsim_shared> ${CMAKE_C_COMPILER}
           ${CMAKE_SOURCE_DIR})
endif()
# Every WR_API declaration exported from libwrsim.so, every public function marked WR_API.
if(TARGET wrsim_shared)
  add_test(NAME exports COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/exports.sh ${CMAKE_SOURCE_DIR}
                                     $<TARGET_FILE:wrsim_shared>)
endif()
# The Python package needs Debian's python3 (python3-numpy, python3-pytest), which may not be
# the first python3 on PATH.
find_program(WRSIM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(WRSIM_PYTHON3 python3)
# Not under the sanitizers: the install test builds its own Release tree, and python3 cannot
# load an ASan-instrumented libwrsim.so without preloading the runtime.
if(NOT WRSIM_SANITIZE)
  # Install into a scratch prefix; build and run examples/ against it; pip-install python/
  # into a scratch venv and run its tests against the installed library.
  add_test(NAME install COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install.sh ${CMAKE_SOURCE_DIR}
                                     ${CMAKE_BINARY_DIR}/install-test ${WRSIM_PYTHON3})
  set_tests_properties(install PROPERTIES TIMEOUT 600 ENVIRONMENT "OMP_NUM_THREADS=2")
  # python/ against the build tree's libwrsim.so and wrsim.
  add_test(NAME python COMMAND ${WRSIM_PYTHON3} -m pytest -q -p no:cacheprovider
                               ${CMAKE_SOURCE_DIR}/python/tests)
  set_tests_properties(python PROPERTIES TIMEOUT 300 ENVIRONMENT
    "OMP_NUM_THREADS=2;PYTHONPATH=${CMAKE_SOURCE_DIR}/python;WRSIM_LIBRARY=$<TARGET_FILE:wrsim_shared>;WRSIM_CLI=$<TARGET_FILE:wrsim_cli>;WRSIM_DATA=${CMAKE_SOURCE_DIR}/data")
  # The tour notebook (python/examples/tour.ipynb) executed cell by cell: any error fails
  # (Debian jupyter-nbconvert and python3-ipykernel, installed by scripts/install-deps.sh).
  add_test(NAME python_notebook COMMAND ${WRSIM_PYTHON3} -m nbconvert --to notebook --execute
                                        --ExecutePreprocessor.timeout=600
                                        --output-dir ${CMAKE_CURRENT_BINARY_DIR}/notebook
                                        ${CMAKE_SOURCE_DIR}/python/examples/tour.ipynb)
  set_tests_properties(python_notebook PROPERTIES TIMEOUT 600 ENVIRONMENT
    "OMP_NUM_THREADS=2;PYTHONPATH=${CMAKE_SOURCE_DIR}/python;WRSIM_LIBRARY=$<TARGET_FILE:wrsim_shared>;WRSIM_DATA=${CMAKE_SOURCE_DIR}/data")
endif()
