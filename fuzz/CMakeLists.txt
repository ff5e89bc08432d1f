# Fuzz targets (fuzz/README.md). Two ways in:
#  - as its own project with clang (`make fuzz`: cmake -S fuzz -B build-fuzz
#    -DCMAKE_C_COMPILER=clang): every target is a libFuzzer binary fuzz_<name> built with the
#    library's and the CLI's option parser's sources under -fsanitize=fuzzer,address,undefined;
#  - from the top-level build (add_subdirectory, any compiler): every target is linked with
#    replay_main.c as fuzz_replay_<name>, and the CTest fuzz_regress replays fuzz/regress/<name>
#    and fuzz/corpus/<name> through it (under ASan/UBSan in the sanitizer build).
cmake_minimum_required(VERSION 3.18)
set(WRSIM_FUZZ_TARGETS series_csv profile_csv wheel_modes_csv cnossos_table receptance_csv spectrum_csv spectrum_expr fit_json quantity
                       optlist case_ini batch_table batch_journal batch_msg impact_spec)
# these link the CLI's archive (cli/opt.c, cli/output.c, inih, the batch's table, journal and messages)
set(WRSIM_FUZZ_CLI_TARGETS quantity optlist case_ini batch_table batch_journal batch_msg impact_spec)
# The CLI's sources but main(), as an archive: the linker takes the option parser and only what it
# needs from the rest, so a new dependency of opt.c needs no change here.
file(GLOB WRSIM_FUZZ_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/../cli/*.c)
# not main() nor the batch's processes and MPI (its table, journal and messages are fuzzed)
list(FILTER WRSIM_FUZZ_CLI_SOURCES EXCLUDE REGEX "/(main|batch_(mpi|pool|group|case|results))\\.c$")
list(APPEND WRSIM_FUZZ_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cli_stubs.c)
file(GLOB _cmds CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/../cli/cmd_*.c)
set(WRSIM_FUZZ_COMMANDS "")
foreach(f ${_cmds})
  get_filename_component(n ${f} NAME_WE)
  string(REPLACE "cmd_" "" n ${n})
  string(APPEND WRSIM_FUZZ_COMMANDS "\"${n}\",")
endforeach()

if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  project(wrsim_fuzz LANGUAGES C)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "the libFuzzer build needs clang: -DCMAKE_C_COMPILER=clang")
  endif()
  set(CMAKE_C_STANDARD 11)
  set(CMAKE_C_EXTENSIONS ON)
  get_filename_component(WRSIM_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/.. ABSOLUTE)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
  pkg_check_modules(LAPACKE REQUIRED IMPORTED_TARGET lapacke)
  pkg_check_modules(INIH REQUIRED IMPORTED_TARGET inih)
  pkg_check_modules(CJSON REQUIRED IMPORTED_TARGET libcjson)
  pkg_check_modules(GSL REQUIRED IMPORTED_TARGET gsl)
  find_package(BLAS REQUIRED)
  find_package(ZLIB REQUIRED)             # the CLI archive: wrsim batch's journal CRC
  find_library(CSV_LIBRARY csv REQUIRED)  # and its case tables
  # The library's OpenMP pragmas are ignored here (one thread per fuzz process).
  set(SAN -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_compile_options(-g -O1 -Wall -Wno-unknown-pragmas ${SAN}
                      -include ${CMAKE_CURRENT_SOURCE_DIR}/clang_compat.h)
  add_compile_definitions(_GNU_SOURCE)
  file(GLOB_RECURSE LIB_SOURCES CONFIGURE_DEPENDS ${WRSIM_ROOT}/src/*.c)
  add_library(wrsim_fuzzlib STATIC ${LIB_SOURCES})
  target_compile_options(wrsim_fuzzlib PRIVATE -fsanitize=fuzzer-no-link)
  target_include_directories(wrsim_fuzzlib PUBLIC ${WRSIM_ROOT}/include PRIVATE ${WRSIM_ROOT}/src)
  target_compile_definitions(wrsim_fuzzlib PRIVATE WRSIM_DATA_DIR="${WRSIM_ROOT}/data")
  target_link_libraries(wrsim_fuzzlib PUBLIC PkgConfig::FFTW3 PkgConfig::LAPACKE PkgConfig::GSL
                        PkgConfig::CJSON ${BLAS_LIBRARIES} m)
  add_library(wrsim_fuzzcli STATIC ${WRSIM_FUZZ_CLI_SOURCES})
  target_compile_options(wrsim_fuzzcli PRIVATE -fsanitize=fuzzer-no-link)
  target_include_directories(wrsim_fuzzcli PRIVATE ${WRSIM_ROOT}/cli)
  target_compile_definitions(wrsim_fuzzcli PRIVATE WRSIM_DATA_DIR="${WRSIM_ROOT}/data"
                             WRSIM_FUZZ_COMMANDS=${WRSIM_FUZZ_COMMANDS})
  target_link_libraries(wrsim_fuzzcli PUBLIC wrsim_fuzzlib PkgConfig::INIH PkgConfig::CJSON ${CSV_LIBRARY} ZLIB::ZLIB)
  add_custom_target(fuzz_targets)
  foreach(t ${WRSIM_FUZZ_TARGETS})
    add_executable(fuzz_${t} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${t}.c)
    if(t IN_LIST WRSIM_FUZZ_CLI_TARGETS)
      target_link_libraries(fuzz_${t} PRIVATE wrsim_fuzzcli)
    endif()
    target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer ${SAN})
    target_include_directories(fuzz_${t} PRIVATE ${WRSIM_ROOT}/cli)
    target_compile_definitions(fuzz_${t} PRIVATE WRSIM_DATA_DIR="${WRSIM_ROOT}/data")
    target_link_libraries(fuzz_${t} PRIVATE wrsim_fuzzlib PkgConfig::INIH)
    add_dependencies(fuzz_targets fuzz_${t})
  endforeach()
  return()
endif()

# Replay build, inside the top-level project: links the library target `wrsim`.
add_library(wrsim_replaycli STATIC ${WRSIM_FUZZ_CLI_SOURCES})
target_include_directories(wrsim_replaycli PRIVATE ${CMAKE_SOURCE_DIR}/cli)
target_compile_definitions(wrsim_replaycli PRIVATE WRSIM_DATA_DIR="${CMAKE_SOURCE_DIR}/data"
                           WRSIM_FUZZ_COMMANDS=${WRSIM_FUZZ_COMMANDS})
target_link_libraries(wrsim_replaycli PUBLIC wrsim PkgConfig::INIH PkgConfig::CJSON ${CSV_LIBRARY} ZLIB::ZLIB)
foreach(t ${WRSIM_FUZZ_TARGETS})
  add_executable(fuzz_replay_${t} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${t}.c
                 ${CMAKE_CURRENT_SOURCE_DIR}/replay_main.c)
  if(t IN_LIST WRSIM_FUZZ_CLI_TARGETS)
    target_link_libraries(fuzz_replay_${t} PRIVATE wrsim_replaycli)
  endif()
  target_include_directories(fuzz_replay_${t} PRIVATE ${CMAKE_SOURCE_DIR}/cli ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(fuzz_replay_${t} PRIVATE WRSIM_DATA_DIR="${CMAKE_SOURCE_DIR}/data"
                             _GNU_SOURCE)
  target_link_libraries(fuzz_replay_${t} PRIVATE wrsim PkgConfig::INIH)
endforeach()
add_test(NAME fuzz_regress
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/replay.sh ${CMAKE_CURRENT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR} ${WRSIM_FUZZ_TARGETS})
set_tests_properties(fuzz_regress PROPERTIES TIMEOUT 300)
