// The checks the tool makes before any run starts, so that a bad output path fails at once
// with exit code 2 (Rejected, exit_codes.hpp) instead of after the simulation. The scenario,
// --set, --vary and --case checks are the loader's (commands.cpp, sweep.hpp check_sweep).
#pragma once

#include <filesystem>
#include <string>

namespace antsm::sil {

// A folder the tool writes into (a sweep's or a case batch's --out): it is a writable folder,
// or can be created (its nearest existing ancestor is a writable folder). Throws Rejected
// "OPTION PATH: why".
void check_output_folder(const std::string& option, const std::filesystem::path& dir);

// One run's folder (run_folder.hpp): its parent can be written or created, and it is absent,
// empty or an earlier run's folder (which the run replaces).
void check_run_folder(const std::string& option, const std::filesystem::path& dir);

// A file the tool writes (--capture): its folder as check_output_folder, and it is not a folder.
void check_output_file(const std::string& option, const std::filesystem::path& file);

}  // namespace antsm::sil
