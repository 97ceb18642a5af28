# Hock-Schittkowski problems: derivatives of every problem, and Ipopt on every problem
# (exact and limited-memory Hessians) against the published optimal values.
ppfc_add_test(ppfc_hs_tests
  SOURCES test_hs_problems.cpp test_hs_ipopt.cpp
  LIBS ppfc::testing ppfc::solvers ppfc::nlp)
