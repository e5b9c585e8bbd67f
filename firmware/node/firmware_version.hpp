// The firmware's version: the one place it is written. CMake reads the project version
// from this line (CMakeLists.txt), the devices report it in 0x100A (software version) and
// the EDS files carry it.
#pragma once

namespace antsm::node {

inline constexpr const char* kFirmwareVersion = "0.1.0";

}  // namespace antsm::node
