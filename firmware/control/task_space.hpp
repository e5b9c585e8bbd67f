// The task space of the sliding-mode laws of chapters 4-6 as the law core
// (sliding_law_core.hpp) sees it: dimension K = 3 (the end-effector position, chapters 4.3, 5
// and 6) or 7 (the full pose [p; xi] of §4.2 with the analytic Jacobian), the torque route of
// task_space_law.hpp, Phi of (3.29) at the task coordinates, and the AgentState an arm
// publishes (its acceleration estimate (5.8) from the torque acting on the arm). Chapter 7's
// six-dimensional twists are smms/pose_law.hpp's PoseSpace, with the same members.
#pragma once

#include "firmware/control/agent_state.hpp"
#include "firmware/control/mixed_feedback.hpp"
#include "firmware/control/pose_history.hpp"
#include "firmware/control/published_state.hpp"
#include "firmware/control/task_space_law.hpp"
#include "firmware/model/model_uncertainty.hpp"

#include <cstddef>

namespace antsm::control {

template <model::ArmModel A, int K>
struct TaskSpace {
  using Arm = A;
  using JointVector = typename A::JointVector;
  using Dynamics = model::DynamicsTerms<A::kDof>;
  using Jacobian = TaskJacobian<A, K>;
  static constexpr int kDim = K;
  using Vector = Vec<double, K>;
  using Published = AgentState;

  static Jacobian jacobian(const A& arm, const JointVector& q, const JointVector& qd) {
    return task_jacobian<A, K>(arm, q, qd);
  }

  template <std::size_t Capacity>
  static void record(PoseHistory<Capacity>& history, TimeNs now, const Jacobian& tj) {
    history.record(now, tj.pose, tj.pose_rate);
  }

  // The feedback signals of §4.2.1 and §5.2.1 against the recorded history (the current
  // sample included).
  template <std::size_t Capacity, int N>
  static FeedbackSignals<K> feedback(FeedbackType type, TimeNs nominal_delay,
                                     const PoseHistory<Capacity>& history, const Jacobian& tj,
                                     const FollowerInput<N>& in) {
    AgentState self;
    self.pose = tj.pose;
    self.pose_rate = tj.pose_rate;
    return mixed_feedback<K>(type, nominal_delay, self, history, in);
  }

  static double regressor(const Jacobian& tj) {
    return model::uncertainty_regressor<K>(Vector(tj.pose.template head<K>()),
                                           Vector(tj.pose_rate.template head<K>()));
  }

  static double inertia_pinv_norm(const Dynamics& dyn, const Jacobian& tj) {
    return task_inertia_pinv_norm<A, K>(dyn, tj);
  }

  // u = C_bar x_dot + g_bar + M_bar a (+ f), tau = J^T u.
  static JointCommand<A::kDof> torque(const Dynamics& dyn, const Jacobian& tj,
                                      const JointVector& qd, const Vector& a, NoWrench /*f*/) {
    return torque_for_task_acceleration<A, K>(dyn, tj, qd, a);
  }
  static JointCommand<A::kDof> torque(const Dynamics& dyn, const Jacobian& tj,
                                      const JointVector& qd, const Vector& a, const Vector& f) {
    JointCommand<A::kDof> c = torque_for_task_acceleration<A, K>(dyn, tj, qd, a);
    c.tau = c.tau + tj.j.transpose() * f;
    return c;
  }

  static Published publish(const Dynamics& dyn, const Jacobian& tj, const JointVector& qd,
                           const JointVector& tau_acting) {
    return published_state<A>(dyn, tj.pose, tj.pose_rate, tj.analytic, tj.analytic_dot, qd,
                              tau_acting);
  }
};

}  // namespace antsm::control
