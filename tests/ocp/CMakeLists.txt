ppfc_add_test(test_ocp SOURCES test_ocp.cpp test_tool_residual.cpp test_unbiased_terms.cpp
  test_ocp_limits.cpp test_ocp_memory.cpp
  LIBS ppfc::control ppfc::problems ppfc::solvers ppfc::kinematics ppfc::testing)
# Replaces the global allocation functions (ppfc/testing/allocation_counter.hpp): its own
# executable.
ppfc_add_test(test_ocp_alloc SOURCES test_ocp_alloc.cpp
  LIBS ppfc::problems ppfc::kinematics ppfc::testing)
