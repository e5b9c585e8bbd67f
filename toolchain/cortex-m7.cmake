# Arm controller: Cortex-M7 with the double-precision FPU (FPv5-D16), hard-float ABI. The
# QEMU model of record is mps2-an500 (toolchain/mps2/). Used by the `cortex-m7` preset.
set(ANTSM_TARGET_CPU_FLAGS "-mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard")
set(ANTSM_TARGET_BOARD "mps2-an500" CACHE STRING "QEMU machine and linker script of the target")
include("${CMAKE_CURRENT_LIST_DIR}/cmake/ArmNoneEabi.cmake")
