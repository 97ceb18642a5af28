ppfc_add_bench(bench_ocp SOURCES bench_ocp.cpp
  LIBS ppfc::problems ppfc::solvers ppfc::kinematics ppfc::testing)
