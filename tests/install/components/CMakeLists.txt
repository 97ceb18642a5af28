# An outside project that asks the installed package for two components only, on a
# machine made to look as if it had nothing but what they need: the packages of the
# other components' dependencies (urdfdom, nlohmann-json, pkg-config for Ipopt) are
# disabled, so find_package(ppfc) fails if it looks for them. hs071 then runs on every
# registered backend, which must be gpsqp alone (the registry sees what is linked).
cmake_minimum_required(VERSION 3.22)
project(ppfc_components_check LANGUAGES CXX)
set(CMAKE_DISABLE_FIND_PACKAGE_urdfdom ON)
set(CMAKE_DISABLE_FIND_PACKAGE_nlohmann_json ON)
set(CMAKE_DISABLE_FIND_PACKAGE_PkgConfig ON)
find_package(ppfc REQUIRED COMPONENTS nlp gpsqp)
foreach(t ppfc::kinematics ppfc::ipopt ppfc::sim ppfc::sim_mujoco ppfc_dep::mujoco)
  if(TARGET ${t})
    message(FATAL_ERROR "find_package(ppfc COMPONENTS nlp gpsqp) also loaded ${t}")
  endif()
endforeach()
# No target_compile_features here: the exported targets must carry C++20 themselves.
add_executable(components_hs071 ${HS071_SOURCE})
target_link_libraries(components_hs071 PRIVATE ppfc::nlp ppfc::gpsqp)
add_executable(components_registry registry.cpp)
target_link_libraries(components_registry PRIVATE ppfc::nlp ppfc::gpsqp)
