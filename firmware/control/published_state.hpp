// The state an arm controller publishes to its neighbours after each control step: its pose,
// pose rate and the model-based acceleration estimate of (5.8),
//   x_ddot_hat = M_bar^+ (u - C_bar x_dot - g_bar) = J_a qdd_hat + J_a_dot q_dot,
//   qdd_hat = M_bar(q)^-1 (tau - C_bar q_dot - G_bar)    (the torque actually commanded),
// which is exact when the model is (chapter 4) and carries the error (5.9) when it is not.
#pragma once

#include "firmware/control/agent_state.hpp"
#include "firmware/math/ldlt.hpp"
#include "firmware/model/arm_model.hpp"

namespace antsm::control {

template <model::ArmModel A>
AgentState published_state(const model::DynamicsTerms<A::kDof>& d, const Vec7& pose,
                           const Vec7& pose_rate, const Mat<double, 7, A::kDof>& ja,
                           const Mat<double, 7, A::kDof>& ja_dot, const typename A::JointVector& qd,
                           const typename A::JointVector& tau) {
  AgentState s;
  s.pose = pose;
  s.pose_rate = pose_rate;
  const math::Ldlt<A::kDof> m(d.inertia);
  if (m.ok()) {
    const typename A::JointVector qdd = m.solve(tau - d.coriolis_qd - d.gravity);
    s.pose_accel = ja * qdd + ja_dot * qd;
  }
  return s;
}

}  // namespace antsm::control
