// The limits of a run (sil/sim/run_size.hpp: what it records, refused above 2 GiB before it
// starts) and of a sweep (sil/tool/grid_size.hpp: 100000 runs), each naming the keys or
// options that set it.
#include "sil/scenario/scenario.hpp"
#include "sil/sim/run_kind.hpp"
#include "sil/sim/run_size.hpp"
#include "sil/sim/simulation.hpp"
#include "sil/tool/exit_codes.hpp"
#include "sil/tool/grid_size.hpp"
#include "sil/tool/run_scenario.hpp"
#include "tests/support/scratch_path.hpp"
#include "tests/support/source_dir.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace antsm::sil {
namespace {
// Named for the unity build (host-asan), which joins test files into one unit.
namespace run_limits_test {

namespace fs = std::filesystem;

std::string bundled(const std::string& name) {
  return (source_dir() / "sil" / "scenarios" / (name + ".toml")).string();
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

std::string too_large(const Scenario& sc) {
  try {
    const Simulation sim(sc);
  } catch (const RunTooLarge& e) {
    return e.what();
  }
  return "";
}

TEST(RunSize, ADayAtTheBundledRecordPeriodIsRefusedAtOnce) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::string e =
      too_large(load_scenario(bundled("omni-network-pd"), {"scenario.duration_s=86400"}));
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(5));
  EXPECT_TRUE(contains(e,
                       "scenario.duration_s = 86400 s recorded every "
                       "output.record_period_s = 0.002 s is 43200001 rows"))
      << e;
  EXPECT_TRUE(contains(e, "expected at most 2 GiB per run")) << e;
}

TEST(RunSize, AFineRecordPeriodIsRefusedWithTheColumnCount) {
  // An hour at 1 ms: 3.6e6 rows of the 60 columns of four Omnis (1.6 GiB) and their metrics
  // windows (0.4 GiB). The window alone passes the check before the run is built; the
  // columns are known after.
  const std::string e = too_large(load_scenario(
      bundled("omni-network-pd"), {"scenario.duration_s=3600", "output.record_period_s=0.001"}));
  EXPECT_TRUE(contains(e, "is 3600001 rows of 60 columns, and the metrics window")) << e;
}

TEST(RunSize, TheMetricsWindowCountsToo) {
  // A teleoperation run samples its window every control period, whatever the record period.
  const Scenario sc = load_scenario(bundled("ch6-bilateral"),
                                    {"scenario.duration_s=86400", "output.record_period_s=10"});
  EXPECT_LT(recorded_rows(sc) * 60 * 8, kMaxRecordedBytes / 100);  // the table is small
  const std::string e = too_large(sc);
  EXPECT_TRUE(contains(e,
                       "the metrics window (output.metrics_from_s = 20 s to "
                       "output.metrics_to_s = 86400 s) holds"))
      << e;
}

TEST(RunSize, TheLimitIsExact) {
  const Scenario sc = load_scenario(bundled("omni-network-pd"),
                                    {"scenario.duration_s=1", "output.metrics_from_s=0"});
  const std::size_t rows = recorded_rows(sc);
  const std::size_t values = kMaxRecordedBytes / 8;
  EXPECT_NO_THROW(check_run_size(sc, 1, values - rows));
  EXPECT_THROW(check_run_size(sc, 1, values - rows + 1), RunTooLarge);
  EXPECT_NO_THROW(check_run_size(sc, std::nullopt, values - rows));
}

TEST(RunSize, TheTableReservesExactlyTheRowsItRecords) {
  // Record periods at, below and between multiples of the 1 ms control period.
  for (const char* period : {"0.002", "0.0005", "0.0015", "0.003"}) {
    Simulation sim(load_scenario(bundled("omni-network-pd"),
                                 {"scenario.duration_s=0.1", "output.metrics_from_s=0",
                                  std::string("output.record_period_s=") + period}));
    sim.run();
    EXPECT_EQ(sim.timeseries().row_count(), recorded_rows(sim.scenario())) << period;
  }
}

TEST(RunSize, EveryBundledScenarioIsWithinTheLimit) {
  for (const auto& e : fs::directory_iterator(source_dir() / "sil" / "scenarios")) {
    if (e.path().extension() != ".toml") {
      continue;
    }
    const Scenario sc = load_scenario(e.path().string());
    EXPECT_EQ(too_large(sc), "") << e.path();
  }
}

TEST(RunSize, RunScenarioRejectsTheRunAsItsInput) {
  const Scenario sc = load_scenario(bundled("omni-network-pd"), {"scenario.duration_s=86400"});
  const fs::path out = antsm::test::scratch_path("out");
  EXPECT_THROW((void)run_scenario(sc, out, false), Rejected);
  EXPECT_FALSE(fs::exists(out)) << "nothing written";
}

std::vector<SweepAxis> axes(std::size_t n, std::size_t values) {
  std::vector<SweepAxis> out;
  for (std::size_t i = 0; i < n; ++i) {
    out.push_back({"arm.0.q0." + std::to_string(i % 3), std::vector<std::string>(values, "0")});
  }
  return out;
}

TEST(SweepLimits, AGridOfMoreThan100000RunsIsRefused) {
  EXPECT_NO_THROW(check_sweep_size(axes(2, 100), 10));  // 100000
  try {
    check_sweep_size(axes(2, 100), 11);
    FAIL();
  } catch (const Rejected& e) {
    EXPECT_NE(std::string(e.what()).find("sweep: --vary arm.0.q0.0 (100 values) x --vary "
                                         "arm.0.q0.1 (100 values) x --repeat 11 is 110000 runs; "
                                         "expected at most 100000"),
              std::string::npos)
        << e.what();
  }
  // A product that overflows 64 bits is refused too, not wrapped around to a small number.
  EXPECT_EQ(bounded_sweep_run_count(axes(8, 1000), 1), kMaxSweepRuns + 1);
  EXPECT_EQ(bounded_sweep_run_count(axes(2, 65536), 65536), kMaxSweepRuns + 1);
  EXPECT_THROW(check_sweep_size(axes(8, 1000), 1), Rejected);
}

}  // namespace run_limits_test
}  // namespace
}  // namespace antsm::sil
