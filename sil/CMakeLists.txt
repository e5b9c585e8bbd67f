# Host-only software-in-the-loop harness: plant physics, network impairment, scenarios,
# the simulation, reports and the antsm tool.
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(Threads REQUIRED)

# The one object that names the repository's path (sil/common/source_dir.hpp).
configure_file(common/source_dir.cpp.in "${CMAKE_CURRENT_BINARY_DIR}/generated/source_dir.cpp" @ONLY)

add_library(antsm_sil STATIC
  "${CMAKE_CURRENT_BINARY_DIR}/generated/source_dir.cpp"
  canopen/eds.cpp
  net/delay_model.cpp
  net/gilbert_elliott.cpp
  net/graph.cpp
  report/atomic_file.cpp
  report/can_capture.cpp
  report/case_report.cpp
  report/csv_table.cpp
  report/metrics.cpp
  report/phase_lag.cpp
  report/plotter.cpp
  report/report_format.cpp
  report/run_report.cpp
  scenario/arm_loader.cpp
  scenario/case_loader.cpp
  scenario/controller_loader.cpp
  scenario/drive_loader.cpp
  scenario/expression.cpp
  scenario/scenario_checks.cpp
  scenario/scenario_loader.cpp
  scenario/smms_loader.cpp
  scenario/teleop_loader.cpp
  scenario/toml_overrides.cpp
  scenario/toml_reader.cpp
  sim/leader.cpp
  sim/simulation.cpp
  kinds/kind_table.cpp
  kinds/consensus/consensus_columns.cpp
  kinds/consensus/consensus_kind.cpp
  kinds/consensus/consensus_run.cpp
  kinds/smms/smms_kind.cpp
  kinds/smms/smms_metrics.cpp
  kinds/smms/smms_report.cpp
  kinds/smms/smms_run.cpp
  kinds/smms/smms_setup.cpp
  kinds/teleop/teleop_kind.cpp
  kinds/teleop/teleop_run.cpp
  kinds/teleop/teleop_sites.cpp
  tool/batch.cpp
  tool/run_scenario.cpp
  tool/progress.cpp
  tool/sweep.cpp
  tool/bus_load_report.cpp
)
target_include_directories(antsm_sil PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(antsm_sil PUBLIC antsm::firmware antsm::hal antsm::hal_loopback tomlplusplus::tomlplusplus
                      Threads::Threads PRIVATE antsm_warnings antsm_sanitizers)

add_executable(antsm tool/antsm.cpp)
target_link_libraries(antsm PRIVATE antsm_sil CLI11::CLI11 antsm_warnings antsm_sanitizers)

# The joint boards behind ID#DATA lines on stdin/stdout, for a third-party CANopen master
# without a CAN device (tests/canopen).
add_executable(antsm-canopen-bridge canopen/canopen_bridge.cpp)
target_link_libraries(antsm-canopen-bridge PRIVATE antsm::firmware antsm::hal CLI11::CLI11
                      antsm_warnings antsm_sanitizers)
target_include_directories(antsm-canopen-bridge PRIVATE "${PROJECT_SOURCE_DIR}")

# The vcan node processes (tests/vcan): the arm controller and the joint boards of one
# simulated Omni as separate processes over SocketCAN, and the CANopen test devices with
# their line relay for node-canopen (antsm-vcan-canopen). Their own output folder, which the
# vcan suite packs into its VM.
if(TARGET antsm_hal_socketcan AND ANTSM_VCAN_NODES)
  add_library(antsm_vcan_support STATIC vcan/realtime.cpp)
  target_link_libraries(antsm_vcan_support PUBLIC antsm::hal_socketcan PRIVATE antsm_warnings
                        antsm_sanitizers)
  foreach(node arm joints canopen)
    add_executable(antsm-vcan-${node} vcan/vcan_${node}.cpp)
    target_link_libraries(antsm-vcan-${node} PRIVATE antsm_sil antsm_vcan_support CLI11::CLI11
                          antsm_warnings antsm_sanitizers)
    set_target_properties(antsm-vcan-${node} PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                          "${CMAKE_BINARY_DIR}/vcan-bin")
  endforeach()
endif()
