// One view of what a consensus law of chapters 4-5 did in a step, whichever law it was: the
// PD baselines report a torque and a status, the NTSM laws their surface, gain and published
// state, the adaptive law also Theta_hat and the compensatory bounds (5.7), (5.12), (5.14).
// The consensus role (consensus_role.hpp) reports this view; a run-time choice of law
// (the SIL's) returns it directly.
#pragma once

#include "firmware/control/agent_state.hpp"
#include "firmware/control/compensatory_bounds.hpp"
#include "firmware/control/joint_pd.hpp"

namespace antsm::node {

template <int N>
struct LawOutput {
  Vec<double, N> tau = Vec<double, N>::Zero();
  control::StepStatus status = control::StepStatus::kOk;
  bool has_published = false;  // false: the role publishes the model-based state (5.8)
  control::AgentState published{};
  double s_norm = 0.0;  // ||s||
  double kappa = 0.0;
  double theta_hat = 0.0;
  control::CompensatoryBounds bounds{};
  bool history_short = false;
  bool singular = false;
  bool waiting = false;
};

template <int N, typename Out>
LawOutput<N> law_output(const Out& out) {
  if constexpr (std::is_same_v<Out, LawOutput<N>>) {
    return out;
  } else {
    LawOutput<N> r;
    r.tau = out.tau;
    r.status = out.status;
    if constexpr (requires { out.published; }) {
      r.has_published = true;
      r.published = out.published;
    }
    if constexpr (requires { out.s; }) {
      r.s_norm = out.s.norm();
      r.kappa = out.kappa;
      r.history_short = out.history_short;
      r.singular = out.singular;
      r.waiting = out.waiting;
    }
    if constexpr (requires { out.theta_hat; }) {
      r.theta_hat = out.theta_hat;
      r.bounds = out.bounds;
    }
    return r;
  }
}

}  // namespace antsm::node
