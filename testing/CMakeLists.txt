# ppfc::testing — what tests/ and bench/ share and the library does not ship: the
# Hock-Schittkowski problems, the OCP fixture (the printing Panda, the cylinder raster,
# evaluation points), the QP test problems, the allocation counter and the HS solve
# harness (GoogleTest, header-only). Built only with the tests or the benchmarks, never
# installed or exported.
file(GLOB_RECURSE PPFC_TESTING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(ppfc_testing STATIC ${PPFC_TESTING_SOURCES})
add_library(ppfc::testing ALIAS ppfc_testing)
target_include_directories(ppfc_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ppfc_testing
  PUBLIC ppfc::problems ppfc::nlp ppfc::kinematics Eigen3::Eigen
  PRIVATE ppfc_warnings)
