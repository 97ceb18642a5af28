ppfc_add_bench(bench_solve SOURCES bench_solve.cpp horizon.cpp recorded.cpp LIBS ppfc::sim ppfc::problems ppfc::solvers ppfc::testing)
# Real-time iterations: the feedback latency apart from the preparation (docs/gpsqp.md 14).
ppfc_add_bench(bench_rti SOURCES bench_rti.cpp recorded.cpp LIBS ppfc::sim ppfc::problems ppfc::solvers ppfc::testing)
