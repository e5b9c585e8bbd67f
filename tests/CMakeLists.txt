find_package(GTest REQUIRED)
include(GoogleTest)

add_library(antsm_test_support INTERFACE)
target_include_directories(antsm_test_support INTERFACE "${PROJECT_SOURCE_DIR}")
target_link_libraries(antsm_test_support INTERFACE GTest::gtest GTest::gtest_main)

add_subdirectory(unit)
add_subdirectory(component)
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  add_subdirectory(vcan)
endif()
if(ANTSM_SCENARIO_SPECS)
  add_subdirectory(scenarios)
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
add_executable(antsm_bench_sil bench/bench_sil.cpp)
target_link_libraries(antsm_bench_sil PRIVATE antsm_sil benchmark::benchmark antsm_warnings)
target_compile_definitions(antsm_bench_sil PRIVATE ANTSM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME bench_sil_smoke COMMAND antsm_bench_sil --benchmark_min_time=0.001
         "--benchmark_filter=BM_LoopbackArmBus|BM_SilOmniGroup/arms:1/")
set_tests_properties(bench_sil_smoke PROPERTIES LABELS "bench")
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
