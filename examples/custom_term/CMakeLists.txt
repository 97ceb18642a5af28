# An outside project (docs/tutorial-new-cost-term.md): defines a new PPFC cost term as a
# ToolSpaceResidual, registers it, builds the OCP on the embedded Panda with it, checks
# its derivatives and runs one Algorithm-2 solve (ppfc::control) with the gpsqp backend.
cmake_minimum_required(VERSION 3.22)
project(ppfc_example_custom_term LANGUAGES CXX)
if(NOT TARGET ppfc::problems)
  find_package(ppfc REQUIRED)
endif()
add_executable(example_custom_term main.cpp)
target_compile_features(example_custom_term PRIVATE cxx_std_20)
target_link_libraries(example_custom_term PRIVATE ppfc::control ppfc::problems
                                                  ppfc::kinematics ppfc::gpsqp ppfc::nlp)
