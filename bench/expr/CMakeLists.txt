ppfc_add_bench(bench_expr SOURCES bench_expr.cpp LIBS ppfc::nlp ppfc::testing)
