ppfc_add_bench(bench_solve SOURCES bench_solve.cpp horizon.cpp recorded.cpp LIBS ppfc::sim ppfc::problems ppfc::solvers ppfc::testing)
