# Component tests of the SIL harness (GoogleTest): network model statistics, metrics,
# scenario validation, plant features, simulation determinism.
add_executable(antsm_component_tests
  test_expression.cpp
  test_graph.cpp
  test_network.cpp
  test_metrics.cpp
  test_phase_lag.cpp
  test_bus_load_report.cpp
  test_loopback_bus.cpp
  test_can_capture.cpp
  test_agent_wire.cpp
  test_link_keys.cpp
  test_link_silence.cpp
  test_udp_link.cpp
  test_arm_bus.cpp
  test_board_crash.cpp
  test_arm_faults.cpp
  test_arm_boot.cpp
  test_plant.cpp
  test_scenario.cpp
  test_simulation.cpp
  test_teleop_simulation.cpp
  test_smms_simulation.cpp
  test_smms_report.cpp
  test_plotter.cpp
  test_sweep_merge.cpp
  test_column_schema.cpp
  test_run_folder.cpp
  test_expression_limits.cpp
  test_data_file_limits.cpp
  test_run_limits.cpp
  test_non_finite.cpp
)
target_precompile_headers(antsm_component_tests PRIVATE <gtest/gtest.h> <Eigen/Core>
                          <Eigen/Geometry>)
target_link_libraries(antsm_component_tests PRIVATE antsm_sil antsm::hal_loopback antsm::hal_udp antsm_test_support antsm_warnings
                      antsm_sanitizers)
gtest_discover_tests(antsm_component_tests PROPERTIES LABELS "component" DISCOVERY_TIMEOUT 60)

# Separate binary: it replaces the global allocation functions to count them.
add_executable(antsm_sil_no_step_allocation_test test_sil_no_step_allocation.cpp)
target_link_libraries(antsm_sil_no_step_allocation_test PRIVATE antsm_sil antsm_test_support
                      antsm_warnings antsm_sanitizers)
gtest_discover_tests(antsm_sil_no_step_allocation_test PROPERTIES LABELS "component")

# The tool's surface for people and scripts: --version, exit codes, --json, --quiet, `list`.
add_test(NAME antsm_cli_surface
         COMMAND python3 "${CMAKE_CURRENT_SOURCE_DIR}/check_cli.py" $<TARGET_FILE:antsm>)
set_tests_properties(antsm_cli_surface PROPERTIES LABELS "component")

# `antsm run --capture` read back by tshark's CANopen dissector.
add_test(NAME can_capture_decodes_in_tshark
         COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/check_capture.sh" $<TARGET_FILE:antsm>)
set_tests_properties(can_capture_decodes_in_tshark PROPERTIES LABELS "component")

# `antsm sweep` and `antsm run` stopped by SIGINT / SIGTERM (exit 130 / 143, finished runs
# kept, no temporary file or plotter process left) and bad --out / --vary refused before any
# run (exit 2).
add_test(NAME antsm_interrupt_and_checks
         COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/check_interrupt.sh" $<TARGET_FILE:antsm>)
set_tests_properties(antsm_interrupt_and_checks PROPERTIES LABELS "component" TIMEOUT 300)

# The antsm binary on bad inputs: deep and long expressions, runaway derivatives, devices,
# FIFOs, directories and oversized files as data or scenario files, runs and sweeps too large,
# runs that go non-finite. Each ends with its exit code and a message naming the key, never
# a crash.
add_test(NAME antsm_refuses_bad_inputs
         COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/check_bad_inputs.sh" $<TARGET_FILE:antsm>)
set_tests_properties(antsm_refuses_bad_inputs PROPERTIES LABELS "component" TIMEOUT 300)

# The project's Wireshark dissector (scripts/antsm_pdo.lua) in tshark: the decoded PDO values
# are the run's own CSV; the candump .log capture holds the pcap's frames.
add_test(NAME wireshark_dissector_values
         COMMAND python3 "${CMAKE_CURRENT_SOURCE_DIR}/check_dissector.py" $<TARGET_FILE:antsm>
                 "${PROJECT_SOURCE_DIR}/scripts/antsm_pdo.lua")
set_tests_properties(wireshark_dissector_values PROPERTIES LABELS "component")

# Our plant against MuJoCo (Debian libmujoco-dev): the MJCF models of sil/plant/mjcf/ and the
# agreement of the two RK4 trajectories; its own binary, the only one that links MuJoCo.
add_executable(antsm_mujoco_plant_test test_mujoco_plant.cpp)
target_link_libraries(antsm_mujoco_plant_test PRIVATE antsm_sil antsm::mujoco antsm_test_support
                      antsm_warnings antsm_sanitizers)
gtest_discover_tests(antsm_mujoco_plant_test PROPERTIES LABELS "component" DISCOVERY_TIMEOUT 60)
