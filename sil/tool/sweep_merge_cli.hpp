// The `antsm sweep-merge` subcommand (alias `antsm merge`), for antsm.cpp; the merge itself is
// sweep_merge.hpp. A header of its own because it needs CLI11, which only the tool links.
//   antsm sweep-merge OUT SHARD_DIR... [--allow-missing]
// Exit codes (exit_codes.hpp): 0 merged, every run ok; 4 merged, with failed runs or (with
// --allow-missing) missing ones; 2 a check failed (nothing written); 1 the table could not be
// written. --json prints one object with the counts and the missing run indices.
#pragma once

#include "sil/tool/commands.hpp"
#include "sil/tool/exit_codes.hpp"
#include "sil/tool/sweep_merge.hpp"

#include <toml++/toml.h>
#include <CLI/CLI.hpp>

#include <cstdint>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

namespace antsm::sil {

struct MergeRequest {
  std::filesystem::path out;
  std::vector<std::filesystem::path> shards;
  bool allow_missing = false;
};

inline CLI::App* add_merge_command(CLI::App& app, MergeRequest& r) {
  auto* c = app.add_subcommand(
      "sweep-merge",
      "merge the shard folders of one sweep (antsm sweep --shard K/N) into one table");
  c->alias("merge");
  c->add_option("out", r.out, "folder for the merged table.csv and table.md")->required();
  c->add_option("shards", r.shards, "the shards' --out folders (any order)")->required();
  c->add_flag("--allow-missing", r.allow_missing,
              "write the table even if runs are missing (marked \"missing\" in it)");
  return c;
}

inline int run_merge_command(const MergeRequest& r, OutputMode mode) {
  const MergeSummary s = merge_sweep_shards(r.shards, r.out, r.allow_missing);
  const int code = s.failed > 0 || !s.missing.empty() ? kExitSomeFailed : kExitOk;
  if (mode == OutputMode::kJson) {
    toml::array missing;
    for (const std::size_t i : s.missing) {
      missing.push_back(static_cast<std::int64_t>(i));
    }
    std::cout << toml::json_formatter{toml::table{{"command", "sweep-merge"},
                                                  {"out", r.out.string()},
                                                  {"table_csv", (r.out / "table.csv").string()},
                                                  {"table_md", (r.out / "table.md").string()},
                                                  {"shards", static_cast<std::int64_t>(s.shards)},
                                                  {"runs", static_cast<std::int64_t>(s.runs)},
                                                  {"failed", static_cast<std::int64_t>(s.failed)},
                                                  {"missing", missing},
                                                  {"exit_code", code}}}
              << "\n";
  } else if (mode == OutputMode::kText) {
    std::cout << "sweep-merge: " << (r.out / "table.md").string() << ": " << s.runs << " runs from "
              << s.shards << " shards, " << s.failed << " failed"
              << (s.missing.empty() ? "" : ", " + std::to_string(s.missing.size()) + " MISSING")
              << "\n";
  }
  return code;
}

}  // namespace antsm::sil
