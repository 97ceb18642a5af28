# ppfc::sim_mujoco: the MuJoCo plant (docs/simulation.md "Plants"): the arm's dynamics
# in MuJoCo behind its 1 kHz joint controller. A library of its own, so that ppfc::sim
# (and every program without a physics plant) does not need MuJoCo.
#
# Debian's libmujoco-dev 2.2.2 ships a mujocoConfig.cmake whose target names a missing
# include folder (/usr/include/libqhull_r/): CMake refuses it. The header and the
# library are found directly instead.
if(NOT TARGET ppfc_dep::mujoco)
  find_path(PPFC_MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
  find_library(PPFC_MUJOCO_LIBRARY mujoco)
  if(NOT PPFC_MUJOCO_INCLUDE_DIR OR NOT PPFC_MUJOCO_LIBRARY)
    message(FATAL_ERROR "MuJoCo not found (mujoco/mujoco.h, libmujoco): install libmujoco-dev "
      "(scripts/install-deps.sh run)")
  endif()
  add_library(ppfc_dep::mujoco INTERFACE IMPORTED GLOBAL)
  target_include_directories(ppfc_dep::mujoco SYSTEM INTERFACE ${PPFC_MUJOCO_INCLUDE_DIR})
  target_link_libraries(ppfc_dep::mujoco INTERFACE ${PPFC_MUJOCO_LIBRARY})
endif()
ppfc_add_library(sim_mujoco
  SOURCES src/mujoco_model.cpp src/mujoco_surface.cpp src/mujoco_plant.cpp src/mujoco_factory.cpp
  PUBLIC_DEPS ppfc::sim
  PRIVATE_DEPS ppfc_dep::mujoco)
