# libwrsim as an installable C library (issue 10, part 4).
#
# Two libraries from one set of objects (the module OBJECT libraries, cmake/modules.cmake): the static libwrsim.a (target `wrsim`, which the CLI,
# the tests and the benchmarks link, so they see every symbol) and the shared libwrsim.so
# (target `wrsim_shared`). Both are compiled with -fvisibility=hidden: only what a public
# header marks WR_API is exported from the shared library.
#
# `cmake --install` (or `make install PREFIX=...`) installs the libraries, include/wrsim.h and
# include/wrsim/*.h, the `wrsim` program, data/ as share/wrsim, the man page, wrsim.pc
# (pkg-config) and the CMake package (find_package(wrsim): wrsim::wrsim is the shared library,
# wrsim::wrsim_static the static one).

# One version: project(VERSION) must equal WRSIM_VERSION in wrsim/common.h.
file(STRINGS ${CMAKE_SOURCE_DIR}/include/wrsim/common.h _wr_v REGEX "^#define WRSIM_VERSION ")
string(REGEX MATCH "\"([^\"]*)\"" _wr_m "${_wr_v}")
if(NOT CMAKE_MATCH_1 STREQUAL PROJECT_VERSION)
  message(FATAL_ERROR "WRSIM_VERSION in include/wrsim/common.h is '${CMAKE_MATCH_1}', "
                      "project(VERSION) is '${PROJECT_VERSION}': make them agree")
endif()
# While the major version is 0 any minor release may change the ABI, so the SONAME carries
# major.minor (libwrsim.so.0.1); from 1.0 on it is the major version alone.
if(PROJECT_VERSION_MAJOR EQUAL 0)
  set(WRSIM_SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
else()
  set(WRSIM_SOVERSION ${PROJECT_VERSION_MAJOR})
endif()

set_target_properties(wrsim PROPERTIES POSITION_INDEPENDENT_CODE ON C_VISIBILITY_PRESET hidden
                      VISIBILITY_INLINES_HIDDEN ON EXPORT_NAME wrsim_static)

option(WRSIM_BUILD_SHARED "Build the shared library libwrsim.so beside libwrsim.a" ON)
set(_wr_install_targets wrsim wrsim_cli)
if(WRSIM_BUILD_SHARED)
  add_library(wrsim_shared SHARED ${WRSIM_MODULE_OBJECTS})
  get_target_property(_wr_libs wrsim LINK_LIBRARIES)
  target_link_libraries(wrsim_shared PRIVATE ${_wr_libs})
  target_include_directories(wrsim_shared PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include>
                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  set_target_properties(wrsim_shared PROPERTIES OUTPUT_NAME wrsim EXPORT_NAME wrsim
                        VERSION ${PROJECT_VERSION} SOVERSION ${WRSIM_SOVERSION})
  # Refuse undefined symbols at link time (a missing dependency shows here, not in a user's link).
  target_link_options(wrsim_shared PRIVATE "LINKER:--no-undefined")
  list(APPEND _wr_install_targets wrsim_shared)
endif()
target_include_directories(wrsim INTERFACE $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)

install(TARGETS ${_wr_install_targets} EXPORT wrsimTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${CMAKE_SOURCE_DIR}/include/wrsim.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${CMAKE_SOURCE_DIR}/include/wrsim DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.h")
install(DIRECTORY ${CMAKE_SOURCE_DIR}/data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/wrsim)
install(FILES ${CMAKE_SOURCE_DIR}/LICENSE DESTINATION ${CMAKE_INSTALL_DOCDIR})

# pkg-config: `pkg-config --cflags --libs wrsim` (shared), `--static` adds the dependencies.
string(REPLACE ";" " -l" _wr_omp "-l${OpenMP_C_LIB_NAMES}")
set(WRSIM_PC_LIBS_PRIVATE "${_wr_omp} -lm")
configure_file(${CMAKE_SOURCE_DIR}/cmake/wrsim.pc.in ${CMAKE_BINARY_DIR}/wrsim.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/wrsim.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# CMake package.
include(CMakePackageConfigHelpers)
set(WRSIM_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/wrsim)
install(EXPORT wrsimTargets NAMESPACE wrsim:: DESTINATION ${WRSIM_CMAKE_DIR})
configure_package_config_file(${CMAKE_SOURCE_DIR}/cmake/wrsimConfig.cmake.in
                              ${CMAKE_BINARY_DIR}/wrsimConfig.cmake INSTALL_DESTINATION ${WRSIM_CMAKE_DIR}
                              PATH_VARS CMAKE_INSTALL_DATADIR)
# 0.x: only the same major.minor is compatible (as the SONAME says).
if(PROJECT_VERSION_MAJOR EQUAL 0)
  set(_wr_compat SameMinorVersion)
else()
  set(_wr_compat SameMajorVersion)
endif()
write_basic_package_version_file(${CMAKE_BINARY_DIR}/wrsimConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY ${_wr_compat})
install(FILES ${CMAKE_BINARY_DIR}/wrsimConfig.cmake ${CMAKE_BINARY_DIR}/wrsimConfigVersion.cmake
        DESTINATION ${WRSIM_CMAKE_DIR})

# Man pages wrsim(1) and wrsim-CMD(1), generated from the built program's --help by help2man
# (scripts/man.sh), so they cannot drift from the option tables.
find_program(WRSIM_HELP2MAN help2man)
if(WRSIM_HELP2MAN)
  add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/man/wrsim.1
                     COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/man.sh $<TARGET_FILE:wrsim_cli>
                             ${CMAKE_BINARY_DIR}/man ${PROJECT_VERSION}
                     DEPENDS wrsim_cli ${CMAKE_SOURCE_DIR}/scripts/man.sh
                     COMMENT "Man pages from wrsim --help (help2man)")
  add_custom_target(wrsim_man ALL DEPENDS ${CMAKE_BINARY_DIR}/man/wrsim.1)
  install(DIRECTORY ${CMAKE_BINARY_DIR}/man/ DESTINATION ${CMAKE_INSTALL_MANDIR}/man1
          FILES_MATCHING PATTERN "*.1" PATTERN "bin" EXCLUDE)
else()
  message(WARNING "help2man not found (Debian help2man): no man pages")
endif()
