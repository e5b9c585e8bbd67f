# tests/target: the fixed-size math tests built for the Cortex-M7 and run under QEMU, the
# M7 step-timing image (cross build, mps2-an500 only), and the host program of the same
# timing campaign that callgrind counts (host build, ANTSM_STEP_COUNTS=ON).
# toolchain/README.md describes the checks; scripts/run_target_checks.sh runs them.
if(CMAKE_CROSSCOMPILING)
  if(NOT ANTSM_TARGET_BOARD STREQUAL "mps2-an500")
    return()
  endif()
  antsm_add_target_image(m7-math-tests SOURCES target_test_main.cpp test_quaternion.cpp
                         test_ntsm_power.cpp test_filters.cpp test_models.cpp)
  antsm_add_target_image(m7-step-timing SOURCES step_timing_main.cpp)
else()
  # Only the firmware source the campaign needs (the Omni model), with the firmware flags:
  # the whole firmware library would double this build's time in the target stage.
  add_executable(antsm_step_counts host_step_counts.cpp
                 "${PROJECT_SOURCE_DIR}/firmware/model/phantom_omni.cpp")
  target_include_directories(antsm_step_counts PRIVATE "${PROJECT_SOURCE_DIR}"
                             "${PROJECT_SOURCE_DIR}/hal/include")
  target_link_libraries(antsm_step_counts PRIVATE Eigen3::Eigen antsm_warnings)
  antsm_firmware_flags(antsm_step_counts NO_MALLOC)
endif()
