// The chapter-6 SIL (sil/kinds/teleop): what each scheme puts on the network, a bit-for-bit
// repeatable run, and the environment estimate reaching the master.
#include "sil/kinds/teleop/teleop_sites.hpp"
#include "sil/scenario/scenario.hpp"
#include "sil/sim/simulation.hpp"

#include "tests/support/scratch_path.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace antsm::sil {
namespace {

const char* const kPair = R"toml(
[scenario]
name = "teleop-pair"
duration_s = 2.0
wiring = "direct"
seed = 3

[output]
metrics_from_s = 1.0

[network]
delay = { kind = "uniform", mean_s = 0.05, jitter_s = 0.002, correlation_s = 0.05 }

[teleop]
scheme = "antsm"
master = "M"
slave = "S"
kappa = 8.0
switching = "saturation"
delta = 0.005
nominal_delay_s = 0.05

[teleop.impedance]
inertia = [2.0, 2.0, 1.4]
damping = [1.5, 2.0, 1.5]
stiffness = [2.5, 2.0, 1.6]
balance_initial_force = true

[teleop.estimator]
h0 = 10.0

[teleop.p_like]
kp = [0.3, 0.3, 0.3]
kd = [0.02, 0.02, 0.02]

[[arm]]
name = "M"
model = "omni"
q0 = [0.0, 0.5, -1.0]
human_force = ["0.1 + 0.03*sin(3*t)", "0.07", "0"]

[[arm]]
name = "S"
model = "omni"
q0 = [0.1, 0.5, -1.0]
environment = { constant = [0.025, 0.04, 0.03] }
)toml";

Scenario pair(const std::vector<std::string>& sets = {}) {
  const auto p = test::scratch_path("pair.toml");
  std::ofstream(p) << kPair;
  Scenario s = load_scenario(p.string(), sets);
  std::filesystem::remove(p);
  return s;
}

TEST(TeleopSites, OnlyTheNtsmBaselineSendsTheForceItself) {
  // Table 6.1: ours transmits the estimated parameters (non-power signals), NTSM the measured
  // force, P-like positions only.
  for (const char* scheme : {"antsm", "ntsm", "p_like"}) {
    const Scenario sc = pair({std::string("teleop.scheme=\"") + scheme + "\""});
    TeleopSlaveSite slave(sc, sc.arms[1]);
    slave.set_environment_force(Vec3(0.025, 0.04, 0.03));
    slave.step(node::JointSample<3>{0, Vec3(0.1, 0.5, -1.0), Vec3::Zero()});
    const protocol::TeleopSlaveMessage& p = slave.message();
    const std::string s(scheme);
    EXPECT_EQ(p.environment.valid, s == "antsm") << s;
    if (s == "ntsm") {
      EXPECT_LT((p.f_e - Vec3(0.025, 0.04, 0.03)).norm(), 1e-12);
    } else {
      EXPECT_EQ(p.f_e, Vec3::Zero()) << s;
    }
    EXPECT_LT((p.q - Vec3(0.1, 0.5, -1.0)).norm(), 1e-12) << s;
  }
}

TEST(TeleopSimulation, RunsAreRepeatableBitForBit) {
  Simulation a(pair());
  Simulation b(pair());
  a.run();
  b.run();
  ASSERT_EQ(a.timeseries().row_count(), b.timeseries().row_count());
  for (std::size_t r = 0; r < a.timeseries().row_count(); ++r) {
    for (std::size_t c = 0; c < a.timeseries().column_count(); ++c) {
      ASSERT_EQ(a.timeseries().at(r, c), b.timeseries().at(r, c)) << r << "," << c;
    }
  }
}

TEST(TeleopSimulation, TheMasterLearnsTheSlavesEnvironment) {
  // The estimator (6.5)-(6.6) is least squares with the prior Theta(0) = 0 weighted by
  // H(0)^-1 = I / h0: for a static contact force f its constant terms reach f t / (1/h0 + t),
  // a bias of ||f|| / (1 + h0 t) that the master's prediction (6.8) inherits (the state terms
  // nearly vanish once the slave tracks the master). h0 = 10, t = 10 s: 0.55 mN of 56 mN.
  Simulation sim(pair({"scenario.duration_s=10", "output.metrics_from_s=5"}));
  sim.run();
  const auto& t = result_of<TeleopResult>(sim.result());
  const Vec3 f(0.025, 0.04, 0.03);
  const double bias = f.norm() / (1.0 + 10.0 * 10.0);
  EXPECT_TRUE(t.force_channel);
  const double final_error = (t.force_master_final - f).norm();
  EXPECT_LT(final_error, 1.2 * bias);
  EXPECT_GT(final_error, 0.5 * bias);  // the prior's bias, not another error source
  EXPECT_LT(t.force_error.max, 0.04 * f.norm());
  EXPECT_GT(t.force_error.n, 4900U);
  // The links carried the run: 10001 packets each way, no loss, delays within 50 +- 2 ms.
  ASSERT_EQ(sim.result().links.size(), 2U);
  for (const auto& l : sim.result().links) {
    EXPECT_EQ(l.stats.sent, 10001U);
    EXPECT_GE(l.stats.delay_min_s, 0.048 - 1e-9);
    EXPECT_LE(l.stats.delay_max_s, 0.052 + 1e-9);
  }
  EXPECT_FALSE(sim.result().agents[0].diverged);
  EXPECT_FALSE(sim.result().agents[1].diverged);
}

TEST(TeleopSimulation, PLikeHasNoForceChannel) {
  Simulation sim(pair({"teleop.scheme=\"p_like\""}));
  sim.run();
  const auto& t = result_of<TeleopResult>(sim.result());
  EXPECT_FALSE(t.force_channel);
  EXPECT_EQ(t.force_error.n, 0U);
  EXPECT_EQ(t.master_error.n, 0U);  // no impedance reference
}

TEST(TeleopSimulation, BothSitesRunInsideTheirCanNodes) {
  // wiring = "nodes": each Omni's three joint boards and its arm controller on the arm's bus;
  // the encoded packets cross the network between the two arm controllers.
  Simulation sim(pair({"scenario.wiring=\"nodes\""}));
  sim.run();
  for (const AgentResult& a : sim.result().agents) {
    ASSERT_TRUE(a.bus.has_value()) << a.name;
    EXPECT_EQ(a.bus->fault, node::ArmFault::kNone) << a.name;
    EXPECT_EQ(a.bus->stale_steps, 0U) << a.name;
    // 2 s at 1 kHz: SYNC, three feedback PDOs and the command PDO per period, heartbeats.
    EXPECT_GE(a.bus->frames, 5U * 2000U) << a.name;
    EXPECT_GT(a.bus->load, 0.1) << a.name;
    EXPECT_LT(a.bus->load, 0.7) << a.name;
  }
  for (const LinkResult& l : sim.result().links) {
    EXPECT_EQ(l.rejected, 0U);
    EXPECT_EQ(l.stats.sent, 2001U);
  }
  EXPECT_TRUE(result_of<TeleopResult>(sim.result()).force_channel);
}

}  // namespace
}  // namespace antsm::sil
