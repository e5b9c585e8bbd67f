# Host-only software-in-the-loop harness: plant physics, network impairment, scenarios,
# the simulation, reports and the antsm tool.
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(Threads REQUIRED)
# run.mat (report/mat_file.cpp): libmatio, Debian's libmatio-dev.
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)

# `antsm --version`: the git revision, rewritten at build time only when it changes.
set(antsm_revision_cpp "${CMAKE_CURRENT_BINARY_DIR}/generated/revision.cpp")
add_custom_target(antsm_revision
  COMMAND "${CMAKE_COMMAND}" -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${antsm_revision_cpp}
          -DVERSION=${PROJECT_VERSION} -P "${PROJECT_SOURCE_DIR}/toolchain/cmake/AntsmRevision.cmake"
  BYPRODUCTS "${antsm_revision_cpp}"
  COMMENT "antsm: git revision"
  VERBATIM)

add_library(antsm_sil STATIC
  "${antsm_revision_cpp}"
  canopen/eds.cpp
  common/data_dir.cpp
  common/data_file.cpp
  common/interrupt.cpp
  net/delay_model.cpp
  net/gilbert_elliott.cpp
  net/graph.cpp
  net/link_keys.cpp
  report/atomic_file.cpp
  report/can_capture.cpp
  report/case_report.cpp
  report/column_schema.cpp
  report/csv_table.cpp
  report/mat_file.cpp
  report/matlab_names.cpp
  report/metrics.cpp
  report/non_finite.cpp
  report/phase_lag.cpp
  report/plotter.cpp
  report/report_format.cpp
  report/run_folder.cpp
  report/run_report.cpp
  scenario/arm_loader.cpp
  scenario/case_loader.cpp
  scenario/controller_loader.cpp
  scenario/drive_loader.cpp
  scenario/expression.cpp
  scenario/expression_derivative.cpp
  scenario/scenario_checks.cpp
  scenario/scenario_loader.cpp
  scenario/smms_loader.cpp
  scenario/teleop_loader.cpp
  scenario/toml_overrides.cpp
  scenario/toml_reader.cpp
  sim/leader.cpp
  sim/run_size.cpp
  sim/simulation.cpp
  kinds/kind_table.cpp
  kinds/link_auth.cpp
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
  tool/commands.cpp
  tool/grid_size.cpp
  tool/keygen.cpp
  tool/scenario_list.cpp
  tool/run_scenario.cpp
  tool/preflight.cpp
  tool/progress.cpp
  tool/sweep.cpp
  tool/sweep_merge.cpp
  tool/sweep_table.cpp
  tool/bus_load_report.cpp
)
add_dependencies(antsm_sil antsm_revision)
target_include_directories(antsm_sil PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(antsm_sil PUBLIC antsm::firmware antsm::hal antsm::hal_loopback antsm::hal_sodium
                      tomlplusplus::tomlplusplus
                      Threads::Threads PRIVATE PkgConfig::MATIO antsm_warnings antsm_sanitizers)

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

# The data the tool reads at run time (sil/common/data_dir.hpp), laid out as an install's
# share/antsm: the build tree stages it as links into the sources, so the programs of the build
# tree find it beside them (build/share/antsm) as an installed program finds
# <prefix>/share/antsm, and an edited scenario needs no rebuild.
set(antsm_data_links
  "scenarios=sil/scenarios"
  "plot_timeseries.py=sil/report/plot_timeseries.py"
  "mjcf=sil/plant/mjcf"
  "eds/joint-board.eds=firmware/node/joint_board.eds"
  "eds/arm-controller.eds=firmware/node/arm_controller.eds"
  "wireshark/antsm_pdo.lua=scripts/antsm_pdo.lua")
set(antsm_data_stage "${CMAKE_BINARY_DIR}/share/antsm")
foreach(link IN LISTS antsm_data_links)
  string(REPLACE "=" ";" link "${link}")
  list(GET link 0 name)
  list(GET link 1 source)
  get_filename_component(parent "${antsm_data_stage}/${name}" DIRECTORY)
  file(MAKE_DIRECTORY "${parent}")
  file(CREATE_LINK "${PROJECT_SOURCE_DIR}/${source}" "${antsm_data_stage}/${name}" SYMBOLIC)
endforeach()

# The Python module `import antsm` (sil/python). Off by default in sanitizer builds: a python3
# without the sanitizer runtime cannot load an instrumented module. The module is a shared
# object, so the static libraries it links are compiled position-independent (-fPIC) in every
# host build that can build it, with the module or without: one set of flags, so the compiler
# cache serves the objects of one preset to another (host-release, demo). The sanitizer builds
# and the Cortex-M builds keep their flags.
if(ANTSM_SANITIZERS)
  set(antsm_python_default OFF)
else()
  set(antsm_python_default ON)
  set_property(TARGET antsm_sil antsm_firmware antsm_hal_loopback
               PROPERTY POSITION_INDEPENDENT_CODE ON)
endif()
option(ANTSM_PYTHON "Build the Python module (pybind11, sil/python)" ${antsm_python_default})
if(ANTSM_PYTHON)
  add_subdirectory(python)
endif()
