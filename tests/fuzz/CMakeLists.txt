# libFuzzer targets for every decoder (DESIGN.md, "Tests"): CAN frames, the SDO server, agent
# packets, the joint-board and arm-controller nodes, and the SIL scenario loader. A separate
# project, so that it builds with clang alone and compiles only what the targets need,
# straight from the repository:
#   cmake -S tests/fuzz -B build/fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++
#   cmake --build build/fuzz
# scripts/run_fuzz.sh builds and runs them for a bounded time.
cmake_minimum_required(VERSION 3.25)
project(antsm_fuzz LANGUAGES CXX)

if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "the fuzz targets need clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Fuzz)  # no build-type flags: fuzz_flags below say everything
endif()

get_filename_component(antsm_root "${CMAKE_CURRENT_SOURCE_DIR}/../.." ABSOLUTE)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
# ccache, as for the main project (toolchain/cmake/AntsmCompilerCache.cmake).
list(APPEND CMAKE_MODULE_PATH "${antsm_root}/toolchain/cmake")
include(AntsmCompilerCache)

# Instrumentation and sanitizers for every object; libFuzzer's main at link time.
add_library(fuzz_flags INTERFACE)
target_compile_options(fuzz_flags INTERFACE
  -O1 -g -fno-omit-frame-pointer
  -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion -Wold-style-cast -Werror)
target_link_options(fuzz_flags INTERFACE -fsanitize=fuzzer,address,undefined)
target_include_directories(fuzz_flags INTERFACE "${antsm_root}" "${antsm_root}/hal/include")
target_link_libraries(fuzz_flags INTERFACE Eigen3::Eigen)

# What firmware code is compiled with (toolchain/cmake/AntsmCompileOptions.cmake).
add_library(fuzz_firmware_flags INTERFACE)
target_compile_options(fuzz_firmware_flags INTERFACE -fno-exceptions -fno-rtti)
target_compile_definitions(fuzz_firmware_flags INTERFACE EIGEN_NO_MALLOC EIGEN_MPL2_ONLY
                                                         EIGEN_NO_IO)
target_link_libraries(fuzz_firmware_flags INTERFACE fuzz_flags)

# The firmware decoders and nodes are header-only: one source file per target.
foreach(target fuzz_can_frames fuzz_sdo_server fuzz_agent_packet fuzz_joint_board)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE fuzz_firmware_flags)
endforeach()
# Speed: see the list's comment (about twice the executions per second).
set(joint_board_ignore "${CMAKE_CURRENT_SOURCE_DIR}/joint_board_coverage_ignore.txt")
target_compile_options(fuzz_joint_board PRIVATE "-fsanitize-coverage-ignorelist=${joint_board_ignore}")
set_source_files_properties(fuzz_joint_board.cpp PROPERTIES OBJECT_DEPENDS "${joint_board_ignore}")

# The scenario loader is host code (exceptions, RTTI), linked with Debian's toml++ shared
# library like the antsm tool. Not compiled here with instrumentation on purpose: toml++ 3.3.0
# reaches __builtin_unreachable and a failed debug assertion on inputs like "\u00A7" and
# "[{" (upstream issues 190 and 295, PR 301), which would stop every run inside the library
# instead of fuzzing the loader; what the loader does with toml++'s answers is the target.
find_package(tomlplusplus REQUIRED)
# fuzz_scenario also runs a short simulation of every scenario that loads, so it links the
# SIL's engine as the antsm tool does: the firmware library (its objects without exceptions or
# RTTI, Eigen forbidden to allocate everywhere, as firmware/CMakeLists.txt builds it), the
# loopback CAN bus, and the SIL's scenario, network, engine, kind and report sources (the
# report's summary values hold the metrics the non-finite rule checks; run.mat's writer
# brings libmatio, Debian's libmatio-dev, as for the tool; the target writes no outputs).
# Globbed, so that a file split in two keeps building. About 60 more instrumented objects than
# the loader alone (the firmware, the engine, the kinds, the report): minutes of a cold build
# on two cores, which the compiler cache then serves.
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium)
file(GLOB_RECURSE firmware_sources CONFIGURE_DEPENDS "${antsm_root}/firmware/*.cpp")
add_library(fuzz_firmware STATIC ${firmware_sources})
target_compile_options(fuzz_firmware PRIVATE -fno-exceptions -fno-rtti)
target_compile_definitions(fuzz_firmware PUBLIC EIGEN_NO_MALLOC EIGEN_MPL2_ONLY PRIVATE EIGEN_NO_IO)
target_link_libraries(fuzz_firmware PUBLIC fuzz_flags)

file(GLOB scenario_sources CONFIGURE_DEPENDS "${antsm_root}/sil/scenario/*.cpp"
     "${antsm_root}/sil/net/*.cpp" "${antsm_root}/sil/common/*.cpp")
# The link's keys (sil/net/link_keys.cpp) and the SIL's MAC (sil/kinds/link_auth.cpp) are
# libsodium's on hosts (hal/sodium).
add_library(fuzz_scenario_loader STATIC ${scenario_sources}
  "${antsm_root}/hal/sodium/sodium_mac.cpp")
target_link_libraries(fuzz_scenario_loader PUBLIC fuzz_firmware tomlplusplus::tomlplusplus
  PkgConfig::SODIUM)

file(GLOB_RECURSE engine_sources CONFIGURE_DEPENDS "${antsm_root}/sil/sim/*.cpp"
     "${antsm_root}/sil/kinds/*.cpp")
file(GLOB report_sources CONFIGURE_DEPENDS "${antsm_root}/sil/report/*.cpp")
add_library(fuzz_engine STATIC ${engine_sources} ${report_sources}
  "${antsm_root}/hal/loopback/loopback_bus.cpp")
target_link_libraries(fuzz_engine PUBLIC fuzz_scenario_loader PRIVATE PkgConfig::MATIO)

add_executable(fuzz_scenario fuzz_scenario.cpp)
target_link_libraries(fuzz_scenario PRIVATE fuzz_engine)
