cmake_minimum_required(VERSION 3.25)
# The version is written once, in the firmware (the devices report it in 0x100A).
file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/firmware/node/firmware_version.hpp" _antsm_version_line
     REGEX "kFirmwareVersion = \"[0-9]+\\.[0-9]+\\.[0-9]+\"")
if(NOT _antsm_version_line MATCHES "\"([0-9]+\\.[0-9]+\\.[0-9]+)\"")
  message(FATAL_ERROR "firmware/node/firmware_version.hpp: no kFirmwareVersion = \"X.Y.Z\" line")
endif()
project(antsm VERSION ${CMAKE_MATCH_1} DESCRIPTION "Networked manipulator and teleoperation firmware with a SIL harness"
        LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Host builds hold the HAL backends, the SIL harness and the tests; a cross build for a
# Cortex-M target builds the firmware libraries only (see toolchain/).
if(CMAKE_CROSSCOMPILING)
  set(antsm_host_default OFF)
else()
  set(antsm_host_default ON)
endif()
option(ANTSM_HOST "Build the host-only parts: HAL backends, SIL, tools and tests" ${antsm_host_default})
set(ANTSM_SANITIZERS "" CACHE STRING "Sanitizers for host code, e.g. address,undefined")
# The tests, benchmarks and their tools (GoogleTest, Catch2, Google Benchmark, MuJoCo); off in
# the demo preset, which builds the tool only and so needs a few Debian packages.
option(ANTSM_TESTS "Build the tests and benchmarks (tests/)" ON)
option(ANTSM_SCENARIO_SPECS "Build the Catch2 scenario specs (full SIL runs)" ON)
option(ANTSM_BENCHMARKS "Build the Google Benchmark programs" ON)
# The GoogleTest unit tests of the firmware. `make test` builds them in the sanitizer build
# only: at -O3 they were half of the optimised build's compile time and add no check the
# -O1 ASan+UBSan run lacks. The link-level no-heap check of the optimised library stays.
option(ANTSM_UNIT_TESTS "Build the GoogleTest unit tests of the firmware" ON)
# The vcan node processes and the live-SocketCAN tests (tests/vcan). `make test` runs the vcan
# suite from the optimised build only, so the sanitizer build leaves them out.
option(ANTSM_VCAN_NODES "Build the vcan node processes and the live SocketCAN tests" ON)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/toolchain/cmake")
include(AntsmCompilerCache)
include(AntsmCompileOptions)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

add_subdirectory(firmware)

# Cortex-M: the board support, the images and the on-target tests (toolchain/README.md).
if(CMAKE_CROSSCOMPILING)
  add_subdirectory(toolchain)
  add_subdirectory(tests/target)
endif()

if(ANTSM_HOST)
  enable_testing()
  add_subdirectory(hal)
  add_subdirectory(sil)
  if(ANTSM_TESTS)
    add_subdirectory(tests)
  endif()
  include(AntsmPackaging)
endif()
