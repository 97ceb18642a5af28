ppfc_add_test(test_ipopt_solver SOURCES test_ipopt_solver.cpp LIBS ppfc::solvers ppfc::nlp)
