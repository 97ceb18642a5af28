ppfc_add_bench(bench_ocp SOURCES bench_ocp.cpp LIBS ppfc::problems ppfc::solvers ppfc::kinematics)
target_include_directories(bench_ocp PRIVATE ${PROJECT_SOURCE_DIR}/tests/ocp ${PROJECT_SOURCE_DIR}/tests/common)
