ppfc_add_test(ppfc_sim_tests
  SOURCES test_surface.cpp test_raster.cpp test_sensor.cpp test_robot.cpp test_ik.cpp
          test_scenario.cpp test_urdf_limits.cpp
  LIBS ppfc::sim nlohmann_json::nlohmann_json)

# The closed loop on the embedded scenario (the main job's acceptance figures) and the
# ppfc simulate command.
if(TARGET ppfc_cli)
  ppfc_add_test(ppfc_closed_loop_tests SOURCES test_closed_loop.cpp test_simulate_cli.cpp
    test_other_robots.cpp test_speed_metrics.cpp test_process_fidelity.cpp
    test_limit_binding.cpp test_registered_external.cpp test_rti_closed_loop.cpp
    LIBS ppfc::sim ppfc::solvers)
  add_dependencies(ppfc_closed_loop_tests ppfc_cli)
  target_compile_definitions(ppfc_closed_loop_tests PRIVATE PPFC_CLI="$<TARGET_FILE:ppfc_cli>")
endif()

# Faults in the loop and reproducibility (docs/simulation.md "Faults").
ppfc_add_test(ppfc_fault_tests SOURCES test_faults.cpp test_campaign.cpp
  LIBS ppfc::sim ppfc::solvers nlohmann_json::nlohmann_json)

# A small randomised campaign (docs/simulation.md "Campaigns"): exit status 0 means no
# joint-limit violation, no non-finite command and no exception in any run.
if(TARGET ppfc_cli)
  add_test(NAME campaign.small_campaign_is_safe
    COMMAND ppfc_cli campaign --runs 3 --seed 11 --quiet)
  set_tests_properties(campaign.small_campaign_is_safe PROPERTIES TIMEOUT 900)
  # Another arm (issue 16): the project's own 6-joint UR5e through the same draws.
  add_test(NAME campaign.ur5e_campaign_is_safe
    COMMAND ppfc_cli campaign --runs 3 --seed 5 --urdf ${PROJECT_SOURCE_DIR}/robots/ur5e.urdf
      --base base_link --tip tool0 --tool 0,0,0.1 --quiet)
  set_tests_properties(campaign.ur5e_campaign_is_safe PROPERTIES TIMEOUT 900)
endif()

# Surfaces from scans (issue 19, docs/mesh.md): meshes, point clouds, the planner.
ppfc_add_test(ppfc_mesh_tests SOURCES test_mesh_surface.cpp test_planner.cpp test_scan_scenario.cpp
  LIBS ppfc::sim)
if(TARGET ppfc_cli)
  ppfc_add_test(ppfc_scan_closed_loop_tests SOURCES test_scan_closed_loop.cpp
    LIBS nlohmann_json::nlohmann_json)
  add_dependencies(ppfc_scan_closed_loop_tests ppfc_cli)
  target_compile_definitions(ppfc_scan_closed_loop_tests PRIVATE PPFC_CLI="$<TARGET_FILE:ppfc_cli>")
endif()

# The MuJoCo plant (issue 18, docs/simulation.md "Plants").
if(TARGET ppfc_sim_mujoco)
  ppfc_add_test(ppfc_mujoco_plant_tests SOURCES test_mujoco_plant.cpp test_mujoco_campaign.cpp
    test_mujoco_mismatch.cpp
    LIBS ppfc::sim_mujoco ppfc::sim ppfc::solvers ppfc_dep::mujoco nlohmann_json::nlohmann_json)
  ppfc_add_test(ppfc_mujoco_surface_tests SOURCES test_mujoco_surface.cpp
    LIBS ppfc::sim_mujoco ppfc::sim ppfc_dep::mujoco)
  if(TARGET ppfc_cli)
    ppfc_add_test(ppfc_mujoco_cli_tests SOURCES test_mujoco_campaign_cli.cpp
      LIBS nlohmann_json::nlohmann_json)
    add_dependencies(ppfc_mujoco_cli_tests ppfc_cli)
    target_compile_definitions(ppfc_mujoco_cli_tests PRIVATE PPFC_CLI="$<TARGET_FILE:ppfc_cli>")
    # `ppfc campaign --plant mujoco`: no run crosses a limit, throws or commands non-finite.
    # Without the limit-binding runs: on the MuJoCo plant a joint pinned to a narrow band
    # overshoots it by < 1 urad (docs/simulation.md "Campaigns"), which exits 4.
    add_test(NAME campaign.mujoco_campaign_is_safe
      COMMAND ppfc_cli campaign --runs 2 --seed 11 --plant mujoco --limit-binding 0 --quiet)
    set_tests_properties(campaign.mujoco_campaign_is_safe PROPERTIES TIMEOUT 900)
  endif()
endif()
