// [smms]: the single-master-multiple-slave system of chapter 7 (scenario.hpp, SmmsSpec) and its
// consistency with the [[arm]] tables.
#include "sil/scenario/loader_parts.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

namespace antsm::sil::detail {

namespace {

// Coefficients of Lemma 7.1 for [leader, follower]: each in [lo, 1], the two summing to 1.
std::vector<double> coefficients(TableReader& r, std::string_view key, double lo) {
  auto c = r.numbers_or(key, {0.5, 0.5}, 2, Range{lo, 1.0});
  const double sum = std::accumulate(c.begin(), c.end(), 0.0);
  if (std::fabs(sum - 1.0) > 1e-9) {
    r.fail(key, "sums to " + std::to_string(sum) +
                    "; expected the leader's and the follower's coefficients to sum to 1 "
                    "(Lemma 7.1)");
  }
  return c;
}

void read_object_and_grasp(TableReader& r, SmmsSpec& s) {
  if (auto o = r.optional_table("object")) {
    s.object_mass_kg = o->number_or("mass_kg", s.object_mass_kg, Range{1e-6, 1e3, "kg"});
    s.object_inertia =
        read_vec3(*o, "inertia", s.object_inertia, Range{0.0, 1e3, "kg m^2 (diagonal of I_O)"});
    s.gravity = o->number_or("gravity", s.gravity, Range{0.0, 100.0, "m/s^2"});
    s.object_torque = o->boolean_or("torque", false);
    o->finish();
  }
  if (auto g = r.optional_table("grasp")) {
    s.leader_offset = read_vec3(*g, "leader_offset", s.leader_offset, Range{-1.0, 1.0, "m"});
    s.follower_offset = read_vec3(*g, "follower_offset", s.follower_offset, Range{-1.0, 1.0, "m"});
    s.placement_joints =
        read_vec3(*g, "placement_joints", s.placement_joints, Range{-10.0, 10.0, "rad"});
    g->finish();
  }
  if (auto a = r.optional_table("allocation")) {
    s.zeta = coefficients(*a, "zeta", 1e-6);
    s.lambda = coefficients(*a, "lambda", 0.0);
    a->finish();
  }
  if (auto c = r.optional_table("contact")) {
    s.contact_force_stiffness =
        c->number_or("force_stiffness", s.contact_force_stiffness, Range{0.0, 1e9, "N/m"});
    s.contact_torque_stiffness =
        c->number_or("torque_stiffness", s.contact_torque_stiffness, Range{0.0, 1e9, "N m/rad"});
    c->finish();
  }
}

void read_master_side(TableReader& r, SmmsSpec& s, const std::map<std::string, double>& constants) {
  s.desired_joints = r.expressions("desired_joints", 3, constants);
  if (auto m = r.optional_table("impedance")) {
    s.rate_gain = read_vec3(*m, "rate_gain", s.rate_gain, Range{1e-6, 1e6, "1/s (M_r)"});
    s.admittance = read_vec3(*m, "admittance", s.admittance, Range{0.0, 1e6, "rad/(N m s) (C_r)"});
    m->finish();
  }
  if (auto e = r.optional_table("estimator")) {
    s.h0 = e->number_or("h0", s.h0, Range{1e-9, 1e9});
    s.forgetting_rate = e->number_or("forgetting_rate", 0.0, Range{0.0, 1e3, "1/s"});
    e->finish();
  }
  s.acceleration_filter_s =
      r.number_or("acceleration_filter_s", s.acceleration_filter_s, Range{1e-4, 10.0, "s"});
}

}  // namespace

SmmsSpec read_smms(TableReader r, const std::map<std::string, double>& constants) {
  SmmsSpec s;
  s.master = r.string("master");
  s.leader = r.string("leader");
  s.follower = r.string("follower");
  read_sliding_gains(r, s);
  s.delay_rate_bound = r.number_or("delay_rate_bound", 1.0, Range{0.0, 100.0});
  s.teleop_delay_s = r.number_or("teleop_delay_s", s.teleop_delay_s, Range{0.0, 1.0, "s"});
  s.cooperation_delay_s =
      r.number_or("cooperation_delay_s", s.cooperation_delay_s, Range{0.0, 1.0, "s"});
  s.cooperation_delay =
      read_delay_table(r.table("cooperation_delay"), r.file(), "smms.cooperation_delay");
  s.slave_torque_limit_nm =
      r.number_or("slave_torque_limit_nm", 0.0, Range{0.0, 100.0, "N m (0: Table 3.4)"});
  read_master_side(r, s, constants);
  read_object_and_grasp(r, s);
  r.finish();
  return s;
}

bool read_operator_run(TableReader& root, Scenario& s,
                       const std::map<std::string, double>& constants) {
  const bool teleop = root.has("teleop");
  if (!teleop && !root.has("smms")) {
    root.known({"teleop", "smms"});
    return false;
  }
  // Chapters 6 and 7: the master, moved by the operator, is the slaves' reference.
  const char* kind = teleop ? "teleop" : "smms";
  for (const char* key : {"leader", "controller", teleop ? "smms" : "teleop"}) {
    if (root.has(key)) {
      root.fail(key, std::string("is given with [") + kind +
                         "]; expected only one of them (a run with an operator has no virtual "
                         "leader, and its laws are set in [" +
                         kind + "])");
    }
  }
  root.known({"leader", "controller", "teleop", "smms"});
  if (teleop) {
    s.run = read_teleop(root.table("teleop"));
  } else {
    s.run = read_smms(root.table("smms"), constants);
  }
  return true;
}

std::string check_smms(const Scenario& sc) {
  const auto& s = spec_of<SmmsSpec>(sc);
  if (sc.arms.size() != 3) {
    return "[smms] needs exactly three [[arm]] tables (the master, the leader and the follower); "
           "the file has " +
           std::to_string(sc.arms.size());
  }
  const auto find = [&](const std::string& name) {
    return std::find_if(sc.arms.begin(), sc.arms.end(),
                        [&](const ArmSpec& a) { return a.name == name; });
  };
  const auto m = find(s.master);
  const auto l = find(s.leader);
  const auto f = find(s.follower);
  if (m == sc.arms.end() || l == sc.arms.end() || f == sc.arms.end() || s.master == s.leader ||
      s.master == s.follower || s.leader == s.follower) {
    return "smms.master = \"" + s.master + "\", smms.leader = \"" + s.leader +
           "\" and smms.follower = \"" + s.follower +
           "\" must name the three different [[arm]] tables";
  }
  for (const auto& a : sc.arms) {
    if (a.model != ArmKind::kOmni) {
      return "arm " + a.name + " is a " + name_of(a.model) +
             "; the chapter-7 laws are full-pose laws of a Phantom Omni: expected model = "
             "\"omni\"";
    }
    if (a.environment.enabled) {
      return "arm " + a.name +
             " has an environment; in an [smms] run the slaves' load is the object (expected "
             "no environment)";
    }
  }
  if (m->human_force.size() != 3) {
    return "the master arm " + s.master +
           " has no human_force; expected three expressions of t (N), the operator's force";
  }
  if (!l->human_force.empty() || !f->human_force.empty()) {
    return "a slave arm has a human_force; expected none (the operator holds the master)";
  }
  if (!sc.network.adjacency.empty() || !sc.network.leader_weights.empty()) {
    return "network.adjacency and network.leader_weights describe a consensus graph; an [smms] "
           "run has the fixed master-leader-follower chain: expected neither";
  }
  return "";
}

}  // namespace antsm::sil::detail
