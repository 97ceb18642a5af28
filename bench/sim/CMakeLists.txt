if(TARGET ppfc_sim_mujoco)
  ppfc_add_bench(bench_closed_loop SOURCES bench_closed_loop.cpp
    LIBS ppfc::sim_mujoco ppfc::sim ppfc::solvers)
endif()
