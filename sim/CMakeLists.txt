# ppfc::sim: the simulated world of the bio-printing experiment (docs/method.md
# sections 7-8): surfaces (nominal and calibration-shifted true), raster print paths,
# the layer-height distance sensor, the joint-velocity robot simulator, the 5-DoF
# start-configuration IK and the JSON scenario (docs/scenario.md).
file(GLOB_RECURSE PPFC_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
ppfc_add_library(sim
  SOURCES ${PPFC_SIM_SOURCES}
  PUBLIC_DEPS ppfc::control ppfc::problems ppfc::kinematics ppfc::solvers
    nlohmann_json::nlohmann_json
  PRIVATE_DEPS ppfc_dep::embree ppfc_dep::nanoflann)

# GCC 12 reports a false -Wnull-dereference inside nanoflann's own buildIndex (a
# std::vector::resize it inlines); the kd-tree's one source file goes without it.
set_source_files_properties(src/point_cloud_surface.cpp PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)

# The MuJoCo plant, a library of its own (ppfc::sim_mujoco): only it needs MuJoCo.
add_subdirectory(mujoco)
