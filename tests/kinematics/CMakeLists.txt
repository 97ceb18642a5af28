ppfc_add_test(ppfc_kinematics_tests
  SOURCES test_chain.cpp test_derivatives.cpp test_panda.cpp test_ur5e.cpp
          test_urdf_extensions.cpp
  LIBS ppfc::kinematics nlohmann_json::nlohmann_json)

if(TARGET ppfc_cli)
  ppfc_add_test(ppfc_kinematics_cli_tests
    SOURCES test_cli.cpp
    LIBS ppfc::kinematics nlohmann_json::nlohmann_json)
  target_compile_definitions(ppfc_kinematics_cli_tests PRIVATE
    PPFC_CLI_PATH="$<TARGET_FILE:ppfc_cli>")
  add_dependencies(ppfc_kinematics_cli_tests ppfc_cli)
endif()

# Separate executable: it counts malloc (ppfc/testing/allocation_counter.hpp) to prove
# evaluation allocates nothing.
ppfc_add_test(ppfc_kinematics_alloc_tests
  SOURCES test_no_alloc.cpp
  LIBS ppfc::kinematics ppfc::testing)
