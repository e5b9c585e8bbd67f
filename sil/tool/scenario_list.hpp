// `antsm list`: the bundled scenarios, each with the title paragraph of its header comment,
// wrapped to the terminal's width instead of cut.
#pragma once

#include <cstddef>
#include <filesystem>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace antsm::sil {

struct ScenarioEntry {
  std::string name;  // the file's stem, as `antsm run NAME` takes it
  std::string title;
  std::filesystem::path file;
};

// The first paragraph of a scenario file's leading comment, its lines joined by spaces.
std::string scenario_title(const std::filesystem::path& file);

// Every *.toml of the bundled scenario folder (sil/common/data_dir.hpp), sorted by name.
std::vector<ScenarioEntry> bundled_scenarios();

// Greedy word wrap into lines of at most width characters (a longer word gets its own line).
std::vector<std::string> wrap_words(std::string_view text, std::size_t width);

// $COLUMNS, else the width of the terminal on standard output, else 80.
std::size_t output_width();

// The table of `antsm list`: name column, then the title wrapped within width.
void print_scenario_list(std::ostream& out, const std::vector<ScenarioEntry>& entries,
                         std::size_t width);

}  // namespace antsm::sil
