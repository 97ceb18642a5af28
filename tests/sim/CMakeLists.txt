ppfc_add_test(ppfc_sim_tests
  SOURCES test_surface.cpp test_raster.cpp test_sensor.cpp test_robot.cpp test_ik.cpp
          test_scenario.cpp
  LIBS ppfc::sim nlohmann_json::nlohmann_json)
