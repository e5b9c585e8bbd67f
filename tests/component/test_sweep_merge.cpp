// `antsm sweep-merge` (sil/tool/sweep_merge.hpp) on hand-made shard folders: the merged table
// in run order with the quoting of table.csv intact, and every refused input with a message
// naming the file, the field and what was expected, and nothing written.
#include "sil/tool/exit_codes.hpp"
#include "sil/tool/sweep.hpp"
#include "sil/tool/sweep_merge.hpp"
#include "sil/tool/sweep_table.hpp"
#include "tests/support/scratch_path.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using antsm::sil::SweepAxis;
using antsm::sil::SweepManifest;
using antsm::sil::SweepTable;

std::string read(const fs::path& p) {
  const std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

class SweepMerge : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = antsm::test::scratch_path("sweep-merge");
    fs::remove_all(root_);
    fs::create_directories(root_);
    // 2 values (one with a comma, one with a quote) x repeat 2 = 4 runs in 2 shards.
    base_.scenario = "demo";
    base_.file = "sil/scenarios/demo.toml";
    base_.sets = {"scenario.duration_s=0.3"};
    base_.axes = {SweepAxis{"controller.kp", {"[1,2]", "\"a\""}}};
    base_.repeat = 2;
    base_.seed = 7;
    base_.shard_count = 2;
    base_.runs = 4;
  }
  void TearDown() override { fs::remove_all(root_); }

  // Row of run i as `antsm sweep` writes it: status, then agents.F1/F2.error.mean.
  std::vector<std::string> row(std::size_t i, const std::string& status = "ok") const {
    const auto p = antsm::sil::sweep_run_point(base_.axes, base_.repeat, base_.seed, i);
    std::vector<std::string> r{std::to_string(i), p.values[0], std::to_string(p.repeat),
                               std::to_string(p.seed), status};
    if (status == "ok") {
      r.insert(r.end(), {std::to_string(0.1 * static_cast<double>(i + 1)), "0.5"});
    } else {
      r.insert(r.end(), {"", ""});
    }
    return r;
  }
  static std::vector<std::string> header() {
    return {"run",
            "controller.kp",
            "repeat",
            "seed",
            "status",
            "agents.F1.error.mean",
            "agents.F2.error.mean"};
  }
  // A shard folder with sweep.toml, table.csv and a runs/<i> folder per row.
  fs::path shard(int k, const std::vector<std::vector<std::string>>& rows,
                 std::vector<std::string> head = header()) const {
    const fs::path dir = root_ / ("shard-" + std::to_string(k));
    fs::create_directories(dir);
    SweepManifest m = base_;
    m.shard_index = k;
    write(dir / "sweep.toml", antsm::sil::manifest_toml(m));
    SweepTable t;
    t.header = std::move(head);
    t.rows = rows;
    t.axes = 1;
    write(dir / "table.csv", antsm::sil::sweep_csv(t));
    for (const auto& r : rows) {
      fs::create_directories(dir / "runs" / r[0]);
    }
    return dir;
  }
  fs::path out() const { return root_ / "merged"; }

  // The message of the merge's refusal; the merged folder must not exist afterwards.
  std::string refusal(const std::vector<fs::path>& shards, bool allow_missing = false) const {
    try {
      antsm::sil::merge_sweep_shards(shards, out(), allow_missing);
    } catch (const antsm::sil::Rejected& e) {
      EXPECT_FALSE(fs::exists(out())) << "a refused merge wrote " << out();
      return e.what();
    }
    ADD_FAILURE() << "the merge was not refused";
    return "";
  }

  const fs::path& root() const { return root_; }
  const SweepManifest& base() const { return base_; }

 private:
  fs::path root_;
  SweepManifest base_;
};

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST_F(SweepMerge, MergesShardsInRunOrderWithTheQuotingIntact) {
  const fs::path s2 = shard(2, {row(1), row(3, "failed: a \"quoted\", multi\nline error")});
  const fs::path s1 = shard(1, {row(0), row(2)});
  const auto sum = antsm::sil::merge_sweep_shards({s2, s1}, out());
  EXPECT_EQ(sum.shards, 2U);
  EXPECT_EQ(sum.runs, 4U);
  EXPECT_EQ(sum.failed, 1U);
  EXPECT_TRUE(sum.missing.empty());
  SweepTable all;
  all.header = header();
  all.rows = {row(0), row(1), row(2), row(3, "failed: a \"quoted\", multi\nline error")};
  EXPECT_EQ(read(out() / "table.csv"), antsm::sil::sweep_csv(all));
  const std::string md = read(out() / "table.md");
  EXPECT_TRUE(contains(md, "merged by `antsm sweep-merge` from 2 of 2 shards")) << md;
  EXPECT_TRUE(contains(md, "[../shard-2/runs/1](../shard-2/runs/1/report.md)")) << md;
  // Headline: the agents' mean error of run 0 is (0.1 + 0.5) / 2; the worst agent is F2.
  EXPECT_TRUE(contains(md, "| 0 | [1,2] | 0 | 7 | ok | 0.3 | F2 | 0.5 |")) << md;
  EXPECT_TRUE(contains(md, "| **failed**: a \"quoted\", multi line error |")) << md;
}

TEST_F(SweepMerge, ParsesItsOwnQuotedCsv) {
  const std::string text = "a,\"b,\"\"c\"\"\r\nd\",e\r\n1,,\"\"\n";
  const auto records = antsm::sil::parse_csv(text, "x.csv");
  ASSERT_EQ(records.size(), 2U);
  EXPECT_EQ(records[0].cells, (std::vector<std::string>{"a", "b,\"c\"\r\nd", "e"}));
  EXPECT_EQ(records[1].line, 3U);
  EXPECT_EQ(records[1].cells, (std::vector<std::string>{"1", "", ""}));
  EXPECT_THROW(antsm::sil::parse_csv("a,\"b\n", "x.csv"), std::runtime_error);
  EXPECT_THROW(antsm::sil::parse_csv("a,\"b\"c\n", "x.csv"), std::runtime_error);
  EXPECT_THROW(antsm::sil::parse_csv("a,b\"c\n", "x.csv"), std::runtime_error);
}

TEST_F(SweepMerge, RefusesADifferentHeaderNamingFileColumnAndExpectation) {
  std::vector<std::string> other = header();
  other[6] = "agents.F3.error.mean";
  const fs::path s1 = shard(1, {row(0), row(2)});
  const fs::path s2 = shard(2, {row(1), row(3)}, other);
  const std::string e = refusal({s1, s2});
  EXPECT_TRUE(contains(e, (s2 / "table.csv").string() +
                              ":1: column 7 is "
                              "'agents.F3.error.mean', expected 'agents.F2.error.mean'"))
      << e;
  EXPECT_TRUE(contains(e, (s1 / "table.csv").string())) << e;
}

TEST_F(SweepMerge, RefusesShardsOfDifferentSweeps) {
  const fs::path s1 = shard(1, {row(0), row(2)});
  const fs::path s2 = shard(2, {row(1), row(3)});
  SweepManifest m = base();
  m.shard_index = 2;
  m.sets = {"scenario.duration_s=0.4"};
  write(s2 / "sweep.toml", antsm::sil::manifest_toml(m));
  const std::string e = refusal({s1, s2});
  EXPECT_TRUE(
      contains(e, (s2 / "sweep.toml").string() + ": sets = [scenario.duration_s=0.4], but "))
      << e;
  EXPECT_TRUE(contains(e, "expected the shards of one sweep")) << e;
}

TEST_F(SweepMerge, RefusesAShardGivenTwiceAndARunTwice) {
  const fs::path s1 = shard(1, {row(0), row(2), row(0)});
  EXPECT_TRUE(contains(refusal({s1, s1}), "as is " + s1.string() + "; expected each shard once"));
  const fs::path s2 = shard(2, {row(1), row(3)});
  const std::string e = refusal({s1, s2});
  EXPECT_TRUE(contains(e, (s1 / "table.csv").string() + ":4: run 0 again (first at " +
                              (s1 / "table.csv").string() + ":2)"))
      << e;
}

TEST_F(SweepMerge, RefusesRowsThatAreNotTheirRuns) {
  const fs::path s2 = shard(2, {row(1), row(3)});
  std::vector<std::string> wrong_seed = row(0);
  wrong_seed[3] = "9";
  EXPECT_TRUE(contains(refusal({shard(1, {wrong_seed, row(2)}), s2}),
                       ":2: run 0 has seed = 9, expected 7"));
  EXPECT_TRUE(contains(refusal({shard(1, {row(1), row(2)}), s2}),
                       ":2: run 1 belongs to shard 2/2, not to this shard 1/2"));
  std::vector<std::string> short_row = row(0);
  short_row.pop_back();
  EXPECT_TRUE(contains(refusal({shard(1, {short_row, row(2)}), s2}),
                       ":2: 6 fields, expected 7 (the header's)"));
  std::vector<std::string> bad_index = row(0);
  bad_index[0] = "x";
  EXPECT_TRUE(contains(refusal({shard(1, {bad_index, row(2)}), s2}),
                       ":2: run = 'x'; expected a run index from 0 to 3"));
  write(root() / "shard-1" / "table.csv", "run,\"controller.kp\n");
  EXPECT_TRUE(contains(refusal({root() / "shard-1", s2}), "opens a quote that is never closed"));
}

TEST_F(SweepMerge, MissingRunsAreAnErrorUnlessAllowedAndThenMarked) {
  const fs::path s1 = shard(1, {row(0)});  // run 2 absent; shard 2 not given
  const std::string e = refusal({s1});
  EXPECT_TRUE(contains(e, "3 of 4 runs missing: 1 (shard 2/2 not merged), 2 (not in " +
                              (s1 / "table.csv").string() + "), 3 (shard 2/2 not merged)"))
      << e;
  EXPECT_TRUE(contains(e, "--allow-missing")) << e;
  const auto sum = antsm::sil::merge_sweep_shards({s1}, out(), true);
  EXPECT_EQ(sum.missing, (std::vector<std::size_t>{1, 2, 3}));
  const std::string csv = read(out() / "table.csv");
  EXPECT_TRUE(contains(csv, "\n1,\"[1,2]\",1,8,missing: shard 2/2 not merged,,\n")) << csv;
  EXPECT_TRUE(contains(read(out() / "table.md"), "**Incomplete: 3 of 4 runs missing**"));
}

TEST_F(SweepMerge, PadsAShardWhoseRunsAllFailed) {
  std::vector<std::string> fixed = header();
  fixed.resize(5);
  std::vector<std::string> f1 = row(1, "failed: diverged");
  std::vector<std::string> f3 = row(3, "failed: diverged");
  f1.resize(5);
  f3.resize(5);
  const fs::path s2 = shard(2, {f1, f3}, fixed);
  const fs::path s1 = shard(1, {row(0), row(2)});
  const auto sum = antsm::sil::merge_sweep_shards({s1, s2}, out());
  EXPECT_EQ(sum.failed, 2U);
  EXPECT_TRUE(contains(read(out() / "table.csv"), "\n3,\"\"\"a\"\"\",1,8,failed: diverged,,\n"));
}

TEST_F(SweepMerge, RefusesMissingFilesAndOutBeingAShard) {
  const fs::path s1 = shard(1, {row(0), row(2)});
  EXPECT_TRUE(contains(refusal({s1, root() / "nope"}), "nope: no such folder"));
  fs::create_directories(root() / "empty");
  EXPECT_TRUE(contains(refusal({s1, root() / "empty"}), "sweep.toml: missing; expected a folder"));
  EXPECT_THROW(antsm::sil::merge_sweep_shards({s1}, s1, true), antsm::sil::Rejected);
  write(s1 / "sweep.toml", "scenario = 'demo'\nrepeat = 0\n");
  EXPECT_TRUE(contains(refusal({s1}), "sweep.toml"));
}

TEST(SweepTableMarkdown, ShowsTheHeadlineColumnsOnly) {
  SweepTable t;
  t.axes = 1;
  t.header = {"run",
              "network.delay.mean_s",
              "repeat",
              "seed",
              "status",
              "agents.F1.error.iqr",
              "agents.F1.error.mean",
              "agents.F2.error.mean",
              "agents.all.error.mean",
              "run.wall_s",
              "teleop.error.mean"};
  t.rows = {{"0", "0.1", "0", "7", "ok", "9", "0.02", "nan", "0.0123456", "1.5", "0.004"},
            {"1", "0.2", "0", "7", "failed: x | y", "", "", "", "", "", ""}};
  t.folders = {"runs/0", ""};
  const std::string md = antsm::sil::sweep_markdown(t, "# Sweep of demo");
  EXPECT_TRUE(contains(md,
                       "| run | network.delay.mean_s | repeat | seed | status | error mean, "
                       "all agents | worst agent | its error mean | teleop.error.mean | "
                       "outputs |\n"))
      << md;
  // The pooled mean, not the agents' average; a NaN agent error is the worst.
  EXPECT_TRUE(contains(md,
                       "| 0 | 0.1 | 0 | 7 | ok | 0.01235 | F2 | nan | 0.004 | "
                       "[runs/0](runs/0/report.md) |\n"))
      << md;
  EXPECT_TRUE(contains(md, "| 1 | 0.2 | 0 | 7 | **failed**: x \\| y | - | - | - | - | - |\n"))
      << md;
  EXPECT_FALSE(contains(md, "error.iqr")) << md;
  EXPECT_TRUE(contains(md, "All 6 metrics of every run are in `table.csv`")) << md;
}

}  // namespace
