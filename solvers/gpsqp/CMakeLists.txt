# ppfc::gpsqp — the gradient-projection SQP backend of the solver contract
# (docs/gpsqp.md).
file(GLOB PPFC_GPSQP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
ppfc_add_library(gpsqp
  SOURCES ${PPFC_GPSQP_SOURCES}
  PUBLIC_DEPS ppfc::nlp
  PRIVATE_DEPS ppfc_dep::cholmod)
ppfc_add_backend(gpsqp ppfc_gpsqp_registered)
