// The checks of a loaded scenario that no single key shows: timing against the control period,
// each kind's own consistency (the consensus graph and gains, [teleop] and [smms] against
// their arms) and what the CAN nodes can run. Errors name the key, the value and what was
// expected.
#include "sil/net/graph.hpp"
#include "sil/scenario/loader_parts.hpp"
#include "sil/scenario/scenario.hpp"
#include "sil/scenario/toml_reader.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <variant>

namespace antsm::sil::detail {

namespace {

// The §4.3 vectors against every arm's number of joints n (2n states).
template <typename Fail>
void check_estimation(const Scenario& s, const ControllerSpec& c, const Fail& fail) {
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

// The consensus run's own checks: the graph, the gains, the joint leader of a joint PD, §4.3.
template <typename Fail>
void check_kind(const Scenario& s, const ConsensusSpec& spec, const Fail& fail) {
  const ControllerSpec& c = spec.controller;
  if (s.arms.size() != s.network.leader_weights.size()) {
    fail("the scenario has " + std::to_string(s.arms.size()) + " [[arm]] tables but " +
         "network.leader_weights has " + std::to_string(s.network.leader_weights.size()) +
         " entries; expected one per follower arm");
  }
  const bool pd = c.kind == ControllerKind::kJointPd || c.kind == ControllerKind::kConsensusPd;
  const std::size_t n = c.kind == ControllerKind::kJointPd
                            ? static_cast<std::size_t>(dof_of(s.arms.front().model))
                            : 3U;
  for (const auto* gains : {&c.kp, &c.kd}) {
    if (!pd) {
      break;
    }
    if (gains->size() != n) {
      fail(std::string("controller.") + (gains == &c.kp ? "kp" : "kd") + " has " +
           std::to_string(gains->size()) + " values; expected " + std::to_string(n) +
           (n == 3 ? " (x, y, z)" : " (one per joint)"));
    }
  }
  if (c.kind == ControllerKind::kJointPd) {
    if (spec.leader.kind != LeaderKind::kJoint) {
      fail(
          "controller.kind = \"joint_pd\" tracks the leader's joint trajectory: it needs "
          "leader.kind = \"joint\"");
    }
    for (const auto& a : s.arms) {
      if (a.model != spec.leader.arm) {
        fail("controller.kind = \"joint_pd\" needs every arm to be a " +
             std::string(name_of(spec.leader.arm)) + " like the leader (arm " + a.name + " is a " +
             name_of(a.model) + ")");
      }
    }
  }
  try {
    const Graph g(s.network.adjacency, s.network.leader_weights, "network");
  } catch (const GraphError& e) {
    fail(e.what());
  }
  check_estimation(s, c, fail);
}

template <typename Fail>
void check_kind(const Scenario& s, const TeleopSpec& /*spec*/, const Fail& fail) {
  if (const std::string e = check_teleop(s); !e.empty()) {
    fail(e);
  }
}

template <typename Fail>
void check_kind(const Scenario& s, const SmmsSpec& /*spec*/, const Fail& fail) {
  if (const std::string e = check_smms(s); !e.empty()) {
    fail(e);
  }
}

}  // namespace

void cross_check(Scenario& s) {
  const auto fail = [&](const std::string& what) { throw ScenarioError(s.file + ": " + what); };
  check_timing(s, fail);
  std::visit([&](const auto& spec) { check_kind(s, spec, fail); }, s.run);
  const std::string wiring_error = check_wiring(s);
  if (!wiring_error.empty()) {
    fail(wiring_error);
  }
}

}  // namespace antsm::sil::detail
