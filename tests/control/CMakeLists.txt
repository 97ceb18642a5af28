ppfc_add_test(test_controller SOURCES test_controller.cpp
  LIBS ppfc::control ppfc::problems ppfc::solvers ppfc::testing)
