// The sweep table format shared by `antsm sweep` (sweep.hpp) and `antsm sweep-merge`
// (sweep_merge.hpp): table.csv, table.md and sweep.toml.
#include "sil/tool/sweep_table.hpp"

#include "sil/scenario/toml_reader.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iomanip>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string_view>

namespace antsm::sil {

std::string csv_escape(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) {
    return s;
  }
  std::string out = "\"";
  for (const char c : s) {
    out += c == '"' ? std::string("\"\"") : std::string(1, c);
  }
  return out + "\"";
}

std::string manifest_toml(const SweepManifest& m) {
  toml::array sets;
  for (const auto& s : m.sets) {
    sets.push_back(s);
  }
  toml::array axes;
  for (const auto& a : m.axes) {
    toml::array values;
    for (const auto& v : a.values) {
      values.push_back(v);
    }
    axes.push_back(toml::table{{"key", a.key}, {"values", values}});
  }
  const toml::table t{{"scenario", m.scenario},
                      {"file", m.file},
                      {"sets", sets},
                      {"vary", axes},
                      {"repeat", m.repeat},
                      {"seed", static_cast<std::int64_t>(m.seed)},
                      {"shard", m.shard_index},
                      {"shards", m.shard_count},
                      {"runs", static_cast<std::int64_t>(m.runs)}};
  std::ostringstream s;
  s << "# Written by `antsm sweep`, read by `antsm sweep-merge`: what this folder holds.\n"
    << "# vary: the --vary axes (TOML literals); runs: in the whole sweep, all shards.\n"
    << t << "\n";
  return s.str();
}

std::string sweep_csv(const SweepTable& t) {
  std::string csv;
  const auto line = [&csv](const std::vector<std::string>& cells) {
    for (std::size_t c = 0; c < cells.size(); ++c) {
      csv += (c > 0 ? "," : "") + csv_escape(cells[c]);
    }
    csv += "\n";
  };
  line(t.header);
  for (const auto& row : t.rows) {
    line(row);
  }
  return csv;
}

namespace {

// The run kinds' own headline figures, shown when a table has them.
constexpr std::array<std::string_view, 2> kKindHeadlines{"teleop.error.mean",
                                                         "smms.object_position_error.mean"};
constexpr std::size_t kStatusWidth = 60;

std::string md_cell(const std::string& s, std::size_t width = std::string::npos) {
  std::string out;
  for (const char c : s.substr(0, width)) {
    if (c == '|') {
      out += "\\|";
    } else {
      out += c == '\n' || c == '\r' ? ' ' : c;
    }
  }
  return s.size() > width ? out + "..." : out;
}

// A number cell as `antsm sweep` writes them (empty for a failed run; "nan" and "inf" too).
std::optional<double> cell_number(const std::string& s) {
  try {
    std::size_t used = 0;
    const double v = std::stod(s, &used);
    return used == s.size() ? std::optional<double>(v) : std::nullopt;
  } catch (const std::logic_error&) {  // invalid_argument, out_of_range
    return std::nullopt;
  }
}

std::string short_number(double v) {
  std::ostringstream s;
  s << std::setprecision(4) << v;
  return s.str();
}

struct Headlines {
  std::vector<std::pair<std::string, std::size_t>> agents;  // name, its error.mean column
  std::optional<std::size_t> pooled;                        // agents.all.error.mean
  std::vector<std::size_t> kind;                            // kKindHeadlines present
};

Headlines headline_columns(const std::vector<std::string>& header) {
  constexpr std::string_view kPrefix = "agents.";
  constexpr std::string_view kSuffix = ".error.mean";
  Headlines h;
  for (std::size_t c = 0; c < header.size(); ++c) {
    const std::string& k = header[c];
    if (k.size() > kPrefix.size() + kSuffix.size() && k.starts_with(kPrefix) &&
        k.ends_with(kSuffix)) {
      std::string name = k.substr(kPrefix.size(), k.size() - kPrefix.size() - kSuffix.size());
      if (name == "all") {  // every agent's samples pooled (run_report.cpp)
        h.pooled = c;
      } else {
        h.agents.emplace_back(std::move(name), c);
      }
    }
  }
  for (const auto key : kKindHeadlines) {
    const auto it = std::find(header.begin(), header.end(), key);
    if (it != header.end()) {
      h.kind.push_back(static_cast<std::size_t>(it - header.begin()));
    }
  }
  return h;
}

// " all agents | worst agent | its error mean |" of one row: the pooled error mean (else the
// mean of the agents'), the worst agent and its error mean; a NaN error is the worst.
std::string agent_cells(const std::vector<std::string>& row, const Headlines& h) {
  double sum = 0.0;
  std::size_t n = 0;
  double worst = 0.0;
  std::string worst_name = "-";
  for (const auto& [name, column] : h.agents) {
    const auto v = cell_number(row[column]);
    if (!v) {
      continue;
    }
    sum += *v;
    if (n++ == 0 || (!std::isnan(worst) && (std::isnan(*v) || *v > worst))) {
      worst = *v;
      worst_name = name;
    }
  }
  const auto pooled = h.pooled ? cell_number(row[*h.pooled]) : std::nullopt;
  const std::string all = pooled               ? short_number(*pooled)
                          : h.pooled || n == 0 ? std::string("-")
                                               : short_number(sum / static_cast<double>(n));
  return " " + all + " | " + md_cell(worst_name) + " | " + (n > 0 ? short_number(worst) : "-") +
         " |";
}

std::string status_cell(const std::string& status) {
  if (status == "ok") {
    return status;
  }
  const auto colon = status.find(':');
  return "**" + md_cell(status.substr(0, colon)) + "**" +
         (colon == std::string::npos ? "" : md_cell(status.substr(colon), kStatusWidth));
}

}  // namespace

std::string sweep_markdown(const SweepTable& t, const std::string& preamble) {
  const Headlines h = headline_columns(t.header);
  const std::size_t status = t.axes + 3;
  std::ostringstream md;
  md << preamble << "\n\n";
  if (!h.agents.empty()) {
    md << "Headline columns: the error mean (the time mean of the task-space position error "
          "over the metrics window, m) of all agents' samples pooled"
       << (h.pooled ? "" : " (here the mean of the agents' error means)")
       << ", and the agent with the largest error mean and that mean.";
  }
  for (const std::size_t c : h.kind) {
    md << " `" << t.header[c] << "`: the run kind's headline error.";
  }
  md << " All " << (t.header.size() - status - 1) << " metrics of every run are in `table.csv`"
     << "; each run's report is linked in the last column.\n\n| run |";
  for (std::size_t c = 1; c <= status; ++c) {
    md << " " << md_cell(t.header[c]) << " |";
  }
  const bool agents = !h.agents.empty();
  md << (agents ? " error mean, all agents | worst agent | its error mean |" : "");
  for (const std::size_t c : h.kind) {
    md << " " << t.header[c] << " |";
  }
  md << " outputs |\n|";
  const std::size_t columns = status + 2 + (agents ? 3 : 0) + h.kind.size();
  for (std::size_t c = 0; c < columns; ++c) {
    md << " --- |";
  }
  md << "\n";
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const auto& row = t.rows[r];
    md << "|";
    for (std::size_t c = 0; c < status; ++c) {
      md << " " << md_cell(row[c]) << " |";
    }
    md << " " << status_cell(row[status]) << " |" << (agents ? agent_cells(row, h) : "");
    for (const std::size_t c : h.kind) {
      const auto v = cell_number(row[c]);
      md << " " << (v ? short_number(*v) : "-") << " |";
    }
    const std::string& dir = r < t.folders.size() ? t.folders[r] : std::string();
    md << " " << (dir.empty() ? "-" : "[" + md_cell(dir) + "](" + dir + "/report.md)") << " |\n";
  }
  return md.str();
}

namespace {

// One record from pos (at a record's start); advances pos and line past it.
std::vector<std::string> csv_record(const std::string& text, std::size_t& pos, std::size_t& line,
                                    const std::string& file) {
  std::vector<std::string> cells(1);
  const std::size_t first_line = line;
  bool quoted = false;
  bool was_quoted = false;  // the current cell was a quoted one, now closed
  for (; pos < text.size(); ++pos) {
    const char c = text[pos];
    if (quoted) {
      if (c == '"' && pos + 1 < text.size() && text[pos + 1] == '"') {
        cells.back() += '"';
        ++pos;
      } else if (c == '"') {
        quoted = false;
        was_quoted = true;
      } else {
        line += c == '\n' ? 1 : 0;
        cells.back() += c;
      }
    } else if (c == ',') {
      cells.emplace_back();
      was_quoted = false;
    } else if (c == '\n' || (c == '\r' && pos + 1 < text.size() && text[pos + 1] == '\n')) {
      pos += c == '\r' ? 2 : 1;
      ++line;
      return cells;
    } else if (c == '"' && cells.back().empty() && !was_quoted) {
      quoted = true;
    } else if (c == '"' || was_quoted) {
      throw std::runtime_error(file + ":" + std::to_string(line) + ": field " +
                               std::to_string(cells.size()) + " has " +
                               (c == '"' ? "a quote inside an unquoted field"
                                         : std::string("text after its closing quote")) +
                               "; expected CSV quoting (a quoted field, \"\" for a quote)");
    } else {
      cells.back() += c;
    }
  }
  if (quoted) {
    throw std::runtime_error(file + ":" + std::to_string(first_line) + ": field " +
                             std::to_string(cells.size()) +
                             " opens a quote that is never closed; expected a closing \"");
  }
  ++line;
  return cells;
}

}  // namespace

std::vector<CsvRecord> parse_csv(const std::string& text, const std::string& file) {
  std::vector<CsvRecord> records;
  std::size_t pos = 0;
  std::size_t line = 1;
  while (pos < text.size()) {
    const std::size_t at = line;
    records.push_back({at, csv_record(text, pos, line, file)});
  }
  return records;
}

SweepManifest read_manifest(const std::filesystem::path& file) {
  const toml::table doc = load_toml(file.string());
  TableReader r(doc, "", file.string());
  SweepManifest m;
  m.scenario = r.string("scenario");
  m.file = r.string_or("file", "");
  m.sets = r.strings_or("sets", {});
  for (TableReader& axis : r.tables("vary")) {
    m.axes.push_back({axis.string("key"), axis.strings_or("values", {})});
    if (m.axes.back().values.empty()) {
      axis.fail("values", "is empty; expected the axis's values (TOML literals)");
    }
    axis.finish();
  }
  constexpr std::int64_t kMaxInt = std::numeric_limits<int>::max();
  m.repeat = static_cast<int>(r.integer("repeat", 1, kMaxInt));
  m.seed =
      static_cast<std::uint64_t>(r.integer("seed", 0, std::numeric_limits<std::int64_t>::max()));
  m.shard_count = static_cast<int>(r.integer("shards", 1, kMaxInt));
  m.shard_index = static_cast<int>(r.integer("shard", 1, m.shard_count));
  m.runs = static_cast<std::size_t>(r.integer("runs", 0, std::numeric_limits<std::int64_t>::max()));
  r.finish();
  return m;
}

}  // namespace antsm::sil
