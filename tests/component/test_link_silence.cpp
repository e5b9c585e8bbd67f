// The neighbour-silence timeout of the authenticated agent link in a SIL run (chapter-6 pair):
// long loss bursts make each side go silent; the report names when and the reaction; "drop"
// changes what the laws do only while a neighbour is silent, "hold" keeps the thesis's buffer
// (the last state, its age growing), and a healthy link is the same under both.
#include "sil/report/run_report.hpp"
#include "sil/scenario/scenario.hpp"
#include "sil/sim/simulation.hpp"

#include "tests/support/scratch_path.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace antsm::sil {
namespace silence_test {
namespace {

const char* const kPair = R"toml(
[scenario]
name = "silent-pair"
duration_s = 3.0
wiring = "direct"
seed = 5

[output]
metrics_from_s = 1.0

[network]
delay = { kind = "constant", mean_s = 0.02 }
# Bursts of about 0.2 s (1 / p_bad_to_good packets at 1 kHz), one in 0.5 s on average.
loss = { model = "gilbert_elliott", p_good_to_bad = 0.002, p_bad_to_good = 0.005, loss_good = 0.0, loss_bad = 1.0 }

[network.auth]
silence_timeout_s = 0.1

[teleop]
scheme = "antsm"
master = "M"
slave = "S"
kappa = 8.0
switching = "saturation"
delta = 0.005
nominal_delay_s = 0.02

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

Scenario pair(const std::vector<std::string>& sets) {
  const auto p = test::scratch_path("pair.toml");
  std::ofstream(p) << kPair;
  Scenario s = load_scenario(p.string(), sets);
  std::filesystem::remove(p);
  return s;
}

RunResult run(const std::vector<std::string>& sets) {
  Simulation sim(pair(sets));
  sim.run();
  return sim.result();
}

TEST(LinkSilence, EachSilenceIsReportedWithItsTimesAndReaction) {
  const std::vector<std::string> sets = {"network.auth.silence=\"drop\""};
  Simulation sim(pair(sets));
  sim.run();
  const RunResult& r = sim.result();
  std::size_t spans = 0;
  for (const LinkResult& l : r.links) {
    EXPECT_TRUE(l.silence_drop);
    for (const SilenceSpan& s : l.silences) {
      ++spans;
      // A silence starts 0.1 s after a packet that arrived at a whole millisecond.
      EXPECT_GT(s.silent_s, 0.1);
      if (s.heard_s >= 0.0) {
        EXPECT_GT(s.heard_s, s.silent_s);
        EXPECT_LE(s.heard_s, 3.0);
      }
    }
    EXPECT_EQ(l.rejected, 0U);  // lost, not forged: nothing was rejected
  }
  ASSERT_GT(spans, 0U) << "the loss model produced no burst over 0.1 s";
  const std::string md = report_markdown(pair(sets), r, false);
  EXPECT_NE(md.find("silent from"), std::string::npos) << md;
  EXPECT_NE(md.find("the law dropped its term"), std::string::npos);
  const std::string json = summary_json(pair(sets), r);
  EXPECT_NE(json.find("\"silences\""), std::string::npos);
  EXPECT_NE(json.find("\"silence_reaction\" : \"drop\""), std::string::npos) << json;
}

TEST(LinkSilence, DropDiffersFromHoldOnlyWhenANeighbourIsSilent) {
  const RunResult hold = run({"network.auth.silence=\"hold\""});
  const RunResult drop = run({"network.auth.silence=\"drop\""});
  ASSERT_EQ(hold.links.size(), drop.links.size());
  for (std::size_t k = 0; k < hold.links.size(); ++k) {  // the same network, the same silences
    ASSERT_EQ(hold.links[k].silences.size(), drop.links[k].silences.size());
  }
  EXPECT_NE(hold.agents[1].error.mean, drop.agents[1].error.mean);
  // Without loss nobody goes silent and the reaction is never used.
  const RunResult hold_ok = run({"network.auth.silence=\"hold\"", "network.loss.p_good_to_bad=0"});
  const RunResult drop_ok = run({"network.auth.silence=\"drop\"", "network.loss.p_good_to_bad=0"});
  for (const LinkResult& l : hold_ok.links) {
    EXPECT_TRUE(l.silences.empty());
  }
  EXPECT_EQ(hold_ok.agents[1].error.mean, drop_ok.agents[1].error.mean);
  EXPECT_EQ(hold_ok.agents[0].error.mean, drop_ok.agents[0].error.mean);
}

}  // namespace
}  // namespace silence_test
}  // namespace antsm::sil
