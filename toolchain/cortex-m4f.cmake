# Joint board: Cortex-M4F with the single-precision FPU (FPv4-SP-D16), hard-float ABI; double
# arithmetic is software there, so joint-board code is float. The QEMU model of record is
# mps2-an386 (toolchain/mps2/). Used by the `cortex-m4f` preset.
set(ANTSM_TARGET_CPU_FLAGS "-mcpu=cortex-m4 -mfpu=fpv4-sp-d16 -mfloat-abi=hard")
set(ANTSM_TARGET_BOARD "mps2-an386" CACHE STRING "QEMU machine and linker script of the target")
include("${CMAKE_CURRENT_LIST_DIR}/cmake/ArmNoneEabi.cmake")
