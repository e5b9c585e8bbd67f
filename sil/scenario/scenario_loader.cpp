#include "firmware/math/ntsm_power.hpp"
#include "firmware/model/phantom_omni.hpp"
#include "firmware/model/two_link_planar.hpp"
#include "sil/net/graph.hpp"
#include "sil/scenario/loader_parts.hpp"
#include "sil/scenario/scenario.hpp"
#include "sil/scenario/toml_reader.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>

namespace antsm::sil {

int dof_of(ArmKind k) {
  return k == ArmKind::kOmni ? 3 : 2;
}
const char* name_of(ArmKind k) {
  return k == ArmKind::kOmni ? "omni" : "two_link";
}

namespace {

using detail::expand_case_grid;
using detail::kAnyReal;
using detail::read_cases;
using detail::read_controller;
using detail::read_references;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr Range kProbability{0.0, 1.0};

ArmKind arm_kind(const std::string& s) {
  return s == "omni" ? ArmKind::kOmni : ArmKind::kTwoLink;
}

model::JointLimits<3> limits3(ArmKind k) {
  model::JointLimits<3> l;
  if (k == ArmKind::kOmni) {
    return model::PhantomOmni::limits();
  }
  const auto t = model::TwoLinkPlanar::limits();
  l.position_min << t.position_min, -kInf;
  l.position_max << t.position_max, kInf;
  l.torque_max << t.torque_max, kInf;
  l.static_friction << t.static_friction, 0.0;
  return l;
}

std::vector<TrajectorySample> read_trajectory_csv(const std::string& path, TableReader& r) {
  std::ifstream in(path);
  if (!in) {
    r.fail("file", "= \"" + path + "\": cannot open the trajectory file");
  }
  std::string line;
  std::getline(in, line);
  if (line.rfind("t_s,x,y,z", 0) != 0) {
    r.fail("file", "= \"" + path + "\": the first line must be the header t_s,x,y,z");
  }
  std::vector<TrajectorySample> out;
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) {
      continue;
    }
    std::istringstream row(line);
    TrajectorySample s{};
    char c1 = 0;
    char c2 = 0;
    char c3 = 0;
    if (!(row >> s.t_s >> c1 >> s.p(0) >> c2 >> s.p(1) >> c3 >> s.p(2)) || c1 != ',' || c2 != ',' ||
        c3 != ',') {
      throw ScenarioError(path + ":" + std::to_string(line_no) + ": expected t_s,x,y,z, found '" +
                          line + "'");
    }
    if (!out.empty() && !(s.t_s > out.back().t_s)) {
      throw ScenarioError(path + ":" + std::to_string(line_no) +
                          ": t_s = " + std::to_string(s.t_s) + " does not increase");
    }
    out.push_back(s);
  }
  if (out.size() < 4) {
    throw ScenarioError(path + ": a recorded trajectory needs at least 4 samples");
  }
  return out;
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
    l.arm = arm_kind(r.choice("arm", {"omni", "two_link"}));
    l.joint = r.expressions("q", static_cast<std::size_t>(dof_of(l.arm)), constants);
  } else if (kind == "task") {
    l.kind = LeaderKind::kTask;
    l.position = r.expressions("position", 3, constants);
  } else {
    l.kind = LeaderKind::kCsv;
    l.source = resolve(r.file(), r.string("file"));
    l.samples = read_trajectory_csv(l.source, r);
  }
  r.finish();
  return l;
}

void read_arm_dynamics(TableReader& r, ArmSpec& a) {
  if (auto u = r.optional_table("uncertainty")) {
    const Range f{0.0, 0.95, "fraction of the true value"};
    a.f_inertia = u->number_or("inertia", 0.0, f);
    a.f_coriolis = u->number_or("coriolis", 0.0, f);
    a.f_gravity = u->number_or("gravity", 0.0, f);
    u->finish();
  }
  a.true_scale = *model::true_scale_from_fractions(a.f_inertia, a.f_coriolis, a.f_gravity);
  if (auto f = r.optional_table("friction")) {
    const std::string m = f->choice("mapping", {"none", "joint", "thesis"});
    a.friction_mapping = m == "none"    ? FrictionMapping::kNone
                         : m == "joint" ? FrictionMapping::kJointSpace
                                        : FrictionMapping::kThesis;
    const auto g = f->numbers_or("gamma", {3, 6, 1, 2, 4, 1}, 6, Range{0.0, 1e4});
    a.friction = {g[0], g[1], g[2], g[3], g[4], g[5]};
    f->finish();
  }
  const auto n = static_cast<std::size_t>(dof_of(a.model));
  if (auto s = r.optional_table("stiction")) {
    std::vector<double> table_3_4(n, 0.0);
    if (a.model == ArmKind::kOmni) {
      const auto l = model::PhantomOmni::limits();
      table_3_4 = {l.static_friction(0), l.static_friction(1), l.static_friction(2)};
    }
    const auto tau_s = s->numbers_or("static_nm", table_3_4, n, Range{0.0, 10.0, "N m"});
    StictionJoint j;
    j.coulomb_ratio = s->number_or("coulomb_ratio", j.coulomb_ratio, Range{0.0, 1.0});
    j.stribeck_velocity =
        s->number_or("stribeck_velocity", j.stribeck_velocity, Range{1e-5, 10.0, "rad/s"});
    j.breakaway_deflection =
        s->number_or("breakaway_deflection", j.breakaway_deflection, Range{1e-6, 0.1, "rad"});
    j.damping_ratio = s->number_or("damping_ratio", j.damping_ratio, Range{0.0, 10.0});
    s->finish();
    for (std::size_t k = 0; k < n; ++k) {
      StictionJoint jk = j;
      jk.tau_static = tau_s[k];
      a.stiction.push_back(jk);
    }
  }
  if (auto h = r.optional_table("hard_stops")) {
    a.hard_stops.enabled = h->boolean_or("enabled", true);
    a.hard_stops.stiffness =
        h->number_or("stiffness", a.hard_stops.stiffness, Range{0.0, 1e6, "N m/rad"});
    a.hard_stops.damping =
        h->number_or("damping", a.hard_stops.damping, Range{0.0, 1e4, "N m s/rad"});
    h->finish();
  }
}

void read_disturbance(TableReader& r, ArmSpec& a) {
  const auto n = static_cast<std::size_t>(dof_of(a.model));
  if (auto d = r.optional_table("disturbance")) {
    const std::string k = d->choice("kind", {"none", "sinusoid", "random"});
    a.disturbance = k == "none"       ? DisturbanceKind::kNone
                    : k == "sinusoid" ? DisturbanceKind::kSinusoid
                                      : DisturbanceKind::kRandom;
    if (a.disturbance != DisturbanceKind::kNone) {
      a.disturbance_amplitude = d->numbers("amplitude_nm", n, Range{0.0, 100.0, "N m"});
    }
    if (a.disturbance == DisturbanceKind::kSinusoid) {
      a.disturbance_frequency_hz = d->number("frequency_hz", Range{0.0, 500.0, "Hz"});
      a.disturbance_phase = d->numbers_or("phase_rad", std::vector<double>(n, 0.0), n, kAnyReal);
    }
    if (a.disturbance == DisturbanceKind::kRandom) {
      a.disturbance_bandwidth_hz = d->number_or("bandwidth_hz", 1.0, Range{1e-3, 500.0, "Hz"});
    }
    a.disturbance_from_s = d->number_or("from_s", 0.0, Range{0.0, 1e6, "s"});
    a.disturbance_to_s = d->number_or("to_s", 1e300, Range{0.0, 1e300, "s"});
    if (a.disturbance_to_s <= a.disturbance_from_s) {
      d->fail("to_s", "= " + std::to_string(a.disturbance_to_s) +
                          " must be after from_s = " + std::to_string(a.disturbance_from_s));
    }
    d->finish();
  }
}

void read_sensor(TableReader& r, ArmSpec& a) {
  const auto n = static_cast<std::size_t>(dof_of(a.model));
  if (auto s = r.optional_table("sensor")) {
    a.encoder_counts_per_rev = s->number_or("counts_per_rev", 0.0, Range{0.0, 1e9});
    if (s->has("noise_variance_rad2")) {  // the thesis gives variances (§4.3.5)
      if (s->has("noise_std_rad")) {
        s->fail("noise_variance_rad2", "and noise_std_rad are both given; expected one of them");
      }
      s->known({"noise_std_rad"});
      a.noise_std.clear();
      for (double v : s->numbers("noise_variance_rad2", n, Range{0.0, 1.0, "rad^2"})) {
        a.noise_std.push_back(std::sqrt(v));
      }
    } else {
      s->known({"noise_variance_rad2"});
      a.noise_std =
          s->numbers_or("noise_std_rad", std::vector<double>(n, 0.0), n, Range{0.0, 1.0, "rad"});
    }
    if (auto b = s->optional_table("noise_burst")) {
      a.noise_burst_factor = b->number("factor", Range{0.0, 1e3});
      a.noise_burst_from_s = b->number("from_s", Range{0.0, 1e6, "s"});
      a.noise_burst_to_s = b->number("to_s", Range{0.0, 1e6, "s"});
      if (a.noise_burst_to_s <= a.noise_burst_from_s) {
        b->fail("to_s", "= " + std::to_string(a.noise_burst_to_s) +
                            " must be after from_s = " + std::to_string(a.noise_burst_from_s));
      }
      b->finish();
    }
    a.differentiate_velocity =
        s->choice_or("velocity", "measured", {"measured", "differentiated"}) == "differentiated";
    a.velocity_filter_tau_s = s->number_or("filter_tau_s", 0.09, Range{1e-4, 10.0, "s"});
    s->finish();
  }
  if (a.noise_std.empty()) {
    a.noise_std.assign(n, 0.0);
  }
}

void read_arm_io(TableReader& r, ArmSpec& a, const std::map<std::string, double>& constants) {
  const auto n = static_cast<std::size_t>(dof_of(a.model));
  read_disturbance(r, a);
  read_sensor(r, a);
  if (auto p = r.optional_table("process_noise")) {
    a.position_diffusion =
        p->numbers("position_intensity_rad2_per_s", n, Range{0.0, 100.0, "rad^2/s"});
    p->finish();
  }
  if (auto e = r.optional_table("environment")) {
    a.environment.enabled = true;
    const auto diag = [&](const char* key, const char* unit) {
      const auto v = e->numbers_or(key, {0.0, 0.0, 0.0}, 3, Range{0.0, 1e7, unit});
      return Mat3(Vec3(v[0], v[1], v[2]).asDiagonal());
    };
    a.environment.damping = diag("damping", "N s/m");
    a.environment.stiffness = diag("stiffness", "N/m");
    const auto c = e->numbers_or("constant", {0.0, 0.0, 0.0}, 3, Range{-1e3, 1e3, "N"});
    a.environment.constant = Vec3(c[0], c[1], c[2]);
    a.environment.half_space = e->boolean_or("half_space", false);
    if (a.environment.half_space) {
      const auto nrm = e->numbers("normal", 3, Range{-1.0, 1.0});
      a.environment.normal = Vec3(nrm[0], nrm[1], nrm[2]);
      if (a.environment.normal.norm() < 1e-9) {
        e->fail("normal", "is zero; expected a direction");
      }
      a.environment.normal.normalize();
      a.environment.offset = e->number("offset", Range{-10.0, 10.0, "m"});
    }
    e->finish();
  }
  if (r.has("human_force")) {
    a.human_force = r.expressions("human_force", 3, constants);
  } else {
    r.known({"human_force"});
  }
}

ArmSpec read_arm(TableReader r, std::size_t index, const std::map<std::string, double>& constants) {
  ArmSpec a;
  a.name = r.string_or("name", "F" + std::to_string(index + 1));
  a.model = arm_kind(r.choice("model", {"omni", "two_link"}));
  const auto n = static_cast<std::size_t>(dof_of(a.model));
  a.q0 = r.numbers("q0", n, Range{-10.0, 10.0, "rad"});
  a.qd0 = r.numbers_or("qd0", std::vector<double>(n, 0.0), n, Range{-100.0, 100.0, "rad/s"});
  const auto lim = limits3(a.model);
  for (std::size_t k = 0; k < n; ++k) {
    const auto kk = static_cast<int>(k);
    if (a.q0[k] < lim.position_min(kk) || a.q0[k] > lim.position_max(kk)) {
      std::ostringstream s;
      s << "[" << k + 1 << "] = " << a.q0[k] << " is outside the joint range ["
        << lim.position_min(kk) << ", " << lim.position_max(kk) << "] rad of Table 3.4";
      r.fail("q0", s.str());
    }
  }
  read_arm_dynamics(r, a);
  read_arm_io(r, a, constants);
  detail::read_drive(r, a, limits3(a.model));
  r.finish();
  return a;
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
      d.fail("file", std::string(": ") + e.what());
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
  r.finish();
  return net;
}

// The §4.3 vectors against every arm's number of joints n (2n states).
template <typename Fail>
void check_estimation(const Scenario& s, const Fail& fail) {
  const ControllerSpec& c = s.controller;
  for (const auto& a : s.arms) {
    const auto n = static_cast<std::size_t>(dof_of(a.model));
    const auto check = [&](const std::vector<double>& v, const char* key, std::size_t want) {
      if (v.size() != want) {
        fail(std::string("controller.") + key + " has " + std::to_string(v.size()) +
             " values; expected " + std::to_string(want) + " for arm " + a.name + " (a " +
             name_of(a.model) + (want == n ? ", one per joint)" : ", one per state [q; q_dot])"));
      }
    };
    if (c.estimator.enabled) {
      check(c.estimator.measurement_variance, "estimator.measurement_variance_rad2", n);
      check(c.estimator.process_intensity, "estimator.process_intensity", 2 * n);
      check(c.estimator.initial_variance, "estimator.initial_variance", 2 * n);
    }
    if (!c.energy.damping.empty()) {
      check(c.energy.damping, "energy_index.damping", n);
    }
  }
  for (const auto& name : c.selection.agents) {
    const bool known =
        std::any_of(s.arms.begin(), s.arms.end(), [&](const ArmSpec& a) { return a.name == name; });
    if (!known) {
      fail("controller.selection.agents names \"" + name + "\", which is not an [[arm]]");
    }
  }
  if (c.selection.enabled && c.energy.damping.empty()) {
    fail("controller.selection needs [controller.energy_index] (the indexes it selects on)");
  }
}

// The checks common to consensus and teleoperation runs.
template <typename Fail>
void check_timing(const Scenario& s, const Fail& fail) {
  const double ratio = s.control_period_s / s.physics_step_s;
  if (std::fabs(ratio - std::round(ratio)) > 1e-9 || ratio < 1.0) {
    fail("scenario.control_period_s = " + std::to_string(s.control_period_s) +
         " must be a whole multiple of scenario.physics_step_s = " +
         std::to_string(s.physics_step_s));
  }
  const double pk = s.network.packet_period_s / s.control_period_s;
  if (std::fabs(pk - std::round(pk)) > 1e-9 || pk < 1.0) {
    fail("network.packet_period_s = " + std::to_string(s.network.packet_period_s) +
         " must be a whole multiple of scenario.control_period_s");
  }
  if (s.metrics_to_s <= s.metrics_from_s) {
    fail("output.metrics_from_s = " + std::to_string(s.metrics_from_s) +
         " must be before output.metrics_to_s = " + std::to_string(s.metrics_to_s));
  }
}

void cross_check(Scenario& s) {
  const auto fail = [&](const std::string& what) { throw ScenarioError(s.file + ": " + what); };
  check_timing(s, fail);
  if (s.teleop || s.smms) {
    const std::string e = s.teleop ? detail::check_teleop(s) : detail::check_smms(s);
    if (!e.empty()) {
      fail(e);
    }
    return;
  }
  if (s.arms.size() != s.network.leader_weights.size()) {
    fail("the scenario has " + std::to_string(s.arms.size()) + " [[arm]] tables but " +
         "network.leader_weights has " + std::to_string(s.network.leader_weights.size()) +
         " entries; expected one per follower arm");
  }
  const bool pd = s.controller.kind == ControllerKind::kJointPd ||
                  s.controller.kind == ControllerKind::kConsensusPd;
  const std::size_t n = s.controller.kind == ControllerKind::kJointPd
                            ? static_cast<std::size_t>(dof_of(s.arms.front().model))
                            : 3U;
  for (const auto* gains : {&s.controller.kp, &s.controller.kd}) {
    if (!pd) {
      break;
    }
    if (gains->size() != n) {
      fail(std::string("controller.") + (gains == &s.controller.kp ? "kp" : "kd") + " has " +
           std::to_string(gains->size()) + " values; expected " + std::to_string(n) +
           (n == 3 ? " (x, y, z)" : " (one per joint)"));
    }
  }
  if (s.controller.kind == ControllerKind::kJointPd) {
    if (s.leader.kind != LeaderKind::kJoint) {
      fail(
          "controller.kind = \"joint_pd\" tracks the leader's joint trajectory: it needs "
          "leader.kind = \"joint\"");
    }
    for (const auto& a : s.arms) {
      if (a.model != s.leader.arm) {
        fail("controller.kind = \"joint_pd\" needs every arm to be a " +
             std::string(name_of(s.leader.arm)) + " like the leader (arm " + a.name + " is a " +
             name_of(a.model) + ")");
      }
    }
  }
  try {
    const Graph g(s.network.adjacency, s.network.leader_weights, "network");
  } catch (const GraphError& e) {
    fail(e.what());
  }
  check_estimation(s, fail);
  const std::string wiring_error = detail::check_wiring(s);
  if (!wiring_error.empty()) {
    fail(wiring_error);
  }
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
  s.metrics_from_s = r->number_or("metrics_from_s", 0.0, Range{0.0, s.duration_s, "s"});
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

Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides) {
  toml::table doc = load_toml(path);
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
  if (!teleop) {
    s.leader = read_leader(root.table("leader"), constants);
  }
  auto arms = root.tables("arm");
  for (std::size_t i = 0; i < arms.size(); ++i) {
    s.arms.push_back(read_arm(arms[i], i, constants));
  }
  s.network = read_network(root.table("network"), path, teleop);
  if (!teleop) {
    s.controller = read_controller(root.table("controller"));
  }
  read_cases_and_report(root, s);
  root.finish();
  cross_check(s);
  return s;
}

}  // namespace antsm::sil
