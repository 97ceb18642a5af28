# ppfc::nlp — the solver-independent sparse NLP formulation layer (needs only Eigen).
ppfc_add_library(nlp
  SOURCES
    src/components.cpp
    src/composite_problem.cpp
    src/derivative_checker.cpp
    src/problem.cpp
    src/sparsity.cpp
  PUBLIC_DEPS Eigen3::Eigen)
