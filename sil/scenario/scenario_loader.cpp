#include "firmware/math/ntsm_power.hpp"
#include "firmware/model/phantom_omni.hpp"
#include "firmware/model/two_link_planar.hpp"
#include "sil/common/data_file.hpp"
#include "sil/net/graph.hpp"
#include "sil/net/link_keys.hpp"
#include "sil/scenario/loader_parts.hpp"
#include "sil/scenario/scenario.hpp"
#include "sil/scenario/toml_reader.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace antsm::sil {

int dof_of(ArmKind k) {
  return k == ArmKind::kOmni ? 3 : 2;
}
const char* name_of(ArmKind k) {
  return k == ArmKind::kOmni ? "omni" : "two_link";
}

namespace {

std::string seconds_text(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

using detail::expand_case_grid;
using detail::read_cases;
using detail::read_controller;
using detail::read_references;

constexpr Range kProbability{0.0, 1.0};

std::vector<TrajectorySample> parse_trajectory_csv(const std::string& text, const std::string& path,
                                                   TableReader& r) {
  DataLines lines(text, path);
  std::string_view line;
  if (!lines.next(line) || !line.starts_with("t_s,x,y,z")) {
    r.fail("file", "= \"" + path + "\": the first line must be the header t_s,x,y,z");
  }
  std::vector<TrajectorySample> out;
  while (lines.next(line)) {
    if (line.empty()) {
      continue;
    }
    std::istringstream row{std::string(line)};
    TrajectorySample s{};
    char c1 = 0;
    char c2 = 0;
    char c3 = 0;
    const std::string at = path + ":" + std::to_string(lines.number());
    if (!(row >> s.t_s >> c1 >> s.p(0) >> c2 >> s.p(1) >> c3 >> s.p(2)) || c1 != ',' || c2 != ',' ||
        c3 != ',') {
      throw ScenarioError(at + ": expected t_s,x,y,z, found '" + std::string(line) + "'");
    }
    if (!out.empty() && !(s.t_s > out.back().t_s)) {
      throw ScenarioError(at + ": t_s = " + std::to_string(s.t_s) + " does not increase");
    }
    out.push_back(s);
  }
  if (out.size() < 4) {
    throw ScenarioError(path + ": a recorded trajectory needs at least 4 samples");
  }
  return out;
}

// A recorded leader trajectory: the file's checks (a regular file, its size, its lines) name
// the key leader.file.
std::vector<TrajectorySample> read_trajectory_csv(const std::string& path, TableReader& r) {
  try {
    return parse_trajectory_csv(read_data_file(path, kMaxDataFileBytes), path, r);
  } catch (const DataFileError& e) {
    r.fail("file", "= \"" + path + "\": " + e.what());
  }
}

std::string resolve(const std::string& scenario_file, const std::string& relative) {
  const std::filesystem::path p(relative);
  if (p.is_absolute()) {
    return relative;
  }
  return (std::filesystem::path(scenario_file).parent_path() / p).string();
}

LeaderSpec read_leader(TableReader r, const std::map<std::string, double>& constants) {
  LeaderSpec l;
  const std::string kind = r.choice("kind", {"joint", "task", "csv"});
  if (kind == "joint") {
    l.kind = LeaderKind::kJoint;
    l.arm = detail::arm_kind(r.choice("arm", {"omni", "two_link"}));
    // The leader's velocity and acceleration: two derivatives (sil/sim/leader.hpp).
    l.joint = r.expressions("q", static_cast<std::size_t>(dof_of(l.arm)), constants, 2);
  } else if (kind == "task") {
    l.kind = LeaderKind::kTask;
    l.position = r.expressions("position", 3, constants, 2);
  } else {
    l.kind = LeaderKind::kCsv;
    l.source = resolve(r.file(), r.string("file"));
    l.samples = read_trajectory_csv(l.source, r);
  }
  r.finish();
  return l;
}

DelaySpec read_delay(TableReader d, const std::string& file, const std::string& where) {
  DelaySpec delay;
  const std::string k = d.choice("kind", {"constant", "uniform", "normal", "trace"});
  delay.kind = k == "constant"  ? DelayKind::kConstant
               : k == "uniform" ? DelayKind::kUniform
               : k == "normal"  ? DelayKind::kNormal
                                : DelayKind::kTrace;
  if (delay.kind == DelayKind::kTrace) {
    const std::string path = resolve(file, d.string("file"));
    try {
      delay.trace = read_delay_trace(path);
    } catch (const std::runtime_error& e) {
      d.fail("file", "= \"" + path + "\": " + e.what());
    }
  } else {
    delay.mean_s = d.number("mean_s", Range{0.0, 10.0, "s"});
  }
  if (delay.kind == DelayKind::kUniform || delay.kind == DelayKind::kNormal) {
    delay.jitter_s = d.number("jitter_s", Range{0.0, 10.0, "s"});
    delay.correlation_s = d.number_or("correlation_s", 0.0, Range{0.0, 1e3, "s"});
  }
  if (delay.kind == DelayKind::kNormal) {
    delay.bound_s = d.number("bound_s", Range{0.0, 10.0, "s"});
  }
  try {
    delay.validate(where);
  } catch (const std::invalid_argument& e) {
    throw ScenarioError(file + ": " + e.what());
  }
  d.finish();
  return delay;
}

GilbertElliottSpec read_loss(TableReader l, const std::string& file) {
  GilbertElliottSpec loss = GilbertElliottSpec::none();
  const std::string m = l.choice("model", {"none", "bernoulli", "gilbert_elliott"});
  if (m == "bernoulli") {
    loss = GilbertElliottSpec::bernoulli(l.number("rate", Range{0.0, 0.99}));
  } else if (m == "gilbert_elliott") {
    loss.p_good_to_bad = l.number("p_good_to_bad", kProbability);
    loss.p_bad_to_good = l.number("p_bad_to_good", kProbability);
    loss.loss_good = l.number_or("loss_good", 0.0, kProbability);
    loss.loss_bad = l.number_or("loss_bad", 1.0, kProbability);
    try {
      loss.validate("network.loss");
    } catch (const std::invalid_argument& e) {
      throw ScenarioError(file + ": " + e.what());
    }
  }
  l.finish();
  return loss;
}

AuthSpec read_auth(TableReader a, const std::string& file) {
  AuthSpec s;
  s.key_file = a.string_or("key_file", "");
  if (!s.key_file.empty() && std::filesystem::path(s.key_file).is_relative()) {
    s.key_file = (std::filesystem::path(file).parent_path() / s.key_file).string();
  }
  if (!s.key_file.empty()) {  // refused now (mode, format), not in the middle of a run
    try {
      (void)read_key_file(s.key_file);
    } catch (const KeyFileError& e) {
      throw ScenarioError(file + ": network.auth.key_file: " + e.what());
    }
  }
  s.max_age_s = a.number_or("max_age_s", -1.0, Range{-1.0, 3600.0, "s"});
  s.max_lead_s = a.number_or("max_lead_s", s.max_lead_s, Range{0.0, 3600.0, "s"});
  s.silence_timeout_s =
      a.number_or("silence_timeout_s", s.silence_timeout_s, Range{0.0, 3600.0, "s"});
  s.silence_drop = a.choice_or("silence", "hold", {"hold", "drop"}) == "drop";
  s.position_bound_m = a.number_or("position_bound_m", s.position_bound_m, Range{0.0, 1e6, "m"});
  s.velocity_bound = a.number_or("velocity_bound", s.velocity_bound, Range{0.0, 1e6, "m/s"});
  s.acceleration_bound =
      a.number_or("acceleration_bound", s.acceleration_bound, Range{0.0, 1e9, "m/s^2"});
  s.force_bound = a.number_or("force_bound", s.force_bound, Range{0.0, 1e9, "N"});
  a.finish();
  return s;
}

// A teleoperation run has the fixed master-slave pair, no graph: adjacency and leader weights
// are then optional (and rejected by check_teleop if given).
NetworkSpec read_network(TableReader r, const std::string& file, bool teleop) {
  NetworkSpec net;
  if (!teleop || r.has("adjacency")) {
    net.adjacency = r.matrix("adjacency", Range{0.0, 1e6});
  }
  if (!teleop || r.has("leader_weights")) {
    net.leader_weights = r.numbers("leader_weights", 0, Range{0.0, 1e6});
  }
  net.packet_period_s = r.number_or("packet_period_s", 1e-3, Range{1e-5, 1.0, "s"});
  if (auto d = r.optional_table("delay")) {
    net.delay = read_delay(*d, file, "network.delay");
  }
  if (auto l = r.optional_table("loss")) {
    net.loss = read_loss(*l, file);
  }
  if (auto a = r.optional_table("auth")) {
    net.auth = read_auth(*a, file);
  }
  r.finish();
  return net;
}

void read_run(TableReader r, Scenario& s) {
  s.name = r.string("name");
  s.description = r.string_or("description", "");
  s.thesis_section = r.string_or("thesis", "");
  s.duration_s = r.number("duration_s", Range{1e-3, 86400.0, "s"});
  s.seed = static_cast<std::uint64_t>(
      r.integer_or("seed", 1, 0, std::numeric_limits<std::int64_t>::max()));
  s.control_period_s = r.number_or("control_period_s", 1e-3, Range{1e-5, 0.1, "s"});
  s.physics_step_s = r.number_or("physics_step_s", 1e-4, Range{1e-6, 0.1, "s"});
  s.wiring = r.choice_or("wiring", "nodes", {"nodes", "direct"}) == "direct" ? Wiring::kDirect
                                                                             : Wiring::kNodes;
  s.bus_bitrate_bps = r.number_or("bus_bitrate_bps", 1e6, Range{1e4, 1e6, "bit/s"});
  r.finish();
}

void read_output(std::optional<TableReader> r, Scenario& s) {
  s.metrics_to_s = s.duration_s;
  s.record_period_s = s.control_period_s;
  if (!r) {
    return;
  }
  s.record_period_s = r->number_or("record_period_s", s.control_period_s, Range{1e-5, 10.0, "s"});
  s.metrics_from_s = r->number_or("metrics_from_s", 0.0, Range{0.0, 1e9, "s"});
  // Mostly met when a run is shortened with --set scenario.duration_s: say what to change.
  if (s.metrics_from_s >= s.duration_s) {
    r->fail("metrics_from_s",
            "= " + seconds_text(s.metrics_from_s) +
                " s starts at or after the end of the run (scenario.duration_s = " +
                seconds_text(s.duration_s) +
                " s): expected a start before it; shorten the window too, e.g. "
                "--set output.metrics_from_s=" +
                seconds_text(s.duration_s / 2.0));
  }
  s.metrics_to_s = r->number_or("metrics_to_s", s.duration_s, Range{0.0, s.duration_s, "s"});
  s.plots = r->boolean_or("plots", true);
  s.convergence_fraction =
      r->number_or("convergence_fraction", s.convergence_fraction, Range{1e-6, 1.0});
  const std::string axis = r->choice_or("transition_axis", "none", {"none", "x", "y", "z"});
  s.transition_axis = axis == "x" ? 0 : axis == "y" ? 1 : axis == "z" ? 2 : -1;
  s.transition_split_s = r->number_or("transition_split_s", 0.0, Range{0.0, 1e6, "s"});
  r->finish();
}

// [[reference]], [[case]], [[case_grid]] and [report].
void read_cases_and_report(TableReader& root, Scenario& s) {
  if (root.has("reference")) {
    s.references = read_references(root.tables("reference"));
  }
  if (root.has("case")) {
    s.cases = read_cases(root.tables("case"));
  }
  if (root.has("case_grid")) {
    for (auto& g : root.tables("case_grid")) {
      auto expanded = expand_case_grid(g);
      s.cases.insert(s.cases.end(), expanded.begin(), expanded.end());
    }
  }
  root.known({"reference", "case", "case_grid"});
  if (auto r = root.optional_table("report")) {
    s.report.agents = r->strings_or("agents", {});
    s.report.metrics = r->strings_or("metrics", {});
    s.report.note = r->string_or("note", "");
    r->finish();
  }
  if (s.report.agents.empty()) {
    for (const auto& a : s.arms) {
      s.report.agents.push_back(a.name);
    }
  }
  if (s.report.metrics.empty()) {
    s.report.metrics = {"error.mean", "error.median", "error.q1", "error.q3", "error.outliers"};
  }
}

}  // namespace

namespace detail {

DelaySpec read_delay_table(TableReader d, const std::string& file, const std::string& where) {
  return read_delay(std::move(d), file, where);
}

}  // namespace detail

const char* kind_name(const Scenario& sc) {
  return std::visit([](const auto& spec) { return spec.kKind; }, sc.run);
}

namespace {

// A parsed scenario document read as the scenario file `path` (errors name it, relative
// paths in it resolve against its folder).
Scenario read_scenario(toml::table doc, const std::string& path,
                       const std::vector<std::string>& overrides) {
  for (const auto& o : overrides) {
    apply_override(doc, o);
  }
  Scenario s;
  s.file = path;
  s.overrides = overrides;
  TableReader root(doc, "", path);
  std::map<std::string, double> constants;
  if (auto c = root.optional_table("constants")) {
    constants = c->constants();
    c->finish();
  }
  read_run(root.table("scenario"), s);
  read_output(root.optional_table("output"), s);
  const bool teleop = detail::read_operator_run(root, s, constants);
  ConsensusSpec consensus;
  if (!teleop) {
    consensus.leader = read_leader(root.table("leader"), constants);
  }
  auto arms = root.tables("arm");
  for (std::size_t i = 0; i < arms.size(); ++i) {
    s.arms.push_back(detail::read_arm(arms[i], i, constants));
  }
  s.network = read_network(root.table("network"), path, teleop);
  if (!teleop) {
    consensus.controller = read_controller(root.table("controller"));
    s.run = std::move(consensus);
  }
  read_cases_and_report(root, s);
  root.finish();
  detail::cross_check(s);
  return s;
}

}  // namespace

Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides) {
  return read_scenario(load_toml(path), path, overrides);
}

Scenario load_scenario_text(const std::string& text, const std::vector<std::string>& overrides,
                            const std::string& name) {
  return read_scenario(parse_toml(text, name), name, overrides);
}

const ArmSpec& arm_named(const Scenario& sc, const std::string& name) {
  const auto it = std::find_if(sc.arms.begin(), sc.arms.end(),
                               [&](const ArmSpec& a) { return a.name == name; });
  if (it == sc.arms.end()) {
    throw std::invalid_argument(sc.file + ": no [[arm]] named \"" + name + "\"");
  }
  return *it;
}

}  // namespace antsm::sil
