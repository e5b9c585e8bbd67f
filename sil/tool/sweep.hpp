// `antsm sweep`: the Cartesian product of --vary values (each a TOML literal), repeated
// --repeat times with seeds seed, seed+1, ...; --jobs runs in parallel on local cores and
// --shard K/N keeps only runs whose index i satisfies i mod N = K-1, so N machines with any
// batch system cover a sweep between them (`antsm sweep-merge`, sweep_merge.hpp, joins them).
// Writes into --out:
//   table.csv   one row per run: run, the varied keys, repeat, seed, status, every metric
//   table.md    the same rows with a few headline columns (sweep_markdown below)
//   sweep.toml  what was swept (scenario, sets, axes, repeat, seed, shard K of N, total runs),
//               so a merge can check that its shards belong together and find missing runs
//   runs/<run>/ each finished run's outputs (run_folder.hpp: complete or absent)
// On a signal (interrupt.hpp) the finished runs stay, the runs in flight are abandoned, and the
// tables are written with the unfinished runs' status "interrupted" and table.md saying that
// the sweep is incomplete.
#pragma once

#include "sil/tool/sweep_table.hpp"

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace antsm::sil {

struct SweepOptions {
  std::string scenario;
  std::vector<std::string> sets;  // --set applied to every run
  std::vector<SweepAxis> axes;
  int repeat = 1;
  int jobs = 1;
  int shard_index = 1;  // K of K/N, 1-based
  int shard_count = 1;  // N
  bool plots = false;
  bool progress = true;
  std::filesystem::path out;
};

// Parses "key=v1,v2,..." (commas inside [] or quotes do not split). Throws
// std::invalid_argument with the offending text.
SweepAxis parse_vary(const std::string& text);
// Parses "K/N" with 1 <= K <= N.
void parse_shard(const std::string& text, int& index, int& count);

// Before any run: every --vary value of every axis loads (with the first value of the other
// axes) and no run folder is in the way (run_folder.hpp); throws Rejected naming the
// --vary key=value and the loader's message, or the folder.
void check_sweep(const SweepOptions& options);

struct SweepCounts {
  std::size_t runs = 0;         // in this shard
  std::size_t failed = 0;       // each failure is also in the table
  std::size_t interrupted = 0;  // not finished for a signal
};
// Checks (check_sweep), runs the sweep and writes the tables.
SweepCounts run_sweep(const SweepOptions& options);

// Run numbering: the grid points in row-major order of the axes (the last --vary changes
// fastest), the repeats of one point consecutive; run i has seed base_seed + its repeat.
struct RunPoint {
  std::vector<std::string> values;  // one per axis
  int repeat = 0;
  std::uint64_t seed = 0;
};
std::size_t sweep_run_count(const std::vector<SweepAxis>& axes, int repeat);
RunPoint sweep_run_point(const std::vector<SweepAxis>& axes, int repeat, std::uint64_t base_seed,
                         std::size_t index);

}  // namespace antsm::sil
