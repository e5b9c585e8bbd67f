// Where the tool's data lives: the bundled scenarios, the plot script, the EDS files and the
// MJCF models. Found relative to the program (or shared object) that runs, never through the
// path of the source tree it was built from:
//   1. $ANTSM_DATA_DIR when it is set (it must then hold antsm's data);
//   2. <dir>/../share/antsm for the folder of the running binary and up to two of its parents:
//      an installed /usr/bin/antsm finds /usr/share/antsm, a Python module in
//      /usr/lib/python3/dist-packages too, and build/sil/antsm finds build/share/antsm, which
//      the build tree stages (sil/CMakeLists.txt).
// The layout below share/antsm is the install's (sil/CMakeLists.txt, install rules).
#pragma once

#include <filesystem>
#include <string>

namespace antsm::sil {

// The data folder; throws std::runtime_error naming every place looked at when there is none.
const std::filesystem::path& data_dir();

// The bundled scenarios (data_dir()/scenarios).
std::filesystem::path bundled_scenario_dir();

// A scenario argument as the CLI takes it: an existing file, or the name of a bundled scenario
// (data_dir()/scenarios/NAME.toml). Throws ScenarioError when it is neither.
std::string resolve_scenario(const std::string& arg);

}  // namespace antsm::sil
