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
