# Unit tests of the firmware, one file per firmware unit (DESIGN.md, tests/unit).
if(ANTSM_UNIT_TESTS)
set(antsm_unit_sources
  test_skew.cpp
  test_quaternion.cpp
  test_ntsm_power.cpp
  test_sign.cpp
  test_tanh.cpp
  test_low_pass_filter.cpp
  test_filtered_differentiator.cpp
  test_delay_line.cpp
  test_rk4.cpp
  test_cholesky.cpp
  test_symmetric_eigen.cpp
  test_pseudo_inverse.cpp
  test_dh.cpp
  test_analytic_jacobian.cpp
  test_phantom_omni.cpp
  test_two_link_planar.cpp
  test_friction.cpp
  test_joint_dynamics.cpp
  test_task_space_dynamics.cpp
  test_model_uncertainty.cpp
  test_joint_pd.cpp
  test_logistic_gain.cpp
  test_mixed_feedback.cpp
  test_task_space_law.cpp
  test_sliding_law_core.cpp
  test_ntsm.cpp
  test_unscented_weights.cpp
  test_cd_ukf.cpp
  test_inverse_wishart.cpp
  test_energy_index.cpp
  test_neighbour_selection.cpp
  test_can_frame.cpp
  test_nmt.cpp
  test_cia402_power.cpp
  test_joint_pdo.cpp
  test_sdo_server.cpp
  test_sdo_client.cpp
  test_object_dictionary.cpp
  test_agent_auth.cpp
  test_agent_mac.cpp
  test_agent_packet.cpp
  test_joint_board.cpp
  test_joint_board_limits.cpp
  test_joint_board_integrity.cpp
  test_arm_supervision.cpp
  test_joint_board_dictionary.cpp
  test_joint_board_parameters.cpp
  test_joint_board_standard_objects.cpp
  test_teleop_environment_model.cpp
  test_teleop_force_estimator.cpp
  test_teleop_force_predictor.cpp
  test_teleop_impedance_reference.cpp
  test_teleop_master_adaptive_ntsm.cpp
  test_teleop_slave_adaptive_ntsm.cpp
  test_teleop_ntsm_no_self_delay.cpp
  test_teleop_p_like.cpp
  test_teleop_condition.cpp
  test_smms_object_grasp.cpp
  test_smms_wrench_allocation.cpp
  test_smms_internal_wrench.cpp
  test_smms_wrench_estimation.cpp
  test_smms_joint_impedance.cpp
  test_smms_master_ntsm.cpp
  test_smms_cooperative_ntsm.cpp
  test_teleop_master_role.cpp
)
add_executable(antsm_unit_tests ${antsm_unit_sources})
# Every unit test parses GoogleTest and Eigen; parsed once here (the sanitizer build's
# largest part is these ~60 translation units).
target_precompile_headers(antsm_unit_tests PRIVATE <gtest/gtest.h> <Eigen/Core> <Eigen/Geometry>)
target_link_libraries(antsm_unit_tests PRIVATE antsm::firmware antsm::hal_sodium antsm_test_support antsm_warnings
                      antsm_sanitizers)
gtest_discover_tests(antsm_unit_tests PROPERTIES LABELS "unit" DISCOVERY_TIMEOUT 60)

# Run-time proof of no allocation: the firmware twin built with EIGEN_RUNTIME_NO_MALLOC, and
# a test that switches Eigen's guard off and counts global operator new calls.
antsm_add_firmware_library(antsm_firmware_runtime_no_malloc RUNTIME_NO_MALLOC)
add_executable(antsm_no_heap_runtime_test test_no_heap_runtime.cpp)
target_link_libraries(antsm_no_heap_runtime_test PRIVATE antsm_firmware_runtime_no_malloc
                      antsm_test_support antsm_warnings antsm_sanitizers)
gtest_discover_tests(antsm_no_heap_runtime_test PROPERTIES LABELS "unit")
endif()

# Link-level proof: no object of the firmware library references an allocator symbol.
add_test(NAME firmware_references_no_allocator
         COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DARCHIVE=$<TARGET_FILE:antsm_firmware>
                 -P "${PROJECT_SOURCE_DIR}/toolchain/cmake/check_no_heap_symbols.cmake")
set_tests_properties(firmware_references_no_allocator PROPERTIES LABELS "unit")
