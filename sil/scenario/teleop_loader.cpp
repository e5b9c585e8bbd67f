// [teleop]: the bilateral teleoperation of chapter 6 (scenario.hpp, TeleopSpec) and its
// consistency with the [[arm]] tables.
#include "sil/scenario/loader_parts.hpp"

#include <algorithm>
#include <string>

namespace antsm::sil {

const char* name_of(TeleopScheme s) {
  switch (s) {
    case TeleopScheme::kAntsm:
      return "antsm";
    case TeleopScheme::kNtsm:
      return "ntsm";
    case TeleopScheme::kPLike:
      return "p_like";
  }
  return "?";
}

namespace detail {

namespace {

void read_impedance(TableReader& r, TeleopSpec& t) {
  if (auto m = r.optional_table("impedance")) {
    t.inertia = read_vec3(*m, "inertia", t.inertia, Range{1e-6, 1e6, "kg"});
    t.damping = read_vec3(*m, "damping", t.damping, Range{0.0, 1e6, "N s/m"});
    t.stiffness = read_vec3(*m, "stiffness", t.stiffness, Range{0.0, 1e6, "N/m"});
    t.balance_initial_force = m->boolean_or("balance_initial_force", false);
    if (t.balance_initial_force && m->has("bias")) {
      m->fail("bias",
              "is given with balance_initial_force = true, which sets g_r = k_sc1 f_h(0); "
              "expected one of them");
    }
    t.bias = read_vec3(*m, "bias", t.bias, Range{-1e3, 1e3, "N"});
    t.human_scale = m->number_or("human_scale", 1.0, Range{0.0, 1e3});
    t.environment_scale = m->number_or("environment_scale", 1.0, Range{0.0, 1e3});
    m->finish();
  }
}

void read_estimator(TableReader& r, TeleopSpec& t) {
  if (auto e = r.optional_table("estimator")) {
    t.h0 = e->number_or("h0", t.h0, Range{1e-9, 1e9});
    t.forgetting_rate = e->number_or("forgetting_rate", 0.0, Range{0.0, 1e3, "1/s"});
    e->finish();
  }
}

void read_p_like(TableReader& r, TeleopSpec& t) {
  if (auto p = r.optional_table("p_like")) {
    t.kp = read_vec3(*p, "kp", t.kp, Range{0.0, 1e3, "N m/rad"});
    t.kd = read_vec3(*p, "kd", t.kd, Range{0.0, 1e3, "N m s/rad"});
    t.gravity_compensation = p->boolean_or("gravity_compensation", true);
    p->finish();
  } else if (t.scheme == TeleopScheme::kPLike) {
    r.fail("p_like", "is missing; scheme = \"p_like\" needs its gains kp and kd (per joint)");
  }
}

}  // namespace

TeleopSpec read_teleop(TableReader r) {
  TeleopSpec t;
  const std::string scheme = r.choice_or("scheme", "antsm", {"antsm", "ntsm", "p_like"});
  t.scheme = scheme == "antsm"  ? TeleopScheme::kAntsm
             : scheme == "ntsm" ? TeleopScheme::kNtsm
                                : TeleopScheme::kPLike;
  t.master = r.string("master");
  t.slave = r.string("slave");
  read_sliding_gains(r, t);
  const std::string fb =
      r.choice_or("feedback", "mixed_inexact", {"mixed_inexact", "without_self_delay"});
  t.slave_feedback = fb == "mixed_inexact" ? control::FeedbackType::kMixedInexact
                                           : control::FeedbackType::kNoSelfDelay;
  t.nominal_delay_s = r.number_or("nominal_delay_s", t.nominal_delay_s, Range{0.0, 10.0, "s"});
  t.delay_rate_bound = r.number_or("delay_rate_bound", 1.0, Range{0.0, 100.0});
  t.velocity_bound = r.number_or("velocity_bound", t.velocity_bound, Range{1e-6, 100.0, "m/s"});
  t.disturbance_bound = r.number_or("disturbance_bound", 0.0, Range{0.0, 1e6, "m/s^2"});
  t.acceleration_filter_s =
      r.number_or("acceleration_filter_s", t.acceleration_filter_s, Range{0.0, 10.0, "s"});
  read_impedance(r, t);
  read_estimator(r, t);
  read_p_like(r, t);
  r.finish();
  return t;
}

std::string check_teleop(const Scenario& s) {
  const auto& t = spec_of<TeleopSpec>(s);
  if (s.arms.size() != 2) {
    return "[teleop] needs exactly two [[arm]] tables (the master and the slave); the file has " +
           std::to_string(s.arms.size());
  }
  const auto find = [&](const std::string& name) {
    return std::find_if(s.arms.begin(), s.arms.end(),
                        [&](const ArmSpec& a) { return a.name == name; });
  };
  const auto m = find(t.master);
  const auto sl = find(t.slave);
  if (m == s.arms.end() || sl == s.arms.end() || t.master == t.slave) {
    return "teleop.master = \"" + t.master + "\" and teleop.slave = \"" + t.slave +
           "\" must name the two different [[arm]] tables (\"" + s.arms[0].name + "\", \"" +
           s.arms[1].name + "\")";
  }
  for (const auto& a : s.arms) {
    if (a.model != ArmKind::kOmni) {
      return "arm " + a.name + " is a " + name_of(a.model) +
             "; the chapter-6 laws are task-space position laws of a 3-joint arm: expected "
             "model = \"omni\"";
    }
  }
  if (m->human_force.size() != 3) {
    return "the master arm " + t.master +
           " has no human_force; expected three expressions of t (N), the operator's force";
  }
  if (!sl->human_force.empty()) {
    return "the slave arm " + t.slave +
           " has a human_force; expected none (the operator holds the master)";
  }
  if (!s.network.adjacency.empty() || !s.network.leader_weights.empty()) {
    return "network.adjacency and network.leader_weights describe a consensus graph; a [teleop] "
           "run has the fixed master-slave pair: expected neither";
  }
  return "";
}

}  // namespace detail
}  // namespace antsm::sil
