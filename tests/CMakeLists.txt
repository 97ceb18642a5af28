find_package(GTest REQUIRED)
include(GoogleTest)

# The shared reference folder exists only on the developers' machines and in CI; tests
# that use it skip with a message when it is absent (see tests/common/shared_dir.hpp).
get_filename_component(PPFC_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" ABSOLUTE)

# ppfc_add_test(<name> SOURCES ... LIBS ...): one GoogleTest executable, its cases
# registered with ctest individually.
function(ppfc_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gmock GTest::gtest_main ppfc_warnings)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
  target_compile_definitions(${name} PRIVATE
    PPFC_SHARED_DIR="${PPFC_SHARED_DIR}"
    PPFC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # Cases are listed when ctest starts (PRE_TEST), not right after linking: a listing run
  # during a parallel build can hit "Text file busy" on a just-written executable, and a
  # list taken at link time goes stale when a data file (the corpus manifest) changes.
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 120
    PROPERTIES TIMEOUT 600)
endfunction()

file(GLOB _areas LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${_areas})
  get_filename_component(_name ${dir} NAME)
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt AND NOT _name IN_LIST PPFC_SKIP_AREAS)
    add_subdirectory(${dir})
  endif()
endforeach()
