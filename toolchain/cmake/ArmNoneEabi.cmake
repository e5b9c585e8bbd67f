# Shared part of the Cortex-M toolchain files (toolchain/cortex-m7.cmake, cortex-m4f.cmake):
# arm-none-eabi GCC and newlib from Debian (gcc-arm-none-eabi, libnewlib-arm-none-eabi,
# libstdc++-arm-none-eabi-newlib). The including file sets ANTSM_TARGET_CPU_FLAGS and
# ANTSM_TARGET_BOARD first.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
set(CMAKE_AR arm-none-eabi-ar)
set(CMAKE_RANLIB arm-none-eabi-ranlib)
find_program(ANTSM_ARM_SIZE arm-none-eabi-size REQUIRED)
find_program(ANTSM_ARM_NM arm-none-eabi-nm REQUIRED)
find_program(ANTSM_ARM_OBJDUMP arm-none-eabi-objdump REQUIRED)
# try_compile links a static library only: no startup code or linker script exists yet.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

# Everything compiled for the target: the CPU, thumb, sections per function and object so
# the linker drops what is unused, no exceptions or RTTI anywhere (not only in firmware/),
# statics without thread-safe guards (one core, no RTOS), and a stack-usage file per
# object for toolchain/checks/check_stack.py.
set(antsm_target_common "${ANTSM_TARGET_CPU_FLAGS} -mthumb -ffunction-sections -fdata-sections")
set(CMAKE_C_FLAGS_INIT "${antsm_target_common} -fstack-usage")
set(CMAKE_CXX_FLAGS_INIT
    "${antsm_target_common} -fno-exceptions -fno-rtti -fno-threadsafe-statics -fstack-usage -fcallgraph-info=su")
set(CMAKE_ASM_FLAGS_INIT "${antsm_target_common}")
# newlib (nano variant: small, no heap unless malloc is called) with no system calls; the
# board support provides semihosting and the start-up code.
set(CMAKE_EXE_LINKER_FLAGS_INIT
    "${antsm_target_common} --specs=nano.specs -nostartfiles -Wl,--gc-sections -Wl,--print-memory-usage")

set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
# Eigen is header-only: the host's Debian package is found as for a host build.
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
