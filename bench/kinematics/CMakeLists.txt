ppfc_add_bench(ppfc_kinematics_bench
  SOURCES bench_kinematics.cpp
  LIBS ppfc::kinematics)
