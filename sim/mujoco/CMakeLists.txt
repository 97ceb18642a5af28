# ppfc::sim_mujoco: the MuJoCo plant (docs/simulation.md "Plants"): the arm's dynamics
# in MuJoCo behind its 1 kHz joint controller. A library of its own, so that ppfc::sim
# (and every program without a physics plant) does not need MuJoCo.
# MuJoCo is found by ppfc_find_mujoco (cmake/PpfcDependencies.cmake), which the
# installed package calls too (find_package(ppfc COMPONENTS sim_mujoco)).
ppfc_find_mujoco()
ppfc_add_library(sim_mujoco
  SOURCES src/mujoco_model.cpp src/mujoco_surface.cpp src/mujoco_plant.cpp src/mujoco_factory.cpp
  PUBLIC_DEPS ppfc::sim
  PRIVATE_DEPS ppfc_dep::mujoco)
