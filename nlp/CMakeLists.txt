# ppfc::nlp — the sparse NLP formulation layer and the solver contract (needs only Eigen).
ppfc_add_library(nlp
  SOURCES
    src/components.cpp
    src/composite_problem.cpp
    src/derivative_checker.cpp
    src/expr.cpp
    src/expr_components.cpp
    src/expr_external.cpp
    src/expr_tape.cpp
    src/opti.cpp
    src/problem.cpp
    src/solver.cpp
    src/sparsity.cpp
    src/stages.cpp
  PUBLIC_DEPS Eigen3::Eigen)
