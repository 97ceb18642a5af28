# ppfc::control — Algorithm 2 (OcpDriver), the closed-loop controllers: the PPFC (Fig. 4
# blocks a-d), the external controllers of the decoupled DoF, and the trajectory-tracking
# baseline. It sees the solver contract only (nlp/); which backend runs is the caller's.
file(GLOB_RECURSE PPFC_CONTROL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
ppfc_add_library(control
  SOURCES ${PPFC_CONTROL_SOURCES}
  PUBLIC_DEPS ppfc::problems ppfc::kinematics ppfc::nlp)
