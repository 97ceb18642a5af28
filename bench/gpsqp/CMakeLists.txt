ppfc_add_bench(bench_gpsqp SOURCES bench_gpsqp.cpp LIBS ppfc::solvers ppfc::nlp ppfc::testing)
