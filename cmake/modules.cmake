# The library's modules (issue 10, part 3): one OBJECT library `wrsim_<module>` per src/<module>/,
# combined into libwrsim.a (target `wrsim`) and libwrsim.so (target `wrsim_shared`,
# cmake/install.cmake). docs/architecture.md has the module table.
#
# A module's internal headers (src/<module>/*.h) are included as "<module>/<name>.h". The include
# root that resolves "<module>/..." is ${CMAKE_BINARY_DIR}/modinc/<module>/, which holds only a
# link <module> -> src/<module>; a module sees its own root and the roots of the modules it
# declares in DEPS (target_link_libraries, which for OBJECT libraries passes on usage
# requirements only), no other. So an include of an undeclared module's internal header fails to
# compile ("No such file or directory"). Public headers (include/wrsim/*.h) are visible to all.
# tests/modules.sh (CTest `module_graph`) checks the same graph from the sources: no
# "../<module>/..." includes (which would bypass the include roots) and no stale DEPS.
#
# wr_module(<module> [PUBLIC_DEPS <module>...] [DEPS <module>...])
#   DEPS: modules whose internal headers this module's .c files include.
#   PUBLIC_DEPS: modules whose internal headers this module's own internal headers include
#   (passed on to whoever declares this module).
set(WRSIM_MODULE_OBJECTS "")
set(WRSIM_MODULE_TARGETS "")
add_library(wrsim_module_deps INTERFACE) # what every module compiles against
target_include_directories(wrsim_module_deps INTERFACE ${CMAKE_SOURCE_DIR}/include)
target_link_libraries(wrsim_module_deps INTERFACE PkgConfig::FFTW3 PkgConfig::LAPACKE PkgConfig::GSL
                      PkgConfig::CJSON ${BLAS_LIBRARIES} OpenMP::OpenMP_C m)
function(wr_module name)
  cmake_parse_arguments(PARSE_ARGV 1 WM "" "" "PUBLIC_DEPS;DEPS")
  if(WRSIM_MODULES AND NOT name IN_LIST WRSIM_MODULES)
    return()
  endif()
  file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/${name}/*.c)
  set(_root ${CMAKE_BINARY_DIR}/modinc/${name})
  file(MAKE_DIRECTORY ${_root})
  file(CREATE_LINK ${CMAKE_SOURCE_DIR}/src/${name} ${_root}/${name} SYMBOLIC)
  set(t wrsim_${name})
  add_library(${t} OBJECT ${_src})
  target_include_directories(${t} INTERFACE ${_root} PRIVATE ${_root})
  # OBJECT libraries "link" only for usage requirements: a declared module's include root.
  target_link_libraries(${t} PRIVATE wrsim_module_deps)
  foreach(d ${WM_PUBLIC_DEPS})
    target_link_libraries(${t} PUBLIC wrsim_${d})
  endforeach()
  foreach(d ${WM_DEPS})
    target_link_libraries(${t} PRIVATE wrsim_${d})
  endforeach()
  # Hidden visibility and PIC: the same objects go into libwrsim.a and libwrsim.so.
  set_target_properties(${t} PROPERTIES POSITION_INDEPENDENT_CODE ON C_VISIBILITY_PRESET hidden
                        VISIBILITY_INLINES_HIDDEN ON)
  set(WRSIM_MODULE_OBJECTS ${WRSIM_MODULE_OBJECTS} $<TARGET_OBJECTS:${t}> PARENT_SCOPE)
  set(WRSIM_MODULE_TARGETS ${WRSIM_MODULE_TARGETS} ${t} PARENT_SCOPE)
endfunction()

# The graph (keep docs/architecture.md in step; tests/modules.sh reads these lines).
wr_module(common)
wr_module(lti)
wr_module(contact)
wr_module(spectral)
wr_module(roughness PUBLIC_DEPS common)
wr_module(spectra   DEPS roughness)
wr_module(track     DEPS common)
wr_module(fit       DEPS common)
wr_module(sim)
wr_module(study     DEPS sim)
wr_module(system    DEPS fit)
wr_module(model     DEPS common study)
wr_module(noise)
wr_module(repro)
wr_module(api)
