// The chapter-7 SIL (sil/kinds/smms) and its [smms] table:
// loader errors that name the key, the slaves' placement, the static hold before the master is
// heard from, a bit-for-bit repeatable run, and the payload physics of the plant.
#include "firmware/model/phantom_omni.hpp"
#include "sil/kinds/smms/smms_setup.hpp"
#include "sil/plant/arm_plant.hpp"
#include "sil/scenario/scenario.hpp"
#include "sil/scenario/toml_reader.hpp"
#include "sil/sim/simulation.hpp"

#include "tests/support/scratch_path.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace antsm::sil {
namespace {

namespace cs = control::smms;
constexpr int kSmmsSlaves = cs::kCooperatingSlaves;

const char* const kTrio = R"toml(
[scenario]
name = "smms-trio"
duration_s = 2.0
wiring = "direct"
seed = 5

[output]
metrics_from_s = 1.0

[network]
delay = { kind = "uniform", mean_s = 0.05, jitter_s = 0.002, correlation_s = 0.05 }

[smms]
master = "M"
leader = "L"
follower = "F"
kappa = 13.0
switching = "saturation"
delta = 0.01
theta_max = 0.001
teleop_delay_s = 0.05
cooperation_delay_s = 0.01
cooperation_delay = { kind = "uniform", mean_s = 0.01, jitter_s = 0.001, correlation_s = 0.05 }
desired_joints = ["-0.3 + 0.08*sin(pi*t/10)", "0.3", "-0.8"]
slave_torque_limit_nm = 1.5

[smms.grasp]
placement_joints = [-0.3, 0.3, -0.8]

[[arm]]
name = "M"
model = "omni"
q0 = [-0.3, 0.3, -0.8]
human_force = ["0.1", "0.07", "0"]

[[arm]]
name = "L"
model = "omni"
q0 = [-0.3, 0.3, -0.8]

[[arm]]
name = "F"
model = "omni"
q0 = [-0.3, 0.3, -0.8]
)toml";

std::filesystem::path write_trio(const std::string& text) {
  const auto p = test::scratch_path("trio.toml");
  std::ofstream(p) << text;
  return p;
}

Scenario trio(const std::vector<std::string>& sets = {}) {
  const auto p = write_trio(kTrio);
  Scenario s = load_scenario(p.string(), sets);
  std::filesystem::remove(p);
  return s;
}

std::string load_error(const std::string& text, const std::vector<std::string>& sets = {}) {
  const auto p = write_trio(text);
  std::string what;
  try {
    (void)load_scenario(p.string(), sets);
  } catch (const ScenarioError& e) {
    what = e.what();
  }
  std::filesystem::remove(p);
  return what;
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  s.replace(s.find(from), from.size(), to);
  return s;
}

TEST(SmmsScenario, TableLoadsWithTheThesisDefaults) {
  const Scenario sc = trio();
  const auto& s = spec_of<SmmsSpec>(sc);
  EXPECT_EQ(s.leader, "L");
  EXPECT_EQ(s.rate_gain, Vec3(15.0, 15.0, 21.0));  // M_r of §7.3
  EXPECT_DOUBLE_EQ(s.object_mass_kg, 0.45);
  EXPECT_DOUBLE_EQ(s.contact_force_stiffness, 150.0);
  EXPECT_DOUBLE_EQ(s.zeta[0], 0.5);
  EXPECT_DOUBLE_EQ(s.cooperation_delay.mean_s, 0.01);
  EXPECT_FALSE(s.object_torque);
}

TEST(SmmsScenario, ErrorsNameTheKeyTheValueAndTheExpectation) {
  EXPECT_NE(load_error(kTrio, {"smms.allocation.zeta=[0.3, 0.6]"}).find("smms.allocation.zeta"),
            std::string::npos);
  EXPECT_NE(load_error(kTrio, {"smms.allocation.zeta=[0.3, 0.6]"}).find("sum to 1"),
            std::string::npos);
  EXPECT_NE(load_error(replaced(kTrio, "cooperation_delay = {", "cooperation_delay_x = {"))
                .find("cooperation_delay"),
            std::string::npos);
  EXPECT_NE(load_error(kTrio, {"smms.follower=\"L\""}).find("three different [[arm]]"),
            std::string::npos);
  EXPECT_NE(load_error(kTrio, {"arm.1.human_force=[\"0\", \"0\", \"0\"]"}).find("slave arm"),
            std::string::npos);
  EXPECT_NE(load_error(std::string(kTrio) + "\n[teleop]\nmaster = \"M\"\n").find("only one"),
            std::string::npos);
  EXPECT_NE(load_error(kTrio, {"smms.object.mass_kg=-1"}).find("smms.object.mass_kg"),
            std::string::npos);
}

TEST(SmmsSetup, SlavesArePlacedOnTheirGraspsOfTheObjectAtTheMastersPose) {
  const Scenario sc = trio();
  const cs::Cooperation g = cooperation_of(sc);
  // With the master's joint angles at the placement pose, each slave's end effector is at its
  // grasp point (7.16) of the object at the master's pose (Remark 7.2: x_O = x_m).
  const model::PhantomOmni omni;
  cs::TaskMotion master;
  master.pose = omni.forward_kinematics(spec_of<SmmsSpec>(sc).placement_joints).stacked();
  for (int i = 0; i < kSmmsSlaves; ++i) {
    cs::TaskMotion local;
    local.pose = master.pose;
    const cs::TaskMotion slave = g.bases[static_cast<std::size_t>(i)].to_world(local);
    const cs::TaskMotion grasp = cs::grasp_motion<kSmmsSlaves>(g.grasp, i, master);
    EXPECT_LT((slave.position() - grasp.position()).norm(), 1e-12) << i;
    EXPECT_LT((slave.orientation() - grasp.orientation()).norm(), 1e-12) << i;
  }
  // The offsets of the scenario are world axes at that pose: 2 cm apart along y.
  EXPECT_LT((g.bases[1].origin_m - g.bases[0].origin_m - Vec3(0.0, 0.02, 0.0)).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(g.payload(0), 0.225);
  EXPECT_EQ(slave_torque_max(spec_of<SmmsSpec>(sc)), Vec3::Constant(1.5));
}

TEST(SmmsSetup, TheLeaderHoldsTheObjectUntilTheMasterIsHeardFrom) {
  const Scenario sc = trio();
  const cs::Cooperation g = cooperation_of(sc);
  SmmsLeaderRole leader = make_leader_role(sc, sc.arms[1], g);
  const Vec3 q0(-0.3, 0.3, -0.8);
  leader.step(node::JointSample<3>{0, q0, Vec3::Zero()});
  ASSERT_TRUE(leader.has_target());
  cs::TaskMotion local;
  local.pose = model::PhantomOmni{}.forward_kinematics(q0).stacked();
  const cs::TaskMotion held =
      cs::object_motion_from_arm<kSmmsSlaves>(g.grasp, 0, g.bases[0].to_world(local));
  EXPECT_LT((leader.object_target().position() - held.position()).norm(), 1e-12);
  EXPECT_EQ(leader.object_target().twist, Vec6::Zero());
  // The allocation already carries the weight: m_O g split equally, and it is forwarded.
  EXPECT_NEAR(leader.allocation().wrench[0](2), 0.5 * 0.45 * 9.81, 1e-9);
  EXPECT_TRUE(leader.forward().target_valid);
  EXPECT_NEAR(leader.forward().wrench(2), 0.5 * 0.45 * 9.81, 1e-9);
  EXPECT_TRUE(leader.wrench_message().wrench.valid);
}

TEST(SmmsSimulation, RunsAreRepeatableBitForBitAndHoldTheObject) {
  Simulation a(trio());
  Simulation b(trio());
  a.run();
  b.run();
  ASSERT_EQ(a.timeseries().row_count(), b.timeseries().row_count());
  for (std::size_t r = 0; r < a.timeseries().row_count(); ++r) {
    for (std::size_t c = 0; c < a.timeseries().column_count(); ++c) {
      ASSERT_EQ(a.timeseries().at(r, c), b.timeseries().at(r, c)) << r << "," << c;
    }
  }
  const RunResult& r = a.result();
  const auto& smms = result_of<SmmsResult>(r);
  for (const auto& agent : r.agents) {
    EXPECT_FALSE(agent.diverged) << agent.name;
    EXPECT_EQ(agent.rejected_steps, 0U) << agent.name;
  }
  // Starting on the grasp at the master's pose, the object stays within a few mm of it.
  EXPECT_LT(smms.object_position_error.max, 5e-3);
  EXPECT_GT(smms.object_position_error.n, 3000U);
  ASSERT_EQ(r.links.size(), 3U);
  EXPECT_EQ(r.links[2].stats.sent, 2001U);  // leader to follower, every 1 ms
  EXPECT_LE(r.links[2].stats.delay_max_s, 0.011 + 1e-9);
  EXPECT_NEAR(smms.object_wrench_mean.z(), 0.45 * 9.81, 0.02);
}

TEST(SmmsSimulation, TheThreeSitesRunInsideTheirCanNodes) {
  // wiring = "nodes": every Omni behind its joint boards; the slaves' boards rated for the
  // lifted 1.5 N m drive limit (0x6076), so no command is cut at Table 3.4's limits.
  Simulation sim(trio({"scenario.wiring=\"nodes\""}));
  sim.run();
  for (const AgentResult& a : sim.result().agents) {
    ASSERT_TRUE(a.bus.has_value()) << a.name;
    EXPECT_EQ(a.bus->fault, node::ArmFault::kNone) << a.name;
    EXPECT_EQ(a.bus->stale_steps, 0U) << a.name;
    EXPECT_FALSE(a.diverged) << a.name;
  }
  for (const LinkResult& l : sim.result().links) {
    EXPECT_EQ(l.rejected, 0U);
  }
  EXPECT_LT(result_of<SmmsResult>(sim.result()).object_position_error.max, 5e-3);
}

TEST(ArmPlantPayload, AHeldPayloadAddsItsWeightAndItsInertia) {
  using model::PhantomOmni;
  ArmPlant<PhantomOmni>::Config c;
  c.q0 = Vec3(0.2, 0.4, -1.0);
  c.hard_stops.enabled = false;
  ArmPlant<PhantomOmni> plant(c);
  const double m = 0.05;  // within the Table 3.4 limits at this pose
  const Vec3 g(0.0, 0.0, -9.81);
  plant.set_payload(m, g);
  const PhantomOmni omni;
  const Mat<double, 3, 3> jp = omni.geometric_jacobian(c.q0).topRows<3>();
  // Statics: G(q) plus the payload's weight through J_p^T holds the arm at rest.
  const Vec3 hold = omni.gravity(c.q0) - m * jp.transpose() * g;
  ASSERT_TRUE(plant.advance(hold, 0.01));
  EXPECT_LT(plant.qd().norm(), 1e-9);
  EXPECT_LT((plant.payload_force(plant.acceleration()) - m * g).norm(), 1e-9);
  // Dynamics: an extra torque accelerates M + m J_p^T J_p, not M.
  const Vec3 push(0.01, 0.0, 0.0);
  ArmPlant<PhantomOmni> probe(c);
  probe.set_payload(m, g);
  ASSERT_TRUE(probe.advance(hold + push, 1e-4));
  const Mat3 inertia = omni.inertia(c.q0) + m * jp.transpose() * jp;
  const Vec3 expected = inertia.ldlt().solve(push);
  EXPECT_LT((probe.qd() / 1e-4 - expected).norm(), 0.02 * expected.norm());
}

}  // namespace
}  // namespace antsm::sil
