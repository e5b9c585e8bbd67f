# SocketCAN backend tests (hal/socketcan).
#
# antsm_socketcan_unit_tests: the pure conversions of hal/socketcan/socketcan_codec.hpp and
# the factory's error for a missing interface; no vcan needed, runs on every Linux host; a
# normal ctest test (label unit).
add_executable(antsm_socketcan_unit_tests test_socketcan_codec.cpp)
target_link_libraries(antsm_socketcan_unit_tests PRIVATE antsm::hal_socketcan antsm_test_support
                      antsm_warnings antsm_sanitizers)
gtest_discover_tests(antsm_socketcan_unit_tests PROPERTIES LABELS "unit" DISCOVERY_TIMEOUT 60)

# antsm_vcan_socketcan_tests: two and more ports on a live vcan0 (interface name from
# ANTSM_VCAN_INTERFACE, default vcan0). It needs a kernel with CAN and vcan0 up, and root
# (CAP_NET_ADMIN) for the transmit-queue test, which installs a qdisc on the interface; when
# vcan0 is missing every test FAILS, it never skips. So it is deliberately not registered
# with ctest: the vcan tier (tests/vcan/run_vcan_suite.sh) runs it, natively where vcan0 is up
#   build/<dir>/tests/vcan/antsm_vcan_socketcan_tests
# or in the QEMU VM, with a guest script that calls it by name:
#   tests/vcan/vm/run_in_vm.sh --script GUEST.sh \
#     --bin build/<dir>/tests/vcan/antsm_vcan_socketcan_tests
# ANTSM_VCAN_TX_QDISC=pfifo forces the transmit-queue test's fallback qdisc.
if(ANTSM_VCAN_NODES)
add_executable(antsm_vcan_socketcan_tests test_socketcan.cpp test_socketcan_tx_queue.cpp)
target_link_libraries(antsm_vcan_socketcan_tests PRIVATE antsm::hal_socketcan antsm_test_support
                      antsm_warnings antsm_sanitizers)
# Beside the node processes: the vcan suite packs this folder into its VM.
set_target_properties(antsm_vcan_socketcan_tests PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                      "${CMAKE_BINARY_DIR}/vcan-bin")
endif()
