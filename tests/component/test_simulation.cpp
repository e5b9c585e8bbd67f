#include "sil/report/run_report.hpp"
#include "sil/scenario/scenario.hpp"
#include "sil/sim/simulation.hpp"
#include "tests/support/source_dir.hpp"

#include "tests/support/scratch_path.hpp"

#include <gtest/gtest.h>

#include <filesystem>

namespace antsm::sil {
namespace {

std::string bundled(const std::string& name) {
  return (antsm::sil::source_dir() / "sil" / "scenarios" / (name + ".toml")).string();
}

std::vector<std::string> short_run(std::uint64_t seed) {
  return {"scenario.duration_s=1.0", "output.metrics_from_s=0.5",
          "scenario.seed=" + std::to_string(seed)};
}

TEST(Simulation, BitForBitReproducibleFromScenarioAndSeed) {
  const Scenario sc = load_scenario(bundled("omni-network-pd"), short_run(3));
  Simulation a(sc);
  Simulation b(sc);
  a.run();
  b.run();
  ASSERT_EQ(a.timeseries().row_count(), b.timeseries().row_count());
  for (std::size_t r = 0; r < a.timeseries().row_count(); ++r) {
    for (std::size_t c = 0; c < a.timeseries().column_count(); ++c) {
      const double x = a.timeseries().at(r, c);
      const double y = b.timeseries().at(r, c);
      ASSERT_TRUE(x == y || (std::isnan(x) && std::isnan(y)))
          << a.timeseries().columns()[c] << " row " << r;
    }
  }
}

TEST(Simulation, TheSeedChangesTheNetwork) {
  Simulation a(load_scenario(bundled("omni-network-pd"), short_run(3)));
  Simulation b(load_scenario(bundled("omni-network-pd"), short_run(4)));
  a.run();
  b.run();
  EXPECT_NE(a.result().links[0].stats.lost, b.result().links[0].stats.lost);
}

TEST(Simulation, RecordsTheDocumentedColumns) {
  Simulation s(load_scenario(bundled("omni-network-pd"), short_run(3)));
  s.run();
  const auto& t = s.timeseries();
  for (const char* c : {"t_s", "L_x", "F1_q1", "F1_x", "F1_e", "F1_tau3", "L_to_F1_age_ms",
                        "L_to_F1_lost", "F1_to_F2_age_ms"}) {
    EXPECT_NO_THROW((void)t.column(c)) << c;
  }
  EXPECT_EQ(t.row_count(), 501U);  // 1 s at a 2 ms record period, both ends included
  EXPECT_EQ(s.result().agents.size(), 4U);
  EXPECT_EQ(s.result().links.size(), 6U);  // b = [1 0 0 1] and four a_ij > 0
  // The equivalent delay is never below the 25 ms minimum of the delay model.
  const std::size_t age = t.column("L_to_F1_age_ms");
  for (std::size_t r = 0; r < t.row_count(); ++r) {
    if (!std::isnan(t.at(r, age))) {
      EXPECT_GE(t.at(r, age), 25.0 - 1e-9);
    }
  }
}

TEST(Simulation, WritesAllOutputsAtomically) {
  Simulation s(load_scenario(bundled("omni-network-pd"), short_run(3)));
  s.run();
  const auto dir = test::scratch_path("outputs");
  std::filesystem::remove_all(dir);
  write_run_outputs(s, dir, false);
  for (const char* f : {"timeseries.csv", "summary.json", "report.md"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  }
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << e.path();  // no leftovers
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace antsm::sil
