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
