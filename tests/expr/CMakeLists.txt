# The expression layer (ppfc/nlp/expr.hpp, opti.hpp): derivatives of the compiled tapes
# against finite differences, exact sparsity, Opti, the HS problems written in the layer
# and solved by both solvers, the PPFC path terms through the layer against the
# hand-derived ones.
ppfc_add_test(ppfc_expr_tests
  SOURCES test_expr.cpp test_opti.cpp test_hs_opti.cpp test_tutorial_hs071.cpp
          test_expr_external.cpp test_expr_path_terms.cpp
  LIBS ppfc::nlp ppfc::problems ppfc::solvers ppfc::testing)

# Its own executable: it replaces the global allocation functions to count them.
ppfc_add_test(ppfc_expr_alloc_tests
  SOURCES test_expr_alloc.cpp
  LIBS ppfc::nlp ppfc::problems ppfc::testing)
