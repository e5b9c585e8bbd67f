// The virtual leader (agent 0): the reference trajectory of a scenario as full-pose states.
//  - joint: q0(t) from expressions through the forward kinematics of an arm (§4.2.3: the
//    task-space reference is the FK of q0 = [0.8, 0.8 sin(f t)]); rates by the analytic
//    Jacobian, x_dot = J_a q_dot, x_ddot = J_a q_ddot + J_a_dot q_dot, with q_dot, q_ddot
//    the exact symbolic derivatives of the expressions;
//  - task: p0(t) from expressions, orientation fixed at the identity;
//  - csv: a recorded position trajectory through a C1 cubic Hermite spline with
//    finite-difference tangents (held at its ends).
#pragma once

#include "firmware/control/agent_state.hpp"
#include "sil/scenario/scenario.hpp"

#include <vector>

namespace antsm::sil {

class LeaderTrajectory {
 public:
  explicit LeaderTrajectory(LeaderSpec spec);

  control::AgentState at(double t) const;
  // Joint trajectory (kJoint only): q0, q0_dot at t, first dof() entries used.
  bool has_joints() const { return spec_.kind == LeaderKind::kJoint; }
  int dof() const { return has_joints() ? dof_of(spec_.arm) : 0; }
  void joints(double t, Vec3& q, Vec3& qd) const;

 private:
  control::AgentState from_joints(double t) const;
  control::AgentState from_task(double t) const;
  control::AgentState from_samples(double t) const;

  LeaderSpec spec_;
  std::vector<Expression> d1_;  // first derivatives of the expressions
  std::vector<Expression> d2_;  // second derivatives
  std::vector<Vec3> tangents_;  // kCsv
};

}  // namespace antsm::sil
