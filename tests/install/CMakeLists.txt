# Installs the freshly built ppfc into a scratch prefix and builds examples/ against it
# as an outside project would (find_package(ppfc)), then runs every example. An
# instrumented build compiles the examples instrumented too (Eigen's allocator differs
# with and without -fsanitize, so mixing them would mismatch malloc and free), with the
# same compiler (GCC's and Clang's sanitizer runtimes do not mix).
set(_example_flags "${CMAKE_CXX_FLAGS}")
if(PPFC_SANITIZE)
  set(_example_flags "${_example_flags} -fsanitize=address,undefined -fno-omit-frame-pointer")
endif()
add_test(NAME install.examples_build_against_installed_package
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
    -DGENERATOR=${CMAKE_GENERATOR}
    -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
    "-DCXX_FLAGS=${_example_flags}"
    -DCHECK_HEADERS=$<IF:$<BOOL:${PPFC_SANITIZE}>,OFF,ON>
    -DWITH_MUJOCO=$<IF:$<TARGET_EXISTS:ppfc_sim_mujoco>,ON,OFF>
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install_and_build_examples.cmake)
set_tests_properties(install.examples_build_against_installed_package PROPERTIES TIMEOUT 900)
