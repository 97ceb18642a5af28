ppfc_add_test(test_ocp SOURCES test_ocp.cpp LIBS ppfc::problems ppfc::solvers ppfc::kinematics)
