#include "sil/tool/scenario_list.hpp"

#include "sil/common/data_dir.hpp"

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace antsm::sil {

namespace fs = std::filesystem;

std::string scenario_title(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  std::string title;
  while (std::getline(in, line)) {
    if (!line.starts_with("#")) {
      if (title.empty()) {
        continue;  // blank lines before the comment
      }
      break;
    }
    const std::string_view text = std::string_view(line).substr(1);
    const auto first = text.find_first_not_of(' ');
    if (first == std::string_view::npos) {
      if (!title.empty()) {
        break;  // "#" alone ends the first paragraph
      }
      continue;
    }
    title += (title.empty() ? "" : " ") + std::string(text.substr(first));
  }
  return title;
}

std::vector<ScenarioEntry> bundled_scenarios() {
  std::vector<ScenarioEntry> entries;
  for (const auto& e : fs::directory_iterator(bundled_scenario_dir())) {
    // Regular files only: a FIFO or device named *.toml would block or never end.
    if (e.path().extension() == ".toml" && e.is_regular_file()) {
      entries.push_back({e.path().stem().string(), scenario_title(e.path()), e.path()});
    }
  }
  std::ranges::sort(entries, {}, &ScenarioEntry::name);
  return entries;
}

std::vector<std::string> wrap_words(std::string_view text, std::size_t width) {
  std::vector<std::string> lines;
  std::istringstream words{std::string(text)};
  std::string word;
  std::string line;
  while (words >> word) {
    if (!line.empty() && line.size() + 1 + word.size() > width) {
      lines.push_back(line);
      line.clear();
    }
    line += (line.empty() ? "" : " ") + word;
  }
  if (!line.empty()) {
    lines.push_back(line);
  }
  return lines;
}

std::size_t output_width() {
  constexpr std::size_t kDefault = 80;
  constexpr std::size_t kWidest = 1000;
  // NOLINTNEXTLINE(concurrency-mt-unsafe): the CLI's one thread, before any run starts
  if (const char* columns = std::getenv("COLUMNS"); columns != nullptr) {
    const std::string_view s(columns);
    if (!s.empty() && s.size() < 4 &&
        std::ranges::all_of(s, [](char c) { return c >= '0' && c <= '9'; })) {
      const auto n = static_cast<std::size_t>(std::stoul(std::string(s)));
      if (n > 0 && n <= kWidest) {
        return n;
      }
    }
  }
  winsize ws{};
  // NOLINTNEXTLINE(cppcoreguidelines-pro-type-vararg): ioctl(2) is the terminal's interface
  if (::isatty(STDOUT_FILENO) == 1 && ::ioctl(STDOUT_FILENO, TIOCGWINSZ, &ws) == 0 &&
      ws.ws_col > 0) {
    return ws.ws_col;
  }
  return kDefault;
}

void print_scenario_list(std::ostream& out, const std::vector<ScenarioEntry>& entries,
                         std::size_t width) {
  std::size_t name_width = 0;
  for (const auto& e : entries) {
    name_width = std::max(name_width, e.name.size());
  }
  name_width += 2;
  constexpr std::size_t kNarrowest = 30;  // below this the titles go under the names
  const bool beside = width >= name_width + kNarrowest;
  const std::size_t text_width = beside ? width - name_width : std::max(width, kNarrowest) - 4;
  const std::string indent(beside ? name_width : 4, ' ');
  for (const auto& e : entries) {
    const std::vector<std::string> lines = wrap_words(e.title, text_width);
    out << e.name;
    for (std::size_t i = 0; i < lines.size(); ++i) {
      if (i == 0 && beside) {
        out << std::string(name_width - e.name.size(), ' ') << lines[i] << "\n";
      } else {
        out << (i == 0 ? "\n" : "") << indent << lines[i] << "\n";
      }
    }
    if (lines.empty()) {
      out << "\n";
    }
  }
}

}  // namespace antsm::sil
