// The chapter-7 report (sil/kinds/smms/smms_kind.cpp, smms_report.cpp): the "smms.*" summary
// keys, their hooks in the run report, and the allocation table with the thesis's numbers for
// the two distributions of §7.3.
#include "sil/report/run_report.hpp"
#include "sil/scenario/scenario.hpp"
#include "sil/sim/run_kind.hpp"
#include "sil/sim/simulation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <string>

namespace antsm::sil {
namespace {

BoxStats box(double mean, double min, double max) {
  BoxStats b;
  b.n = 100;
  b.mean = mean;
  b.stddev = 0.5 * (max - min);
  b.median = mean;
  b.min = min;
  b.max = max;
  return b;
}

SmmsResult synthetic() {
  SmmsResult s;
  // Move-assigned: GCC 12 misreads assigning a short literal as an overflow (-Wstringop-overflow).
  s.master = std::string("M");
  s.leader = std::string("L");
  s.follower = std::string("F");
  s.object_wrench_mean << 0.01, -0.02, 4.41, 0.0, 0.0, 0.0;
  s.leader_wrench_mean << 0.005, -0.01, 2.21, 1e-4, 0.0, 0.0;
  s.follower_wrench_mean << 0.005, -0.01, 2.2, -1e-4, 0.0, 0.0;
  s.displacement << 0.0, 0.002, 0.0;
  s.additional_torque_mean << 0.0088, 0.0, 0.0;
  s.allocated_torque_mean << 0.0, 0.0, 0.0;
  s.resultant_error_max = 1e-12;
  s.internal_force_max << 0.01, 0.03, 0.02;
  s.internal_torque_max << 4e-4, 1e-4, 2e-4;
  s.printed_force_max << 1e-4, 9e-4, 4e-4;
  s.printed_torque_max << 1e-7, 1e-8, 4e-8;
  s.internal_force = box(0.012, 0.0, 0.031);
  s.internal_torque = box(1e-4, 0.0, 4e-4);
  s.squeeze_max = 2e-4;
  s.squeeze_initial = 1e-5;
  s.master_position_error = box(-1.5e-3, -3.0e-3, -0.1e-3);
  s.master_orientation_error = box(0.2e-3, -3.5e-3, 4.0e-3);
  s.object_position_error = box(1e-3, -2e-3, 3e-3);
  s.object_orientation_error = box(2e-3, -4e-3, 5e-3);
  s.follower_position_error = box(1e-4, -2e-4, 3e-4);
  s.follower_orientation_error = box(2e-4, -4e-4, 5e-4);
  s.master_convergence_s = 2.9;
  s.object_convergence_s = 4.8;
  s.force_prediction_error = box(0.05, 0.001, 0.2);
  s.leader_wrench_final << 0.0, 0.0, 2.2, 0.0, 0.0, 0.0;
  s.predicted_wrench_final << 0.0, 0.0, 2.15, 0.0, 0.0, 0.0;
  s.master_torque_ratio = 0.4;
  s.leader_torque_ratio = 0.6;
  s.follower_torque_ratio = 0.7;
  s.slave_torque_limit << 0.5, 0.5, 0.5;
  return s;
}

Scenario scenario(double zeta0, double zeta1) {
  Scenario sc;
  sc.name = std::string("smms-test");
  sc.description = std::string("Two slaves hold one object.");
  sc.thesis_section = std::string("§7.3");
  sc.overrides = {"smms.h0=5"};
  SmmsSpec s;
  s.master = std::string("M");
  s.leader = std::string("L");
  s.follower = std::string("F");
  s.zeta = {zeta0, zeta1};
  s.lambda = {zeta0, zeta1};
  sc.run = s;
  return sc;
}

RunResult run() {
  RunResult r;
  r.simulated_s = 10.0;
  r.detail = synthetic();
  return r;
}

const RunKind& smms() {
  return *find_kind("smms");
}

std::map<std::string, double> values_of(const SmmsResult& s) {
  RunResult r;
  r.detail = s;
  std::map<std::string, double> v;
  smms().add_values(r, v);
  return v;
}

std::string page(const Scenario& sc, const RunResult& r, bool plots) {
  return smms().report(sc, r, plots);
}

bool has(const std::string& text, const std::string& what) {
  return text.find(what) != std::string::npos;
}

TEST(SmmsReport, ValuesCarryEveryKeyWithItsValue) {
  const std::map<std::string, double> v = values_of(synthetic());
  // 5 wrenches x 6 + 10 vectors x 3 + 10 scalars + 9 statistics x 5 + 2 maxima over the axes.
  EXPECT_EQ(v.size(), 117U);
  EXPECT_TRUE(std::all_of(v.begin(), v.end(),
                          [](const auto& kv) { return kv.first.rfind("smms.", 0) == 0; }));
  EXPECT_DOUBLE_EQ(v.at("smms.object_wrench.fz"), 4.41);
  EXPECT_DOUBLE_EQ(v.at("smms.leader_wrench.fz"), 2.21);
  EXPECT_DOUBLE_EQ(v.at("smms.leader_wrench.tx"), 1e-4);
  EXPECT_DOUBLE_EQ(v.at("smms.follower_wrench.fz"), 2.2);
  EXPECT_DOUBLE_EQ(v.at("smms.follower_wrench.tx"), -1e-4);
  EXPECT_DOUBLE_EQ(v.at("smms.displacement.y"), 0.002);
  EXPECT_DOUBLE_EQ(v.at("smms.additional_torque.x"), 0.0088);
  EXPECT_DOUBLE_EQ(v.at("smms.allocated_torque.z"), 0.0);
  EXPECT_DOUBLE_EQ(v.at("smms.internal_force_max.y"), 0.03);
  EXPECT_DOUBLE_EQ(v.at("smms.internal_force_max.max"), 0.03);
  EXPECT_DOUBLE_EQ(v.at("smms.internal_torque_max.max"), 4e-4);
  EXPECT_DOUBLE_EQ(v.at("smms.printed_force_max.y"), 9e-4);
  EXPECT_DOUBLE_EQ(v.at("smms.printed_torque_max.z"), 4e-8);
  EXPECT_DOUBLE_EQ(v.at("smms.slave_torque_limit.x"), 0.5);
  EXPECT_DOUBLE_EQ(v.at("smms.resultant_error_max"), 1e-12);
  EXPECT_DOUBLE_EQ(v.at("smms.squeeze_max"), 2e-4);
  EXPECT_DOUBLE_EQ(v.at("smms.squeeze_initial"), 1e-5);
  EXPECT_DOUBLE_EQ(v.at("smms.master_convergence_s"), 2.9);
  EXPECT_DOUBLE_EQ(v.at("smms.object_convergence_s"), 4.8);
  EXPECT_DOUBLE_EQ(v.at("smms.torque_ratio.master"), 0.4);
  EXPECT_DOUBLE_EQ(v.at("smms.torque_ratio.leader"), 0.6);
  EXPECT_DOUBLE_EQ(v.at("smms.torque_ratio.follower"), 0.7);
  EXPECT_DOUBLE_EQ(v.at("smms.master_position_error.min"), -3.0e-3);
  EXPECT_DOUBLE_EQ(v.at("smms.master_position_error.max"), -0.1e-3);
  EXPECT_DOUBLE_EQ(v.at("smms.master_orientation_error.max"), 4.0e-3);
  EXPECT_DOUBLE_EQ(v.at("smms.internal_force.max"), 0.031);
  EXPECT_DOUBLE_EQ(v.at("smms.internal_torque.stddev"), 2e-4);
  EXPECT_DOUBLE_EQ(v.at("smms.object_position_error.median"), 1e-3);
  EXPECT_DOUBLE_EQ(v.at("smms.object_orientation_error.mean"), 2e-3);
  EXPECT_DOUBLE_EQ(v.at("smms.follower_position_error.min"), -2e-4);
  EXPECT_DOUBLE_EQ(v.at("smms.follower_orientation_error.max"), 5e-4);
  EXPECT_DOUBLE_EQ(v.at("smms.force_prediction_error.mean"), 0.05);
  EXPECT_DOUBLE_EQ(v.at("smms.leader_wrench_final.fz"), 2.2);
  EXPECT_DOUBLE_EQ(v.at("smms.predicted_wrench_final.fz"), 2.15);
}

TEST(SmmsReport, RunReportHooksUseTheSmmsParts) {
  const Scenario sc = scenario(0.5, 0.5);
  const RunResult r = run();
  const auto v = summary_values(sc, r);
  EXPECT_DOUBLE_EQ(v.at("smms.leader_wrench.fz"), 2.21);
  const std::string json = summary_json(sc, r);
  EXPECT_TRUE(has(json, "\"smms\""));
  EXPECT_TRUE(has(json, "\"follower\" : \"F\"") || has(json, "\"follower\": \"F\"")) << json;
  EXPECT_TRUE(has(json, "\"leader_wrench.fz\""));
  EXPECT_FALSE(has(json, "\"graph\""));
  EXPECT_TRUE(has(report_markdown(sc, r, false), "## Wrench allocation (Figs. 7.11-7.13)"));
}

TEST(SmmsReport, EqualDistributionShowsTheThesisHalves) {
  const std::string md = page(scenario(0.5, 0.5), run(), false);
  EXPECT_TRUE(has(md,
                  "# smms-test (single master, two cooperating slaves)\n\nTwo slaves hold "
                  "one object.\n\nThesis: §7.3. Scenario file: ``, seed 1. Overrides: "
                  "`smms.h0=5`\n"))
      << md;
  EXPECT_TRUE(has(md, "## Wrench allocation (Figs. 7.11-7.13)"));
  EXPECT_TRUE(has(md, "thesis leader | thesis follower | thesis object |"));
  // The f_z row: ours, then the thesis's 2.2 / 2.2 N and about 4.4 N on the object.
  EXPECT_TRUE(has(md, "| fz (N) | 2.210 | 2.200 | 4.410 | 2.2 | 2.2 | about 4.4 |")) << md;
  EXPECT_FALSE(has(md, "-1.232"));
  EXPECT_TRUE(has(md, "## Internal wrench (Figs. 7.7-7.8)"));
  EXPECT_TRUE(has(md, "at most 0.02"));
  EXPECT_TRUE(has(md, "[-3.179, -0.105]"));
  EXPECT_TRUE(has(md, "[-3.684, 4.167]"));
  EXPECT_TRUE(has(md, "## Wrench prediction (Fig. 7.4)"));
  EXPECT_TRUE(has(md, "| M | master | Table 3.4 | 40.0% |"));
  EXPECT_TRUE(has(md, "| F | follower | [0.500, 0.500, 0.500] | 70.0% |"));
  EXPECT_FALSE(has(md, "![forces](forces.png)"));
}

TEST(SmmsReport, UnequalDistributionShowsTheThesisSplit) {
  const std::string md = page(scenario(0.3, 0.7), run(), true);
  EXPECT_TRUE(has(md, "| 2.210 | 2.200 | 4.410 | -1.232 | -2.864 | - |")) << md;
  EXPECT_TRUE(has(md, "0.016 |"));
  EXPECT_FALSE(has(md, "| 2.2 | 2.2 |"));
  EXPECT_TRUE(has(md, "![forces](forces.png)"));
  EXPECT_TRUE(has(md, "![internal](internal.png)"));
}

TEST(SmmsReport, OtherDistributionHasNoThesisColumn) {
  const std::string md = page(scenario(0.4, 0.6), run(), false);
  EXPECT_FALSE(has(md, "thesis leader"));
  EXPECT_FALSE(has(md, "-1.232"));
  EXPECT_TRUE(has(md, "| fz (N) | 2.210 | 2.200 | 4.410 |\n"));
}

TEST(SmmsReport, LiftedSlaveLimitIsReportedAsADeviation) {
  Scenario sc = scenario(0.5, 0.5);
  EXPECT_FALSE(has(page(sc, run(), false), "Deviation from Table 3.4"));
  std::get<SmmsSpec>(sc.run).slave_torque_limit_nm = 0.5;
  EXPECT_TRUE(has(page(sc, run(), false), "Deviation from Table 3.4"));
}

TEST(SmmsReport, EmptyResultDoesNotCrash) {
  Scenario sc;
  sc.name = std::string("empty");
  sc.run = SmmsSpec{};
  RunResult r;
  r.detail = SmmsResult{};
  const std::string md = report_markdown(sc, r, true);
  EXPECT_TRUE(has(md, "# empty"));
  EXPECT_TRUE(has(md, "## Torques"));
  EXPECT_DOUBLE_EQ(values_of(SmmsResult{}).at("smms.internal_force_max.max"), 0.0);
  EXPECT_TRUE(has(md, "## Wrench allocation"));
}

}  // namespace
}  // namespace antsm::sil
