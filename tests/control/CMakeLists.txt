ppfc_add_test(test_controller SOURCES test_controller.cpp LIBS ppfc::control ppfc::problems ppfc::solvers)
target_include_directories(test_controller PRIVATE ${PROJECT_SOURCE_DIR}/tests/ocp)
