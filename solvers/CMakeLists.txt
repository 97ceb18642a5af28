# ppfc::solvers — the solver interface, the Ipopt adapter and the gradient-projection SQP.
file(GLOB_RECURSE PPFC_SOLVERS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
ppfc_add_library(solvers
  SOURCES ${PPFC_SOLVERS_SOURCES}
  PUBLIC_DEPS ppfc::nlp
  PRIVATE_DEPS ppfc_dep::ipopt ppfc_dep::cholmod)
