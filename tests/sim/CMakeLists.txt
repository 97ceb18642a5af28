ppfc_add_test(ppfc_sim_tests
  SOURCES test_surface.cpp test_raster.cpp test_sensor.cpp test_robot.cpp test_ik.cpp
          test_scenario.cpp
  LIBS ppfc::sim nlohmann_json::nlohmann_json)

# The closed loop on the embedded scenario (the main job's acceptance figures) and the
# ppfc simulate command.
if(TARGET ppfc_cli)
  ppfc_add_test(ppfc_closed_loop_tests SOURCES test_closed_loop.cpp test_simulate_cli.cpp
    LIBS ppfc::sim ppfc::solvers)
  add_dependencies(ppfc_closed_loop_tests ppfc_cli)
  target_compile_definitions(ppfc_closed_loop_tests PRIVATE PPFC_CLI="$<TARGET_FILE:ppfc_cli>")
endif()
