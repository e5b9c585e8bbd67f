#include "sil/common/data_dir.hpp"

#include "sil/scenario/toml_reader.hpp"

#include <dlfcn.h>  // dladdr (glibc, _GNU_SOURCE)

#include <array>
#include <cstdlib>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <vector>

namespace antsm::sil {

namespace {

namespace fs = std::filesystem;

// What makes a folder antsm's data folder.
bool holds_data(const fs::path& dir) {
  std::error_code ec;
  return fs::is_directory(dir / "scenarios", ec) &&
         fs::is_regular_file(dir / "plot_timeseries.py", ec);
}

// The running binaries: the shared object holding this code (a Python module), then the program.
std::vector<fs::path> own_locations() {
  std::vector<fs::path> where;
  static const int anchor = 0;
  Dl_info info{};
  if (dladdr(&anchor, &info) != 0 && info.dli_fname != nullptr &&
      std::string_view(info.dli_fname).starts_with('/')) {
    where.emplace_back(info.dli_fname);
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    where.push_back(exe);
  }
  return where;
}

fs::path find_data_dir() {
  // NOLINTNEXTLINE(concurrency-mt-unsafe): read once, under data_dir()'s static initialisation
  if (const char* env = std::getenv("ANTSM_DATA_DIR"); env != nullptr && *env != '\0') {
    if (!holds_data(env)) {
      throw std::runtime_error(std::string("ANTSM_DATA_DIR=") + env +
                               ": no scenarios/ folder and plot_timeseries.py there; expected "
                               "antsm's data folder (an install's share/antsm)");
    }
    return {env};
  }
  std::string looked;
  constexpr int kParents = 2;
  for (const fs::path& binary : own_locations()) {
    std::error_code ec;
    fs::path dir = fs::weakly_canonical(binary, ec).parent_path();
    for (int up = 0; up <= kParents && !dir.empty(); ++up, dir = dir.parent_path()) {
      const fs::path candidate = dir.parent_path() / "share" / "antsm";
      if (holds_data(candidate)) {
        return candidate;
      }
      looked += (looked.empty() ? "" : ", ") + candidate.string();
      if (dir == dir.root_path()) {
        break;
      }
    }
  }
  throw std::runtime_error(
      "antsm's data folder (scenarios/, plot_timeseries.py) not found; "
      "looked in " +
      (looked.empty() ? std::string("no place (the binary's path is unknown)") : looked) +
      "; set ANTSM_DATA_DIR to an install's share/antsm");
}

}  // namespace

const fs::path& data_dir() {
  static const fs::path dir = find_data_dir();
  return dir;
}

fs::path bundled_scenario_dir() {
  return data_dir() / "scenarios";
}

std::string resolve_scenario(const std::string& arg) {
  std::error_code ec;
  if (fs::exists(arg, ec)) {
    return arg;
  }
  const fs::path bundled = bundled_scenario_dir() / (arg + ".toml");
  if (fs::exists(bundled, ec)) {
    // Relative to the working directory when it is below it (a clone's build tree), else absolute.
    const fs::path relative = fs::proximate(bundled, ec);
    const bool below = !ec && !relative.empty() && *relative.begin() != "..";
    return below ? relative.string() : bundled.string();
  }
  throw ScenarioError("no scenario file '" + arg +
                      "' and no bundled scenario of that name (see `antsm list`)");
}

}  // namespace antsm::sil
