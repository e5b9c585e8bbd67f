// Scenario validation: every bad input is rejected with the file, the line, the dotted key,
// the value and what was expected; every bundled scenario is valid.
#include "sil/scenario/scenario.hpp"
#include "sil/scenario/toml_reader.hpp"
#include "tests/support/source_dir.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace antsm::sil {
namespace {

namespace fs = std::filesystem;

const char* kValid = R"toml([scenario]
name = "t"
duration_s = 1.0

[leader]
kind = "task"
position = ["0.2", "0.05*sin(t)", "0.05"]

[network]
adjacency = [[0]]
leader_weights = [1]

[controller]
kind = "consensus_pd"
kp = [60, 60, 60]
kd = [2, 2, 2]

[[arm]]
model = "omni"
q0 = [0.0, 0.5, -1.0]
)toml";

class ScenarioFile : public ::testing::Test {
 protected:
  std::string write(const std::string& text) {
    const fs::path p = fs::temp_directory_path() /
                       ("antsm_scenario_" + std::to_string(counter_++) + "_" +
                        ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".toml");
    std::ofstream(p) << text;
    files_.push_back(p);
    return p.string();
  }
  void TearDown() override {
    for (const auto& f : files_) {
      fs::remove(f);
    }
  }
  // The error text of loading text with overrides ("" if it loads).
  std::string error(const std::string& text, const std::vector<std::string>& sets = {}) {
    try {
      (void)load_scenario(write(text), sets);
    } catch (const ScenarioError& e) {
      return e.what();
    }
    return "";
  }
  static std::string replace(std::string s, const std::string& a, const std::string& b) {
    const auto at = s.find(a);
    EXPECT_NE(at, std::string::npos) << a;
    return s.replace(at, a.size(), b);
  }

 private:
  std::vector<fs::path> files_;
  int counter_ = 0;
};

TEST_F(ScenarioFile, ValidScenarioLoadsWithDefaults) {
  const Scenario s = load_scenario(write(kValid));
  EXPECT_EQ(s.name, "t");
  EXPECT_EQ(s.arms.size(), 1U);
  EXPECT_EQ(s.arms[0].name, "F1");
  EXPECT_DOUBLE_EQ(s.control_period_s, 1e-3);
  EXPECT_DOUBLE_EQ(s.metrics_to_s, 1.0);
}

TEST_F(ScenarioFile, UnknownKeyNamesFileLineAndAllowedKeys) {
  const std::string e = error(replace(kValid, "duration_s = 1.0", "duration_s = 1.0\ndurtion = 2"));
  EXPECT_NE(e.find(".toml:4: unknown key scenario.durtion"), std::string::npos) << e;
  EXPECT_NE(e.find("duration_s"), std::string::npos) << e;  // listed among the allowed keys
}

TEST_F(ScenarioFile, WrongTypeNamesValueAndExpectation) {
  const std::string e = error(replace(kValid, "duration_s = 1.0", "duration_s = true"));
  EXPECT_NE(e.find(":3: scenario.duration_s = true is a boolean; expected a number"),
            std::string::npos)
      << e;
  const std::string e2 = error(replace(kValid, "model = \"omni\"", "model = \"puma\""));
  EXPECT_NE(e2.find("arm.0.model = \"puma\" is not allowed: expected one of omni, two_link"),
            std::string::npos)
      << e2;
}

TEST_F(ScenarioFile, OutOfRangeNamesTheRange) {
  const std::string e =
      error(replace(kValid, "leader_weights = [1]",
                    "leader_weights = [1]\ndelay = { kind = \"constant\", mean_s = -0.1 }"));
  EXPECT_NE(e.find("network.delay.mean_s = -0.1 is out of range: expected 0 <= mean_s <= 10 (s)"),
            std::string::npos)
      << e;
}

TEST_F(ScenarioFile, JointRangeOfTable34) {
  const std::string e = error(replace(kValid, "q0 = [0.0, 0.5, -1.0]", "q0 = [0.0, 0.5, -0.1]"));
  EXPECT_NE(
      e.find("arm.0.q0 [3] = -0.1 is outside the joint range [-2.45, -0.25] rad of Table 3.4"),
      std::string::npos)
      << e;
}

TEST_F(ScenarioFile, ExpressionErrorsPointIntoTheString) {
  const std::string e = error(replace(kValid, "\"0.05*sin(t)\"", "\"0.05*sin(f*t)\""));
  EXPECT_NE(e.find("leader.position[2]"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown name 'f'"), std::string::npos) << e;
  // With a [constants] table the same expression is fine.
  EXPECT_EQ(error("[constants]\nf = \"pi/40\"\n" +
                  replace(kValid, "\"0.05*sin(t)\"", "\"0.05*sin(f*t)\"")),
            "");
}

TEST_F(ScenarioFile, CrossChecks) {
  EXPECT_NE(error(replace(kValid, "leader_weights = [1]", "leader_weights = [1, 1]"))
                .find("has 1 [[arm]] tables but network.leader_weights has 2"),
            std::string::npos);
  EXPECT_NE(error(replace(kValid, "leader_weights = [1]", "leader_weights = [0]"))
                .find("not globally reachable"),
            std::string::npos);
  EXPECT_NE(error(replace(kValid, "kp = [60, 60, 60]", "kp = [60, 60]"))
                .find("controller.kp has 2 values; expected 3"),
            std::string::npos);
  EXPECT_NE(error(replace(kValid, "kind = \"consensus_pd\"", "kind = \"joint_pd\""))
                .find("needs leader.kind = \"joint\""),
            std::string::npos);
  EXPECT_NE(error(kValid, {"scenario.physics_step_s=0.0003"}).find("whole multiple"),
            std::string::npos);
}

TEST_F(ScenarioFile, OverridesAreAppliedAndValidated) {
  const std::string path = write(kValid);
  const Scenario s = load_scenario(path, {"scenario.duration_s=2.5", "arm.0.q0=[0.1, 0.6, -1.1]"});
  EXPECT_DOUBLE_EQ(s.duration_s, 2.5);
  EXPECT_DOUBLE_EQ(s.arms[0].q0[0], 0.1);
  EXPECT_NE(error(kValid, {"scenario.duraton_s=2"}).find("unknown key scenario.duraton_s"),
            std::string::npos);
  EXPECT_NE(error(kValid, {"arm.3.q0=[0,0,0]"}).find("'3' is not an index of an array of 1"),
            std::string::npos);
  EXPECT_NE(error(kValid, {"scenario.duration_s"}).find("expected key=value"), std::string::npos);
  // A run shortened below its metrics window is refused before it runs, with what to change.
  const std::string shortened =
      error(std::string(kValid) + "\n[output]\nmetrics_from_s = 5.0\n", {"scenario.duration_s=1"});
  EXPECT_NE(shortened.find("output.metrics_from_s = 5 s starts at or after the end of the run "
                           "(scenario.duration_s = 1 s)"),
            std::string::npos)
      << shortened;
  EXPECT_NE(shortened.find("--set output.metrics_from_s=0.5"), std::string::npos) << shortened;
}

TEST_F(ScenarioFile, EstimationTablesAreCheckedAgainstTheArms) {
  const std::string ntsm =
      replace(kValid, "kind = \"consensus_pd\"\nkp = [60, 60, 60]\nkd = [2, 2, 2]",
              "kind = \"ntsm\"\ntask_space = \"position\"");
  const std::string est =
      "controller.estimator={measurement_variance_rad2=[0.1,0.1,0.1], "
      "process_intensity=[0.01,0.01,0.01,0,0,0], initial_variance=[1,1,1,1,1,1]}";
  const Scenario s = load_scenario(write(ntsm), {est});
  const ControllerSpec& c = spec_of<ConsensusSpec>(s).controller;
  EXPECT_TRUE(c.estimator.enabled);
  EXPECT_DOUBLE_EQ(c.estimator.mu, 1e-3);  // the thesis's default
  const std::string short_v =
      "controller.estimator={measurement_variance_rad2=[0.1,0.1,0.1], "
      "process_intensity=[0.01,0.01,0.01], initial_variance=[1,1,1,1,1,1]}";
  std::string e = error(ntsm, {short_v});
  EXPECT_NE(e.find("controller.estimator.process_intensity has 3 values; expected 6 for arm F1 "
                   "(a omni, one per state [q; q_dot])"),
            std::string::npos)
      << e;
  e = error(ntsm, {"controller.energy_index={damping=[0.2,0.2,0.2], energy_min_j=0.5, "
                   "energy_max_j=0.1}"});
  EXPECT_NE(e.find("controller.energy_index.energy_max_j = 0.1"), std::string::npos) << e;
  EXPECT_NE(e.find("must be greater than energy_min_j"), std::string::npos) << e;
  e = error(ntsm, {"controller.energy_index={damping=[0.2,0.2,0.2], energy_max_j=0.1}",
                   "controller.selection={agents=[\"F9\"]}"});
  EXPECT_NE(e.find("controller.selection.agents names \"F9\", which is not an [[arm]]"),
            std::string::npos)
      << e;
  e = error(ntsm, {"controller.selection={desired_index=0.85}"});
  EXPECT_NE(e.find("needs [controller.energy_index]"), std::string::npos) << e;
  e = error(kValid,
            {"arm.0.sensor={noise_std_rad=[0.1,0.1,0.1], noise_variance_rad2=[0.01,0.01,0.01]}"});
  EXPECT_NE(e.find("noise_variance_rad2 and noise_std_rad are both given"), std::string::npos) << e;
  const Scenario v =
      load_scenario(write(kValid), {"arm.0.sensor={noise_variance_rad2=[0.04,0.09,0.16]}"});
  EXPECT_DOUBLE_EQ(v.arms[0].noise_std[2], 0.4);
  e = error(kValid, {"arm.0.sensor={noise_burst={factor=3, from_s=5, to_s=2}}"});
  EXPECT_NE(e.find("arm.0.sensor.noise_burst.to_s = 2"), std::string::npos) << e;
}

TEST_F(ScenarioFile, TomlSyntaxErrorsCarryLineAndColumn) {
  const std::string e = error("[scenario\nname = 1\n");
  EXPECT_NE(e.find(".toml:1:"), std::string::npos) << e;
}

TEST(BundledScenarios, AllValidate) {
  const fs::path dir = antsm::sil::source_dir() / "sil" / "scenarios";
  int n = 0;
  for (const auto& f : fs::directory_iterator(dir)) {
    if (f.path().extension() == ".toml") {
      EXPECT_NO_THROW((void)load_scenario(f.path().string())) << f.path();
      ++n;
    }
  }
  EXPECT_GT(n, 0);
}

// A minimal chapter-6 run: master and slave Omnis and the [teleop] table.
const char* const kTeleop = R"toml(
[scenario]
name = "teleop"
duration_s = 1.0
wiring = "direct"

[network]
delay = { kind = "constant", mean_s = 0.05 }

[teleop]
scheme = "antsm"
master = "M"
slave = "S"
kappa = 8.0

[[arm]]
name = "M"
model = "omni"
q0 = [0.0, 0.5, -1.0]
human_force = ["0.01", "0", "0"]

[[arm]]
name = "S"
model = "omni"
q0 = [0.1, 0.5, -1.0]
environment = { constant = [0.02, 0.0, 0.0] }
)toml";

TEST_F(ScenarioFile, TeleopTablesAreCheckedAgainstTheArms) {
  const Scenario s = load_scenario(write(kTeleop));
  EXPECT_STREQ(kind_name(s), "teleop");
  EXPECT_EQ(spec_of<TeleopSpec>(s).master, "M");
  EXPECT_EQ(spec_of<TeleopSpec>(s).scheme, TeleopScheme::kAntsm);
  EXPECT_THROW((void)spec_of<SmmsSpec>(s), std::logic_error);
  EXPECT_NE(error(kTeleop, {"teleop.slave=\"M\""}).find("must name the two different [[arm]]"),
            std::string::npos);
  EXPECT_NE(error(kTeleop, {"teleop.master=\"X\""}).find("teleop.master = \"X\""),
            std::string::npos);
  EXPECT_NE(error(kTeleop, {"teleop.scheme=\"p_like\""}).find("needs its gains kp and kd"),
            std::string::npos);
  EXPECT_NE(error(kTeleop, {"teleop.scheme=\"wave\""}).find("expected one of antsm, ntsm, p_like"),
            std::string::npos);
  EXPECT_NE(error(replace(kTeleop, "human_force = [\"0.01\", \"0\", \"0\"]\n", ""))
                .find("has no human_force"),
            std::string::npos);
  EXPECT_NE(error(kTeleop, {"arm.1.human_force=[\"0\", \"0\", \"0\"]"}).find("expected none"),
            std::string::npos);
  EXPECT_NE(error(kTeleop, {"network.adjacency=[[0]]"}).find("expected neither"),
            std::string::npos);
  EXPECT_NE(
      error(kTeleop + std::string("\n[leader]\nkind = \"task\"\n")).find("is given with [teleop]"),
      std::string::npos);
  EXPECT_NE(error(kTeleop, {"teleop.impedance={balance_initial_force=true, bias=[1,1,1]}"})
                .find("expected one of them"),
            std::string::npos);
}

}  // namespace
}  // namespace antsm::sil
