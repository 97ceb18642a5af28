ppfc_add_test(test_ocp SOURCES test_ocp.cpp test_tool_residual.cpp test_ocp_limits.cpp
  LIBS ppfc::control ppfc::problems ppfc::solvers ppfc::kinematics ppfc::testing)
