ppfc_add_test(test_controller SOURCES test_controller.cpp
  LIBS ppfc::control ppfc::problems ppfc::solvers ppfc::testing)
ppfc_add_test(test_joint_limits SOURCES test_joint_limits.cpp
  LIBS ppfc::control ppfc::kinematics)
ppfc_add_test(test_jerk_limits SOURCES test_jerk_limits.cpp LIBS ppfc::control)
ppfc_add_test(test_external_registry SOURCES test_external_registry.cpp LIBS ppfc::control)
# Replaces the global allocation functions (ppfc/testing/allocation_counter.hpp): its own
# executable.
ppfc_add_test(test_rti SOURCES test_rti.cpp LIBS ppfc::control ppfc::problems ppfc::solvers ppfc::testing)
