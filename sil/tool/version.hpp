// The tool's version (the firmware's, firmware/node/firmware_version.hpp, which CMake's
// project() reads) and the git revision it was built from ("unknown" outside a git clone).
// Defined in a translation unit generated at build time (toolchain/cmake/AntsmRevision.cmake).
#pragma once

#include <string_view>

namespace antsm::sil {

std::string_view antsm_version();
std::string_view antsm_revision();

}  // namespace antsm::sil
