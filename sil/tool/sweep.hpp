// `antsm sweep`: the Cartesian product of --vary values (each a TOML literal), repeated
// --repeat times with seeds seed, seed+1, ...; --jobs runs in parallel on local cores and
// --shard K/N keeps only runs whose index i satisfies i mod N = K-1, so N machines with any
// batch system cover a sweep between them. Writes one row per run to table.csv and table.md.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace antsm::sil {

struct SweepAxis {
  std::string key;
  std::vector<std::string> values;  // TOML literals
};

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

// Runs the sweep; returns the number of failed runs (each failure is also in the table).
int run_sweep(const SweepOptions& options);

}  // namespace antsm::sil
