// `antsm sweep-merge OUT SHARD_DIR...`: joins the shard folders of one sweep (each written by
// `antsm sweep --shard K/N --out SHARD_DIR`, e.g. one Slurm array task each) into OUT/table.csv
// and OUT/table.md, laid out as a single `antsm sweep` writes them (sweep_table.hpp).
//
// Checks, before anything is written (each error names the file, the field or column, the
// value found and what was expected):
//   - every folder has sweep.toml and table.csv, and the sweep.toml files describe one sweep
//     (scenario, sets, axes, repeat, seed, N and the number of runs agree);
//   - no shard is given twice; every table.csv has the same header (a shard whose runs all
//     failed has no metric columns and is padded with empty cells);
//   - every row has the header's number of fields, a run index of its own shard whose varied
//     values, repeat and seed are that run's, and no run index occurs twice.
// Missing runs (a shard not given, or a row absent from its table) are an error by default: a
// sweep table with a silent gap misleads (the runs of a shard killed at its time limit are
// often the slow, interesting ones). With allow_missing the table is written with one row per
// missing run, status "missing: <why>" and empty metric cells, and table.md lists them.
//
// The run folders stay in the shards (moving them would make the merge destructive and slow
// across file systems, and a second merge impossible); table.md links each run's report by
// its path relative to OUT. table.csv has no paths, so a merge of a sweep's shards is
// byte-for-byte the table.csv of the same sweep in one process, except for the wall-clock
// columns run.wall_s and run.realtime_factor.
#pragma once

#include <cstddef>
#include <filesystem>
#include <vector>

namespace antsm::sil {

struct MergeSummary {
  std::size_t shards = 0;  // folders merged
  std::size_t runs = 0;    // rows merged from the shards
  std::size_t failed = 0;  // of those, status other than "ok"
  std::vector<std::size_t> missing;
};

// Throws Rejected (exit_codes.hpp; nothing written) on any failed check, std::runtime_error
// if a table cannot be written. OUT is created if needed and must not be a shard folder.
MergeSummary merge_sweep_shards(const std::vector<std::filesystem::path>& shard_dirs,
                                const std::filesystem::path& out, bool allow_missing = false);

}  // namespace antsm::sil
