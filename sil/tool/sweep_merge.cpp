#include "sil/tool/sweep_merge.hpp"

#include "sil/report/atomic_file.hpp"
#include "sil/tool/exit_codes.hpp"
#include "sil/tool/sweep.hpp"
#include "sil/tool/sweep_table.hpp"

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace antsm::sil {

namespace {

namespace fs = std::filesystem;

struct Shard {
  fs::path dir;
  std::string table;  // dir / table.csv, as shown in messages
  SweepManifest manifest;
  std::vector<CsvRecord> records;  // the header first
};

// A failed check: the input is refused and nothing is written (Rejected, exit_codes.hpp).
[[noreturn]] void fail(const std::string& what) {
  throw Rejected("sweep-merge: " + what);
}

std::string read_text(const fs::path& file, const fs::path& dir) {
  const std::ifstream in(file, std::ios::binary);
  if (!in) {
    fail(file.string() + ": cannot read it; expected the table.csv that `antsm sweep --out " +
         dir.string() + "` writes");
  }
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

Shard load_shard(const fs::path& dir) {
  if (!fs::is_directory(dir)) {
    fail(dir.string() + ": no such folder; expected a shard's --out folder");
  }
  Shard s{dir, (dir / "table.csv").string(), {}, {}};
  const fs::path toml = dir / "sweep.toml";
  if (!fs::exists(toml)) {
    fail(toml.string() + ": missing; expected a folder written by `antsm sweep --shard K/N` " +
         "(table.csv, table.md, sweep.toml)");
  }
  try {
    s.manifest = read_manifest(toml);
    s.records = parse_csv(read_text(s.table, dir), s.table);
  } catch (const Rejected&) {
    throw;
  } catch (const std::exception& e) {
    fail(e.what());
  }
  if (s.records.empty()) {
    fail(s.table + ": empty; expected a header line and one line per run");
  }
  return s;
}

std::string joined(const std::vector<std::string>& v) {
  std::string out = "[";
  for (std::size_t k = 0; k < v.size(); ++k) {
    out += (k > 0 ? ", " : "") + v[k];
  }
  return out + "]";
}

std::string axes_text(const std::vector<SweepAxis>& axes) {
  std::vector<std::string> parts;
  parts.reserve(axes.size());
  for (const auto& a : axes) {
    parts.push_back(a.key + "=" + joined(a.values));
  }
  return joined(parts);
}

// The sweep.toml fields all shards share, as (key, shown value).
std::vector<std::pair<std::string, std::string>> identity(const SweepManifest& m) {
  return {{"scenario", m.scenario},         {"sets", joined(m.sets)},
          {"vary", axes_text(m.axes)},      {"repeat", std::to_string(m.repeat)},
          {"seed", std::to_string(m.seed)}, {"shards", std::to_string(m.shard_count)},
          {"runs", std::to_string(m.runs)}};
}

void check_manifests(const std::vector<Shard>& shards) {
  const Shard& first = shards.front();
  const std::size_t expected = sweep_run_count(first.manifest.axes, first.manifest.repeat);
  if (first.manifest.runs != expected) {
    fail((first.dir / "sweep.toml").string() + ": runs = " + std::to_string(first.manifest.runs) +
         "; expected " + std::to_string(expected) + " (the axes' value counts times repeat)");
  }
  const auto reference = identity(first.manifest);
  std::map<int, const Shard*> seen;
  for (const Shard& s : shards) {
    const auto mine = identity(s.manifest);
    for (std::size_t k = 0; k < mine.size(); ++k) {
      if (mine[k] != reference[k]) {
        fail((s.dir / "sweep.toml").string() + ": " + mine[k].first + " = " + mine[k].second +
             ", but " + (first.dir / "sweep.toml").string() + " has " + reference[k].second +
             "; expected the shards of one sweep");
      }
    }
    const auto [it, fresh] = seen.emplace(s.manifest.shard_index, &s);
    if (!fresh) {
      fail(s.dir.string() + " is shard " + std::to_string(s.manifest.shard_index) + "/" +
           std::to_string(s.manifest.shard_count) + ", as is " + it->second->dir.string() +
           "; expected each shard once");
    }
  }
}

std::vector<std::string> fixed_header(const SweepManifest& m) {
  std::vector<std::string> h{"run"};
  for (const auto& a : m.axes) {
    h.push_back(a.key);
  }
  h.insert(h.end(), {"repeat", "seed", "status"});
  return h;
}

bool all_failed(const Shard& s) {
  return std::none_of(s.records.begin() + 1, s.records.end(), [&](const CsvRecord& r) {
    return r.cells.size() == s.records.front().cells.size() && r.cells.back() == "ok";
  });
}

// The shard whose header is the reference: the first with metric columns (a shard whose runs
// all failed has none).
const Shard& reference_shard(const std::vector<Shard>& shards) {
  const std::size_t fixed = fixed_header(shards.front().manifest).size();
  const auto it = std::find_if(shards.begin(), shards.end(), [&](const Shard& s) {
    return s.records.front().cells.size() > fixed;
  });
  return it != shards.end() ? *it : shards.front();
}

void compare_columns(const Shard& s, const std::vector<std::string>& expected, bool prefix,
                     const std::string& from) {
  const std::vector<std::string>& h = s.records.front().cells;
  const std::size_t n = prefix ? expected.size() : std::max(h.size(), expected.size());
  for (std::size_t c = 0; c < n; ++c) {
    if (c >= h.size() || c >= expected.size() || h[c] != expected[c]) {
      fail(s.table + ":" + std::to_string(s.records.front().line) + ": column " +
           std::to_string(c + 1) + " is " + (c < h.size() ? "'" + h[c] + "'" : "absent") +
           ", expected " + (c < expected.size() ? "'" + expected[c] + "'" : "no column") +
           " (as in " + from + ")");
    }
  }
}

// The run, varied keys, repeat, seed and status columns are those of the shard's sweep.toml,
// the metric columns those of the reference (none in a shard whose runs all failed).
void check_header(const Shard& s, const Shard& reference) {
  const std::vector<std::string> fixed = fixed_header(s.manifest);
  compare_columns(s, fixed, true, "the axes of " + (s.dir / "sweep.toml").string());
  if (s.records.front().cells.size() != fixed.size() || !all_failed(s)) {
    compare_columns(s, reference.records.front().cells, false, reference.table);
  }
}

struct Row {
  std::vector<std::string> cells;
  std::string where;  // file:line
  const Shard* shard = nullptr;
};

std::size_t run_index(const std::string& cell, const std::string& where, std::size_t runs) {
  const bool digits =
      !cell.empty() && cell.size() < 19 &&
      std::all_of(cell.begin(), cell.end(), [](char c) { return c >= '0' && c <= '9'; });
  const std::size_t i = digits ? std::stoull(cell) : runs;
  if (i >= runs) {
    fail(where + ": run = '" + cell + "'; expected a run index from 0 to " +
         std::to_string(runs - 1));
  }
  return i;
}

// Checks a row against the run its index names: its shard, varied values, repeat and seed.
void check_row(const std::vector<std::string>& cells, std::size_t i, const Shard& s,
               const std::string& where) {
  const SweepManifest& m = s.manifest;
  const auto n = static_cast<std::size_t>(m.shard_count);
  if (i % n != static_cast<std::size_t>(m.shard_index - 1)) {
    fail(where + ": run " + std::to_string(i) + " belongs to shard " + std::to_string(i % n + 1) +
         "/" + std::to_string(n) + ", not to this shard " + std::to_string(m.shard_index) + "/" +
         std::to_string(n) + " (run mod N = K-1)");
  }
  const RunPoint p = sweep_run_point(m.axes, m.repeat, m.seed, i);
  std::vector<std::string> expected = p.values;
  expected.insert(expected.end(), {std::to_string(p.repeat), std::to_string(p.seed)});
  const std::vector<std::string> header = fixed_header(m);
  for (std::size_t c = 0; c < expected.size(); ++c) {
    if (cells[c + 1] != expected[c]) {
      fail(where + ": run " + std::to_string(i) + " has " + header[c + 1] + " = " + cells[c + 1] +
           ", expected " + expected[c] + " (run " + std::to_string(i) +
           " of the sweep in its sweep.toml)");
    }
  }
}

void collect_rows(const Shard& s, std::size_t columns, std::map<std::size_t, Row>& rows) {
  const std::size_t width = s.records.front().cells.size();
  for (std::size_t k = 1; k < s.records.size(); ++k) {
    const CsvRecord& r = s.records[k];
    const std::string where = s.table + ":" + std::to_string(r.line);
    if (r.cells.size() != width) {
      fail(where + ": " + std::to_string(r.cells.size()) + " fields, expected " +
           std::to_string(width) + " (the header's)");
    }
    const std::size_t i = run_index(r.cells.front(), where, s.manifest.runs);
    check_row(r.cells, i, s, where);
    Row row{r.cells, where, &s};
    row.cells.resize(columns);  // a shard without metric columns: empty cells
    const auto [it, fresh] = rows.emplace(i, std::move(row));
    if (!fresh) {
      fail(where + ": run " + std::to_string(i) + " again (first at " + it->second.where +
           "); expected each run once");
    }
  }
}

// Why run i is missing: its shard was not given, or its shard's table lacks it.
std::string missing_reason(std::size_t i, const std::vector<Shard>& shards) {
  const auto n = static_cast<std::size_t>(shards.front().manifest.shard_count);
  const int k = static_cast<int>(i % n) + 1;
  const auto it = std::find_if(shards.begin(), shards.end(),
                               [&](const Shard& s) { return s.manifest.shard_index == k; });
  return it == shards.end() ? "shard " + std::to_string(k) + "/" + std::to_string(n) + " not merged"
                            : "not in " + it->table;
}

std::string missing_list(const std::vector<std::size_t>& missing,
                         const std::vector<Shard>& shards) {
  constexpr std::size_t kShown = 12;
  std::string out;
  for (std::size_t k = 0; k < std::min(missing.size(), kShown); ++k) {
    out += (k > 0 ? ", " : "") + std::to_string(missing[k]) + " (" +
           missing_reason(missing[k], shards) + ")";
  }
  return missing.size() > kShown ? out + ", ..." : out;
}

std::string relative_to(const fs::path& p, const fs::path& base) {
  return fs::absolute(p)
      .lexically_normal()
      .lexically_relative(fs::absolute(base).lexically_normal())
      .generic_string();
}

// The merged rows in run order, with a "missing" row for each run no shard has.
SweepTable merged_table(const std::vector<Shard>& shards, const std::vector<std::string>& header,
                        const std::map<std::size_t, Row>& rows, const fs::path& out) {
  const SweepManifest& m = shards.front().manifest;
  SweepTable t;
  t.header = header;
  t.axes = m.axes.size();
  for (std::size_t i = 0; i < m.runs; ++i) {
    const auto it = rows.find(i);
    if (it != rows.end()) {
      const fs::path dir = it->second.shard->dir / "runs" / std::to_string(i);
      t.folders.push_back(fs::is_directory(dir) ? relative_to(dir, out) : "");
      t.rows.push_back(it->second.cells);
      continue;
    }
    const RunPoint p = sweep_run_point(m.axes, m.repeat, m.seed, i);
    std::vector<std::string> row{std::to_string(i)};
    row.insert(row.end(), p.values.begin(), p.values.end());
    row.insert(row.end(), {std::to_string(p.repeat), std::to_string(p.seed),
                           "missing: " + missing_reason(i, shards)});
    row.resize(header.size());
    t.rows.push_back(std::move(row));
    t.folders.emplace_back();
  }
  return t;
}

std::string preamble(const std::vector<Shard>& shards, const fs::path& out,
                     const MergeSummary& sum) {
  const SweepManifest& m = shards.front().manifest;
  std::ostringstream p;
  p << "# Sweep of " << m.scenario << "\n\nScenario `" << m.file << "`, merged by `antsm "
    << "sweep-merge` from " << shards.size() << " of " << m.shard_count << " shards:";
  for (const Shard& s : shards) {
    p << " `" << relative_to(s.dir, out) << "` (shard " << s.manifest.shard_index << "/"
      << m.shard_count << ", runs: " << s.records.size() - 1 << ");";
  }
  p << " " << sum.runs << " of " << m.runs << " runs, " << sum.failed << " failed.";
  if (!sum.missing.empty()) {
    p << "\n\n**Incomplete: " << sum.missing.size() << " of " << m.runs
      << " runs missing** (rows with status `missing`): " << missing_list(sum.missing, shards)
      << ".";
  }
  return p.str();
}

}  // namespace

MergeSummary merge_sweep_shards(const std::vector<fs::path>& shard_dirs, const fs::path& out,
                                bool allow_missing) {
  if (shard_dirs.empty()) {
    fail("no shard folders given; expected OUT SHARD_DIR...");
  }
  std::vector<Shard> shards;
  for (const fs::path& dir : shard_dirs) {
    if (fs::exists(out) && fs::exists(dir) && fs::equivalent(out, dir)) {
      fail("OUT " + out.string() + " is the shard folder " + dir.string() +
           "; expected a folder of its own for the merged table");
    }
    shards.push_back(load_shard(dir));
  }
  check_manifests(shards);
  std::sort(shards.begin(), shards.end(), [](const Shard& a, const Shard& b) {
    return a.manifest.shard_index < b.manifest.shard_index;
  });
  const Shard& reference = reference_shard(shards);
  std::map<std::size_t, Row> rows;
  for (const Shard& s : shards) {
    check_header(s, reference);
    collect_rows(s, reference.records.front().cells.size(), rows);
  }
  const SweepManifest& m = shards.front().manifest;
  MergeSummary sum;
  sum.shards = shards.size();
  sum.runs = rows.size();
  for (std::size_t i = 0; i < m.runs; ++i) {
    if (!rows.contains(i)) {
      sum.missing.push_back(i);
    }
  }
  if (!sum.missing.empty() && !allow_missing) {
    fail(std::to_string(sum.missing.size()) + " of " + std::to_string(m.runs) +
         " runs missing: " + missing_list(sum.missing, shards) +
         "; expected every run: give every shard's folder, or --allow-missing to write the " +
         "table with the missing runs marked");
  }
  const SweepTable t = merged_table(shards, reference.records.front().cells, rows, out);
  sum.failed = static_cast<std::size_t>(std::count_if(
      rows.begin(), rows.end(), [&](const auto& r) { return r.second.cells[t.axes + 3] != "ok"; }));
  const std::string csv = sweep_csv(t);
  const std::string md = sweep_markdown(t, preamble(shards, out, sum));
  fs::create_directories(out);
  write_file_atomically(out / "table.csv", csv);
  write_file_atomically(out / "table.md", md);
  return sum;
}

}  // namespace antsm::sil
