// The repository this build was configured from: the bundled scenarios, the plot script and
// the MJCF models live there. Defined in one generated translation unit of the build
// (source_dir.cpp.in), so no other object's compile command names the clone's path and two
// clones of the repository share their compiled objects through the compiler cache.
#pragma once

#include <filesystem>

namespace antsm::sil {

std::filesystem::path source_dir();

}  // namespace antsm::sil
