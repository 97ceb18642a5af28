# How a ppfc library is declared, built and installed (one target per area).

# One export set per component (ppfc-<name>-targets.cmake), so that ppfcConfig.cmake can
# load just the components a consumer asks for, each after its own dependencies.
function(ppfc_install_component name target)
  install(TARGETS ${target} EXPORT ppfc_${name}_targets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(EXPORT ppfc_${name}_targets NAMESPACE ppfc:: FILE ppfc-${name}-targets.cmake
    DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ppfc)
endfunction()

# ppfc_add_library(<area> SOURCES ... DEPS ...): the library ppfc_<area>, alias
# ppfc::<area>, public headers in <area>/include, installed and exported.
function(ppfc_add_library area)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(ppfc_${area} ${ARG_SOURCES})
  add_library(ppfc::${area} ALIAS ppfc_${area})
  set_target_properties(ppfc_${area} PROPERTIES EXPORT_NAME ${area} POSITION_INDEPENDENT_CODE ON)
  target_include_directories(ppfc_${area} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(ppfc_${area} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS}
    $<BUILD_INTERFACE:ppfc_warnings>)
  # The public headers use C++20 (std::span, std::numbers, concepts): consumers must too.
  target_compile_features(ppfc_${area} PUBLIC cxx_std_20)
  if(PPFC_SANITIZE)
    # Consumers of an instrumented build (the installed-package test) must link the
    # sanitizer runtimes too.
    target_link_options(ppfc_${area} INTERFACE -fsanitize=address,undefined)
  endif()
  ppfc_install_component(${area} ppfc_${area})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()
