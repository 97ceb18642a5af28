ppfc_add_bench(bench_expr SOURCES bench_expr.cpp bench_expr_path_terms.cpp
  LIBS ppfc::nlp ppfc::problems ppfc::testing)
