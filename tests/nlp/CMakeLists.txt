# Unit tests of the NLP formulation layer (ppfc::nlp only).
ppfc_add_test(ppfc_nlp_tests
  SOURCES
    test_tutorial.cpp
    test_composite_problem.cpp
    test_least_squares.cpp
    test_autodiff.cpp
    test_derivative_checker.cpp
  LIBS ppfc::nlp)

# Its own executable: it replaces the global allocation functions to count them
# (ppfc/testing/allocation_counter.hpp).
ppfc_add_test(ppfc_nlp_alloc_tests
  SOURCES test_no_allocation.cpp
  LIBS ppfc::nlp ppfc::testing)
