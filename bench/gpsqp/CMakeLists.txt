ppfc_add_bench(bench_gpsqp SOURCES bench_gpsqp.cpp LIBS ppfc::solvers ppfc::nlp)
target_include_directories(bench_gpsqp PRIVATE ${PROJECT_SOURCE_DIR}/tests/gpsqp)
