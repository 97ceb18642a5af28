# An outside project that asks the installed package for the MuJoCo plant alone:
# find_package(ppfc COMPONENTS sim_mujoco) must find MuJoCo itself and bring ppfc::sim
# (what sim_mujoco builds on), and nothing of it may need a target it did not define.
cmake_minimum_required(VERSION 3.22)
project(ppfc_mujoco_component_check LANGUAGES CXX)
find_package(ppfc REQUIRED COMPONENTS sim_mujoco)
foreach(t ppfc::sim_mujoco ppfc::sim ppfc_dep::mujoco)
  if(NOT TARGET ${t})
    message(FATAL_ERROR "find_package(ppfc COMPONENTS sim_mujoco) did not define ${t}")
  endif()
endforeach()
add_executable(mujoco_component_hold hold.cpp)
target_link_libraries(mujoco_component_hold PRIVATE ppfc::sim_mujoco)
