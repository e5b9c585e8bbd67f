// The sweep table format shared by `antsm sweep` (sweep.hpp) and `antsm sweep-merge`
// (sweep_merge.hpp), so a merged table reads as one sweep's:
//   table.csv   one row per run: run, the varied keys, repeat, seed, status ("ok",
//               "failed: <error>" or, in a merge with --allow-missing, "missing: <why>"),
//               then every metric of the run's summary (empty cells for a failed run)
//   table.md    the same rows with a few headline columns (sweep_markdown)
//   sweep.toml  what was swept (SweepManifest)
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace antsm::sil {

struct SweepAxis {
  std::string key;
  std::vector<std::string> values;  // TOML literals
};

// sweep.toml: what a sweep folder holds.
struct SweepManifest {
  std::string scenario;  // the scenario's name
  std::string file;      // its file as given to the sweep (informative: paths differ by host)
  std::vector<std::string> sets;
  std::vector<SweepAxis> axes;
  int repeat = 1;
  std::uint64_t seed = 0;  // the base seed
  int shard_index = 1;
  int shard_count = 1;
  std::size_t runs = 0;  // in the whole sweep, all shards
};
std::string manifest_toml(const SweepManifest& m);

// A sweep table as text, the form both `antsm sweep` and `antsm sweep-merge` write.
struct SweepTable {
  std::vector<std::string> header;  // run, the varied keys, repeat, seed, status, metrics
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> folders;  // each row's run folder relative to the table ("" none)
  std::size_t axes = 0;              // the number of varied keys
};
inline constexpr std::size_t kFixedColumns = 4;  // run, repeat, seed, status

// One field of table.csv: quoted when it holds a comma, a quote or a line break.
std::string csv_escape(const std::string& s);
std::string sweep_csv(const SweepTable& t);
// table.md: the preamble (title and set-up), what the headline columns are, then one row per
// run: run, the varied keys, repeat, seed, status, the mean over agents of
// agents.<A>.error.mean, the worst agent's error mean and name, the run kind's headline
// error when present (teleop.error.mean, smms.object_position_error.mean), the run folder.
std::string sweep_markdown(const SweepTable& t, const std::string& preamble);

// The records of a CSV text with csv_escape's quoting (quoted fields may hold commas, "" and
// line breaks; CRLF line ends are accepted). Throws std::runtime_error "FILE:LINE: ..." on an
// unclosed quote or a stray one.
struct CsvRecord {
  std::size_t line = 0;  // where the record starts, 1-based
  std::vector<std::string> cells;
};
std::vector<CsvRecord> parse_csv(const std::string& text, const std::string& file);

// Reads sweep.toml; throws naming the file, the line, the key, the value and what was expected.
SweepManifest read_manifest(const std::filesystem::path& file);

}  // namespace antsm::sil
