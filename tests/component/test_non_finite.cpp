// The rule for non-finite values (sil/report/non_finite.hpp): a run whose recorded values,
// leader or metrics become NaN or infinite fails, naming the first time and signal and the
// expression behind it; the values undefined by design (a link's delay before its first
// packet, the force error of a scheme without force channel, the settling time of an agent
// that never settled) are not failures.
#include "sil/report/non_finite.hpp"
#include "sil/scenario/scenario.hpp"
#include "sil/sim/run_kind.hpp"
#include "sil/sim/simulation.hpp"
#include "sil/tool/run_scenario.hpp"
#include "tests/support/scratch_path.hpp"
#include "tests/support/source_dir.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace antsm::sil {
namespace {
// Named for the unity build (host-asan), which joins test files into one unit.
namespace non_finite_test {

namespace fs = std::filesystem;

std::string bundled(const std::string& name) {
  return (source_dir() / "sil" / "scenarios" / (name + ".toml")).string();
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// A one-Omni consensus run behind a task-space leader with the given x expression.
Scenario task_leader(const std::string& x, double duration_s = 1.0) {
  return load_scenario_text(
      "[scenario]\nname = \"nan-leader\"\nduration_s = " + std::to_string(duration_s) +
      "\nwiring = \"direct\"\n[leader]\nkind = \"task\"\nposition = [\"" + x +
      "\", \"0.05\", \"0.05\"]\n[network]\nadjacency = [[0]]\nleader_weights = [1]\n"
      "[controller]\nkind = \"consensus_pd\"\nkp = [60, 60, 60]\nkd = [2, 2, 2]\n[[arm]]\n"
      "model = \"omni\"\nq0 = [0.0, 0.5, -1.0]\n");
}

std::string finding_of(const Scenario& sc) {
  Simulation sim(sc);
  sim.run();
  return non_finite_finding(sim.scenario(), sim.result(), sim.timeseries()).value_or("");
}

TEST(NonFinite, ALeaderGoingNaNAtHalfASecondFailsTheRunNamingTheSignalAndTheTime) {
  // 0 * log(0.5 - t): NaN from t = 0.5 s on (log(0) = -inf); its derivatives fold to 0.
  const Scenario sc = task_leader("0.1 + 0*log(0.5-t)");
  const fs::path out = antsm::test::scratch_path("out");
  std::string m;
  try {
    (void)run_scenario(sc, out, false);
  } catch (const NonFiniteRun& e) {
    m = e.what();
  }
  EXPECT_TRUE(fs::exists(out / "timeseries.csv"));
  fs::remove_all(out);
  EXPECT_TRUE(contains(m, "nan-leader: the leader's L_x is NaN at t = 0.5 s")) << m;
  EXPECT_TRUE(contains(m, "; leader.position[1] = \"0.1 + 0*log(0.5-t)\" is NaN there")) << m;
  EXPECT_TRUE(contains(m, "the run failed (its outputs are in " + out.string() + " for diagnosis)"))
      << m;
}

TEST(NonFinite, AnInfiniteLeaderRateFailsTheRunThoughNoColumnRecordsIt) {
  // sqrt(0.5 - t) is 0 at t = 0.5 s, its rate -inf: the followers get it in every packet.
  const std::string m = finding_of(task_leader("0.1 + 0.01*sqrt(0.5-t)"));
  EXPECT_TRUE(contains(m, "the rate of the leader's L_x is -inf at t = 0.5 s")) << m;
  EXPECT_TRUE(contains(m, "the time derivative of leader.position[1]")) << m;
  const std::string at_zero = finding_of(task_leader("0.1 + 0.01*sqrt(t)", 0.1));
  EXPECT_TRUE(contains(at_zero, "the rate of the leader's L_x is inf at t = 0 s")) << at_zero;
}

TEST(NonFinite, ARecordedSignalGoingNaNNamesItsColumn) {
  // The master's operator force of a teleoperation run: recorded as fh_x.
  const std::string m = finding_of(
      load_scenario(bundled("ch6-bilateral"), {"scenario.duration_s=0.5", "output.metrics_from_s=0",
                                               "arm.0.human_force.0=\"sqrt(0.3-t)\""}));
  // At t = 0.3 s itself: the control period's time, k * 1e-9 s, is a little over 0.3.
  EXPECT_TRUE(contains(m,
                       "fh_x is NaN at t = 0.3 s (the first non-finite value of the time "
                       "series); arm.0.human_force[1] = \"sqrt(0.3-t)\" is NaN there"))
      << m;
}

TEST(NonFinite, ALinksDelayIsNaNOnlyBeforeItsFirstPacket) {
  Simulation sim(load_scenario(bundled("omni-network-pd"),
                               {"scenario.duration_s=0.3", "output.metrics_from_s=0"}));
  sim.run();
  const CsvTable& t = sim.timeseries();
  EXPECT_TRUE(std::isnan(t.at(0, t.column("L_to_F1_age_ms")))) << "the rule's exception is used";
  EXPECT_EQ(non_finite_finding(sim.scenario(), sim.result(), t), std::nullopt);

  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const auto finding = [&](double later, double first) {
    CsvTable table({"t_s", "L_x", "L_to_F1_age_ms"}, 3);
    for (const auto& row : {std::vector<double>{0.0, 0.1, first},
                            {0.1, 0.1, 3.0},
                            std::vector<double>{0.2, 0.1, later}}) {
      table.append(row);
    }
    return non_finite_finding(sim.scenario(), RunResult{}, table).value_or("");
  };
  EXPECT_EQ(finding(4.0, nan), "");
  EXPECT_TRUE(contains(finding(nan, nan), "L_to_F1_age_ms is NaN at t = 0.2 s"));
  EXPECT_TRUE(contains(finding(4.0, inf), "L_to_F1_age_ms is inf at t = 0 s"));
}

TEST(NonFinite, MetricsMustBeFiniteUnlessUndefinedByDesign) {
  Scenario sc = load_scenario(bundled("omni-network-pd"),
                              {"scenario.duration_s=1", "output.metrics_from_s=0"});
  CsvTable table({"t_s", "L_x"}, 1);
  table.append(std::vector<double>{0.0, 0.1});
  RunResult r;
  r.agents.resize(1);
  r.agents[0].name = "F1";
  EXPECT_EQ(non_finite_finding(sc, r, table), std::nullopt);
  r.agents[0].error.mean = -std::numeric_limits<double>::infinity();
  EXPECT_EQ(non_finite_finding(sc, r, table).value_or(""),
            "the summary metric agents.F1.error.mean is -inf (every recorded value is finite)");
  r.agents[0].error.mean = 0.0;
  // The settling time is NaN for an agent that never settled, and only then.
  sc.transition_axis = 0;
  r.agents[0].transition.settled = false;
  EXPECT_EQ(non_finite_finding(sc, r, table), std::nullopt);
  r.agents[0].transition.settled = true;
  r.agents[0].transition.settling_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(contains(non_finite_finding(sc, r, table).value_or(""),
                       "agents.F1.transition.settling_s is NaN"));
}

TEST(NonFinite, TheForceErrorOfASchemeWithoutForceChannelIsUndefinedNotAFailure) {
  Simulation sim(load_scenario(
      bundled("ch6-bilateral"),
      {"scenario.duration_s=0.5", "output.metrics_from_s=0", "teleop.scheme=\"p_like\""}));
  sim.run();
  std::map<std::string, double> v;
  kind_of(sim.scenario()).add_values(sim.result(), v);
  EXPECT_TRUE(std::isnan(v.at("teleop.force_error.mean"))) << "the rule's exception is used";
  EXPECT_EQ(non_finite_finding(sim.scenario(), sim.result(), sim.timeseries()), std::nullopt);
}

}  // namespace non_finite_test
}  // namespace
}  // namespace antsm::sil
