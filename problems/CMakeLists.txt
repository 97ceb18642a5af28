# ppfc::problems — the path and Algorithm 1, the PPFC OCP (condensed / sparse), its
# stage residuals and cost terms. Depends on nlp/ and kinematics/ only: solving (and
# Algorithm 2, which needs a solver) is control/'s.
file(GLOB_RECURSE PPFC_PROBLEMS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
ppfc_add_library(problems SOURCES ${PPFC_PROBLEMS_SOURCES}
  PUBLIC_DEPS ppfc::nlp ppfc::kinematics Eigen3::Eigen)
