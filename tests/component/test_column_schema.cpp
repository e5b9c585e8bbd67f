#include "sil/report/column_schema.hpp"
#include "sil/report/mat_file.hpp"
#include "sil/report/run_report.hpp"
#include "sil/scenario/scenario.hpp"
#include "sil/sim/simulation.hpp"

#include "tests/support/scratch_path.hpp"
#include "tests/support/source_dir.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace antsm::sil {
namespace {

namespace fs = std::filesystem;

fs::path scenario_dir() {
  return source_dir() / "sil" / "scenarios";
}

bool is_matlab_identifier(const std::string& s) {
  const auto letter = [](char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z'); };
  return !s.empty() && s.size() <= kMatlabNameMax && letter(s.front()) &&
         std::ranges::all_of(
             s, [&](char c) { return letter(c) || (c >= '0' && c <= '9') || c == '_'; });
}

// Every column of the scenario (constructed, not run) has a unit and a description, and a
// unique MATLAB field. Returns the kind.
std::string check_columns(const Scenario& sc, const std::string& what) {
  const Simulation sim(sc);
  const std::vector<std::string>& cols = sim.timeseries().columns();
  std::vector<ColumnSchema> schema;
  try {
    schema = column_schema(schema_context(sc), cols);
  } catch (const UnknownColumnError& e) {
    ADD_FAILURE() << what << ": " << e.what();
    return kind_name(sc);
  }
  EXPECT_EQ(schema.size(), cols.size()) << what;
  std::set<std::string> fields;
  for (const ColumnSchema& c : schema) {
    EXPECT_FALSE(c.info.unit.empty()) << what << ": " << c.column;
    EXPECT_FALSE(c.info.description.empty()) << what << ": " << c.column;
    EXPECT_TRUE(is_matlab_identifier(c.mat_field)) << what << ": " << c.mat_field;
    EXPECT_TRUE(fields.insert(c.mat_field).second) << what << ": duplicate " << c.mat_field;
  }
  return kind_name(sc);
}

// The hard check: every bundled scenario, and every [[case]] of it, has a known unit for
// every column.
TEST(ColumnSchema, EveryBundledScenarioColumnHasAUnit) {
  std::set<std::string> kinds;
  int scenarios = 0;
  for (const auto& f : fs::directory_iterator(scenario_dir())) {
    if (f.path().extension() != ".toml") {
      continue;
    }
    ++scenarios;
    const Scenario base = load_scenario(f.path().string());
    kinds.insert(check_columns(base, f.path().filename().string()));
    for (const CaseSpec& c : base.cases) {
      const Scenario sc = load_scenario(f.path().string(), c.sets);
      kinds.insert(check_columns(sc, f.path().filename().string() + " case " + c.name));
    }
  }
  EXPECT_GE(scenarios, 9);
  EXPECT_EQ(kinds, (std::set<std::string>{"consensus", "smms", "teleop"}));
}

// The message of the UnknownColumnError that column_info() throws ("" if it does not).
std::string unknown_column_error(std::string_view column, const SchemaContext& ctx) {
  try {
    (void)column_info(column, ctx);
  } catch (const UnknownColumnError& e) {
    return e.what();
  }
  return "";
}

TEST(ColumnSchema, AnUnknownColumnIsAnErrorNamingIt) {
  const SchemaContext ctx{"consensus", SchemaSpace::kPosition, {"F1", "F2"}};
  const std::string e = unknown_column_error("F1_bogus", ctx);
  EXPECT_NE(e.find("'F1_bogus'"), std::string::npos) << e;
  // Not an arm, a link from no arm, no joint index, no axis w, nothing after the arm.
  for (const char* column : {"F9_x", "X_to_F1_lost", "F1_q", "F1_w", "F1_", "t"}) {
    EXPECT_FALSE(unknown_column_error(column, ctx).empty()) << column;
  }
}

TEST(ColumnSchema, AnUnknownKindIsAnError) {
  EXPECT_THROW((void)column_info("t_s", SchemaContext{"nope", {}, {}}), std::invalid_argument);
}

struct UnitCase {
  const SchemaContext& ctx;
  const char* column;
  const char* unit;
};

TEST(ColumnSchema, UnitsFollowTheKindAndTheTaskSpace) {
  const SchemaContext c{"consensus", SchemaSpace::kPosition, {"F1", "fe", "arm_2"}};
  const SchemaContext full{"consensus", SchemaSpace::kFullPose, {"F1"}};
  const SchemaContext t{"teleop", SchemaSpace::kPosition, {"master", "slave"}};
  const SchemaContext s{"smms", SchemaSpace::kFullPose, {}};
  const SchemaContext any{"consensus", SchemaSpace::kPosition, {}};  // any prefix ending in _
  const std::vector<UnitCase> cases{
      {c, "t_s", "s"},
      {c, "L_y", "m"},
      {c, "F1_q2", "rad"},
      {c, "F1_tau3", "N m"},
      {c, "F1_R2_ref", "rad^2"},
      {c, "F1_Vq1", "rad^2/s"},
      {c, "fe_x", "m"},  // an arm called fe
      {c, "arm_2_e", "m"},
      {c, "arm_2_to_F1_age_ms", "ms"},
      {c, "L_to_arm_2_lost", "1"},
      {c, "F1_s", "m"},
      {c, "F1_theta", "N"},
      {full, "F1_s", "mixed(m,1)"},
      {full, "F1_Bsd", "mixed(m/s,1/s)"},
      {full, "F1_x", "m"},
      {t, "t", "s"},
      {t, "fe_x", "N"},  // a teleoperation force
      {t, "slave_e_z", "m"},
      {t, "master_s_norm", "m"},
      {t, "slave_Ba", "m/s^2"},
      {s, "hO_tz", "N m"},
      {s, "m_ea_x", "1"},
      {s, "l_theta", "mixed(N,N m)"},
      {any, "my_arm_qhat3", "rad"},
      {any, "a_to_b_omega", "1"},
  };
  for (const UnitCase& u : cases) {
    EXPECT_EQ(column_info(u.column, u.ctx).unit, u.unit) << u.ctx.kind << " " << u.column;
  }
  EXPECT_EQ(column_info("F1_q2", c).description, "joint 2 angle (true)");
  EXPECT_EQ(column_info("L_to_F1_lost", full).description,
            "L to F1: 1 if the link's last packet was lost, else 0");
}

TEST(MatFile, IdentifierMappingIsDeterministic) {
  const std::vector<std::pair<std::string, std::string>> cases{
      {"F1_x", "F1_x"},    {"1", "x1"},
      {"a-b.c", "a_b_c"},  {"_a", "x_a"},
      {"", "x"},           {"end", "xend"},
      {"\xc2\xa7", "x__"}, {std::string(70, 'a'), std::string(63, 'a')}};
  for (const auto& [name, id] : cases) {
    EXPECT_EQ(matlab_identifier(name), id) << name;
  }
  EXPECT_EQ(matlab_field_names({"a-b", "a_b", "a.b", "c"}),
            (std::vector<std::string>{"a_b", "a_b_2", "a_b_3", "c"}));
  const std::string long_name(70, 'b');
  EXPECT_EQ(matlab_field_names({long_name, long_name})[1], std::string(61, 'b') + "_2");
}

TEST(MatFile, TextIsUtf16) {
  EXPECT_EQ(utf16_units("a\xc2\xa7"), (std::vector<std::uint16_t>{'a', 0xA7}));
  EXPECT_EQ(utf16_units("\xe2\x82\xac"), (std::vector<std::uint16_t>{0x20AC}));
  EXPECT_EQ(utf16_units("\xf0\x9f\x98\x80"), (std::vector<std::uint16_t>{0xD83D, 0xDE00}));
  EXPECT_EQ(utf16_units("\xff\xc0\x80"), (std::vector<std::uint16_t>{0xFFFD, 0xFFFD, 0xFFFD}));
}

TEST(MatFile, VersionFollowsTheSize) {
  EXPECT_EQ(mat_version_for(10001, 60), MatVersion::kV5);
  EXPECT_EQ(mat_version_for(1'000'000, 300), MatVersion::kV73);
}

// A short run of the bundled omni-network-pd, once for the tests below.
const Simulation& short_run() {
  static Simulation sim(load_scenario((scenario_dir() / "omni-network-pd.toml").string(),
                                      {"scenario.duration_s=0.2", "output.metrics_from_s=0.1"}));
  static const bool ran = [] {
    sim.run();
    return true;
  }();
  (void)ran;
  return sim;
}

std::vector<ColumnSchema> short_run_schema() {
  return column_schema(schema_context(short_run().scenario()), short_run().timeseries().columns());
}

std::vector<std::string> run_mat_variables() {
  return {"ts", "units", "descriptions", "columns", "summary", "scenario"};
}

TEST(RunOutputs, WritesTheSidecarAndRunMat) {
  const fs::path dir = test::scratch_path("out");
  fs::remove_all(dir);
  write_run_outputs(short_run(), dir, false);
  EXPECT_EQ(mat_variable_names(dir / "run.mat"), run_mat_variables());
  const std::ifstream in(dir / "timeseries.schema.json");
  std::stringstream json;
  json << in.rdbuf();
  EXPECT_NE(json.str().find(R"("name" : "L_to_F1_age_ms")"), std::string::npos) << json.str();
  EXPECT_NE(json.str().find(R"("unit" : "N m")"), std::string::npos);
  for (const auto& e : fs::directory_iterator(dir)) {
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << e.path();
  }
  fs::remove_all(dir);
}

TEST(RunOutputs, WritesV73OnRequest) {
  const fs::path dir = test::scratch_path("v73");
  fs::create_directories(dir);
  write_run_mat(dir / "run.mat", short_run().scenario(), short_run().result(),
                short_run().timeseries(), short_run_schema(), MatVersion::kV73);
  std::vector<std::string> names = mat_variable_names(dir / "run.mat");  // HDF5: by name
  std::vector<std::string> expected = run_mat_variables();
  std::ranges::sort(names);
  std::ranges::sort(expected);
  EXPECT_EQ(names, expected);
  fs::remove_all(dir);
}

TEST(RunOutputs, AFailedWriteNamesTheFileAndLeavesNothing) {
  const fs::path dir = test::scratch_path("fail");
  fs::create_directories(dir);
  const fs::path target = dir / "missing" / "run.mat";
  try {
    write_run_mat(target, short_run().scenario(), short_run().result(), short_run().timeseries(),
                  short_run_schema());
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(target.string()), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::is_empty(dir));
  fs::remove_all(dir);
}

TEST(RunOutputs, ASchemaOfAnotherTableIsRejectedBeforeWriting) {
  const fs::path dir = test::scratch_path("wrong");
  fs::create_directories(dir);
  std::vector<ColumnSchema> wrong = short_run_schema();
  wrong.pop_back();
  EXPECT_THROW(write_run_mat(dir / "run.mat", short_run().scenario(), short_run().result(),
                             short_run().timeseries(), wrong),
               std::invalid_argument);
  EXPECT_TRUE(fs::is_empty(dir));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace antsm::sil
