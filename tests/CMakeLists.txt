find_package(GTest REQUIRED)
include(GoogleTest)

# The one object that names the repository's path (tests/support/source_dir.hpp): the tests
# read the sources' scenarios and models; the tool itself never does (sil/common/data_dir.hpp).
configure_file(support/source_dir.cpp.in "${CMAKE_CURRENT_BINARY_DIR}/generated/source_dir.cpp"
               @ONLY)
add_library(antsm_source_dir STATIC "${CMAKE_CURRENT_BINARY_DIR}/generated/source_dir.cpp")
target_include_directories(antsm_source_dir PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(antsm_source_dir PRIVATE antsm_warnings)

add_library(antsm_test_support INTERFACE)
target_include_directories(antsm_test_support INTERFACE "${PROJECT_SOURCE_DIR}")
target_link_libraries(antsm_test_support INTERFACE GTest::gtest GTest::gtest_main antsm_source_dir)

# MuJoCo 2.2 (Debian libmujoco-dev) for the comparison of our plant with it (issue 19): the
# component test and the benchmark. Found by hand: Debian 12's mujocoConfig.cmake names
# /usr/include/libqhull_r, which the package does not pull in.
find_path(ANTSM_MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
find_library(ANTSM_MUJOCO_LIBRARY mujoco)
if(NOT ANTSM_MUJOCO_INCLUDE_DIR OR NOT ANTSM_MUJOCO_LIBRARY)
  message(FATAL_ERROR "antsm: MuJoCo not found (mujoco/mujoco.h: ${ANTSM_MUJOCO_INCLUDE_DIR}, "
                      "libmujoco: ${ANTSM_MUJOCO_LIBRARY}); expected Debian's libmujoco-dev "
                      "(scripts/bootstrap.sh host installs it)")
endif()
file(STRINGS "${ANTSM_MUJOCO_INCLUDE_DIR}/mujoco/mujoco.h" antsm_mj_version
     REGEX "#define mjVERSION_HEADER")
string(REGEX MATCH "[0-9]+" antsm_mj_version "${antsm_mj_version}")
if(antsm_mj_version LESS 222)
  message(FATAL_ERROR "antsm: MuJoCo ${antsm_mj_version} in ${ANTSM_MUJOCO_INCLUDE_DIR}; "
                      "expected 222 (2.2.2) or later")
endif()
add_library(antsm_mujoco INTERFACE)
add_library(antsm::mujoco ALIAS antsm_mujoco)
target_include_directories(antsm_mujoco SYSTEM INTERFACE "${ANTSM_MUJOCO_INCLUDE_DIR}")
target_link_libraries(antsm_mujoco INTERFACE "${ANTSM_MUJOCO_LIBRARY}")

add_subdirectory(unit)
add_subdirectory(component)
add_subdirectory(slurm)
add_subdirectory(octave)
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  add_subdirectory(vcan)
endif()
if(ANTSM_SCENARIO_SPECS)
  add_subdirectory(scenarios)
endif()
if(TARGET antsm_python)
  add_subdirectory(python)  # the Python module against the antsm CLI (sil/python)
endif()

if(ANTSM_BENCHMARKS)
# Benchmarks: built with the tests so they never rot; ctest runs each once, briefly, as a
# smoke test (label bench). Figures for BENCHMARKS.md come from `make bench`.
find_package(benchmark REQUIRED)
add_executable(antsm_bench_models bench/bench_models.cpp)
target_link_libraries(antsm_bench_models PRIVATE antsm::firmware benchmark::benchmark antsm_warnings)
target_include_directories(antsm_bench_models PRIVATE "${PROJECT_SOURCE_DIR}")
add_test(NAME bench_models_smoke COMMAND antsm_bench_models --benchmark_min_time=0.001)
set_tests_properties(bench_models_smoke PROPERTIES LABELS "bench")
add_executable(antsm_bench_control bench/bench_control.cpp)
target_link_libraries(antsm_bench_control PRIVATE antsm::firmware benchmark::benchmark antsm_warnings)
target_include_directories(antsm_bench_control PRIVATE "${PROJECT_SOURCE_DIR}")
add_test(NAME bench_control_smoke COMMAND antsm_bench_control --benchmark_min_time=0.001)
set_tests_properties(bench_control_smoke PROPERTIES LABELS "bench")
add_executable(antsm_bench_agent_link bench/bench_agent_link.cpp)
target_link_libraries(antsm_bench_agent_link PRIVATE antsm::firmware antsm::hal_sodium
                      benchmark::benchmark antsm_warnings)
target_include_directories(antsm_bench_agent_link PRIVATE "${PROJECT_SOURCE_DIR}")
add_test(NAME bench_agent_link_smoke COMMAND antsm_bench_agent_link --benchmark_min_time=0.001)
set_tests_properties(bench_agent_link_smoke PROPERTIES LABELS "bench")
add_executable(antsm_bench_sil bench/bench_sil.cpp)
target_link_libraries(antsm_bench_sil PRIVATE antsm_sil antsm_source_dir benchmark::benchmark antsm_warnings)
add_test(NAME bench_sil_smoke COMMAND antsm_bench_sil --benchmark_min_time=0.001
         "--benchmark_filter=BM_LoopbackArmBus|BM_SilOmniGroup/arms:1/")
set_tests_properties(bench_sil_smoke PROPERTIES LABELS "bench")
add_executable(antsm_bench_mujoco bench/bench_mujoco.cpp)
target_link_libraries(antsm_bench_mujoco PRIVATE antsm_sil antsm_source_dir antsm::mujoco benchmark::benchmark
                      antsm_warnings)
target_include_directories(antsm_bench_mujoco PRIVATE "${PROJECT_SOURCE_DIR}")
add_test(NAME bench_mujoco_smoke COMMAND antsm_bench_mujoco --benchmark_min_time=0.001)
set_tests_properties(bench_mujoco_smoke PROPERTIES LABELS "bench")
endif()

# The host side of the Cortex-M timing campaign (tests/target, counted by callgrind in
# scripts/run_target_checks.sh); on in the host-release preset.
option(ANTSM_STEP_COUNTS "Build tests/target's host step-count program" OFF)
if(ANTSM_STEP_COUNTS)
  add_subdirectory(target)
endif()

# House rules of DESIGN.md that a compiler does not check.
add_test(NAME firmware_layering COMMAND "${PROJECT_SOURCE_DIR}/scripts/check_layers.sh" "${PROJECT_SOURCE_DIR}")
set_tests_properties(firmware_layering PROPERTIES LABELS "unit")

# The committed EDS files and the README's object tables are what the devices' tables
# generate (CiA 306; sil/canopen/eds.hpp).
if(TARGET antsm)
  add_test(NAME canopen_eds_current
           COMMAND python3 "${PROJECT_SOURCE_DIR}/scripts/check_eds.py" --antsm $<TARGET_FILE:antsm>
                   --root "${PROJECT_SOURCE_DIR}")
  set_tests_properties(canopen_eds_current PROPERTIES LABELS "unit")
endif()

# A third-party CANopen master (node-canopen, tests/canopen) uses both devices through
# antsm-canopen-bridge, configured from their committed EDS files. node-canopen is installed into
# build/canopen-master by scripts/bootstrap.sh host.
if(TARGET antsm-canopen-bridge)
  foreach(device joint-board arm-controller)
    string(REPLACE "-" "_" eds "${device}")
    add_test(NAME canopen_node_master_${eds}
             COMMAND "${PROJECT_SOURCE_DIR}/tests/canopen/run_conformance.sh"
                     $<TARGET_FILE:antsm-canopen-bridge>
                     "${PROJECT_SOURCE_DIR}/firmware/node/${eds}.eds" ${device})
    set_tests_properties(canopen_node_master_${eds} PROPERTIES LABELS "component" TIMEOUT 120)
  endforeach()
endif()
