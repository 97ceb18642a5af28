# Project-wide warning flags and the sanitizer switch, applied through an interface
# target so that only ppfc's own code (never system headers) is held to -Werror.
add_library(ppfc_warnings INTERFACE)
target_compile_options(ppfc_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast -Wcast-align
  -Woverloaded-virtual -Wnull-dereference -Wimplicit-fallthrough)
if(PPFC_WERROR)
  target_compile_options(ppfc_warnings INTERFACE -Werror)
endif()
if(PPFC_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC's -Wmaybe-uninitialized misfires inside Eigen's LLT under -fsanitize at -O1
  # (seen in solvers/src/gpsqp); the sanitizers themselves check real uses.
  target_compile_options(ppfc_warnings INTERFACE -Wno-maybe-uninitialized)
endif()
install(TARGETS ppfc_warnings EXPORT ppfcTargets)

if(PPFC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(PPFC_FUZZ)
  # libFuzzer's coverage instrumentation in every object, so that the fuzz targets (linked
  # with -fsanitize=fuzzer, fuzz/) see the libraries' edges; elsewhere the sanitizer
  # runtime supplies the coverage callbacks.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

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
  if(PPFC_SANITIZE)
    # Consumers of an instrumented build (the installed-package test) must link the
    # sanitizer runtimes too.
    target_link_options(ppfc_${area} INTERFACE -fsanitize=address,undefined)
  endif()
  install(TARGETS ppfc_${area} EXPORT ppfcTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()
