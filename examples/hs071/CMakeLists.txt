# An outside project: links the installed ppfc::nlp and ppfc::solvers and solves hs071.
cmake_minimum_required(VERSION 3.22)
project(ppfc_example_hs071 LANGUAGES CXX)
if(NOT TARGET ppfc::nlp)
  find_package(ppfc REQUIRED)
endif()
add_executable(example_hs071 main.cpp)
target_link_libraries(example_hs071 PRIVATE ppfc::nlp ppfc::solvers)
