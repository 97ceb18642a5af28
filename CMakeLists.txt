cmake_minimum_required(VERSION 3.22)
project(ppfc VERSION 0.1.0 LANGUAGES CXX)

# ppfc: predictive path following control on surfaces.
# One library per top-level folder; dependency direction:
#   nlp <- solvers, nlp <- problems, kinematics <- problems, and the closed loop and
#   the programs (apps/) on top. See docs/architecture.md.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PPFC_WERROR "Treat compiler warnings as errors" ON)
option(PPFC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PPFC_BUILD_TESTS "Build the GoogleTest suite" ON)
option(PPFC_BUILD_BENCH "Build the Google Benchmark harness" ON)
option(PPFC_BUILD_APPS "Build the ppfc command-line program" ON)
# libFuzzer targets (fuzz/, docs/fuzzing.md): Clang only, on by default in the Clang
# sanitizer build (scripts/build.sh asan).
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang" AND PPFC_SANITIZE)
  set(_ppfc_fuzz_default ON)
else()
  set(_ppfc_fuzz_default OFF)
endif()
option(PPFC_FUZZ "Build the libFuzzer targets in fuzz/ (needs Clang and PPFC_SANITIZE)"
  ${_ppfc_fuzz_default})
if(PPFC_FUZZ AND NOT (CMAKE_CXX_COMPILER_ID STREQUAL "Clang" AND PPFC_SANITIZE))
  message(FATAL_ERROR "PPFC_FUZZ needs Clang and PPFC_SANITIZE=ON")
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(PpfcWarnings)
include(PpfcLibrary)
include(PpfcDependencies)
ppfc_find_all_dependencies()

# Areas in dependency order. PPFC_SKIP_AREAS (a developer's switch) leaves some out.
set(PPFC_SKIP_AREAS "" CACHE STRING "Areas not to build (e.g. one under construction)")
# testing/ (ppfc::testing: test problems and fixtures) only with the tests or benchmarks;
# it is not installed.
set(_ppfc_areas nlp kinematics solvers problems)
if(PPFC_BUILD_TESTS OR PPFC_BUILD_BENCH)
  list(APPEND _ppfc_areas testing)
endif()
list(APPEND _ppfc_areas control sim)
foreach(area ${_ppfc_areas})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt AND NOT area IN_LIST PPFC_SKIP_AREAS)
    add_subdirectory(${area})
  endif()
endforeach()
if(PPFC_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(PPFC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PPFC_BUILD_BENCH)
  add_subdirectory(bench)
endif()
# The Python module (PPFC_BUILD_PYTHON: on when Python and pybind11 are found, off under
# sanitizers; python/CMakeLists.txt).
add_subdirectory(python)
if(PPFC_FUZZ)
  enable_testing()
  add_subdirectory(fuzz)
endif()

# --- installation and the exported CMake package (find_package(ppfc)) -------------
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/ppfcConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/ppfcConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ppfc)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/ppfcConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES
  ${CMAKE_CURRENT_BINARY_DIR}/ppfcConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/ppfcConfigVersion.cmake
  cmake/PpfcDependencies.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ppfc)
