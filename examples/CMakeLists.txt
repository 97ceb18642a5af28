# Examples are standalone CMake projects built against the *installed* ppfc package
# (find_package(ppfc)); tests/install builds each of them from a fresh install.
cmake_minimum_required(VERSION 3.22)
project(ppfc_examples LANGUAGES CXX)
file(GLOB _examples LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${_examples})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
