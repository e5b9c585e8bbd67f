// From a desired task-space acceleration to joint torques. The thesis's laws give
//   u = M_x a + C_x x_dot + g_x,   tau = J^T u   ((3.15), Property 3.8),
// with J the K x m task Jacobian (J_p, or the analytic J_a of the quaternion pose). Because
// J+ J = I for a full-column-rank J, this is exactly
//   tau = M(q) J+ (a - J_dot q_dot) + C(q, q_dot) q_dot + G(q),
// which needs no K x K task-space matrices (tested against the Property 3.8 route). Near a
// singularity J+ is the damped inverse of pseudo_inverse.hpp and the result says so.
#pragma once

#include "firmware/math/ldlt.hpp"
#include "firmware/math/pseudo_inverse.hpp"
#include "firmware/model/analytic_jacobian.hpp"
#include "firmware/model/arm_model.hpp"

namespace antsm::control {

inline constexpr double kJacobianSigmaFloor = 1e-3;

// The task Jacobian of dimension K (3: J_p, 7: [J_p; 1/2 H^T J_o]) and its derivative.
template <model::ArmModel A, int K>
struct TaskJacobian {
  Mat<double, K, A::kDof> j;
  Mat<double, K, A::kDof> j_dot;
  Vec7 pose;                         // [p; xi]
  Vec7 pose_rate;                    // [p_dot; xi_dot] (always the full pose, for publishing)
  Mat<double, 7, A::kDof> analytic;  // J_a
  Mat<double, 7, A::kDof> analytic_dot;
};

template <model::ArmModel A, int K>
TaskJacobian<A, K> task_jacobian(const A& arm, const typename A::JointVector& q,
                                 const typename A::JointVector& qd) {
  static_assert(K == 3 || K == 7, "task space is translational (3) or the full pose (7)");
  constexpr int kDof = A::kDof;
  TaskJacobian<A, K> t;
  const model::Pose x = arm.forward_kinematics(q);
  const Mat<double, 6, kDof> jg = arm.geometric_jacobian(q);
  const Mat<double, 6, kDof> jg_dot = arm.geometric_jacobian_derivative(q, qd);
  t.analytic = model::analytic_jacobian<kDof>(jg, x.xi);
  t.pose = x.stacked();
  t.pose_rate = t.analytic * qd;
  t.analytic_dot = model::analytic_jacobian_derivative<kDof>(jg, jg_dot, x.xi,
                                                             Quatd(t.pose_rate.template tail<4>()));
  t.j = t.analytic.template topRows<K>();
  t.j_dot = t.analytic_dot.template topRows<K>();
  return t;
}

// The force term of u for a law that has none (chapters 4 and 5).
struct NoWrench {};

template <int N>
struct JointCommand {
  Vec<double, N> tau = Vec<double, N>::Zero();
  bool singular = false;
};

// For any task Jacobian j (Rows x N) with derivative j_dot: the task spaces of this file and
// chapter 7's twists (smms/pose_law.hpp).
template <int Rows, int N>
JointCommand<N> joint_torque(const model::DynamicsTerms<N>& d, const Mat<double, Rows, N>& j,
                             const Mat<double, Rows, N>& j_dot, const Vec<double, N>& qd,
                             const Vec<double, Rows>& a) {
  const auto pinv = math::pseudo_inverse<Rows, N>(j, kJacobianSigmaFloor);
  JointCommand<N> c;
  c.singular = pinv.singular || !pinv.valid;
  c.tau = d.inertia * (pinv.inverse * (a - j_dot * qd)) + d.coriolis_qd + d.gravity;
  return c;
}

template <model::ArmModel A, int K>
JointCommand<A::kDof> torque_for_task_acceleration(const model::DynamicsTerms<A::kDof>& d,
                                                   const TaskJacobian<A, K>& t,
                                                   const typename A::JointVector& qd,
                                                   const Vec<double, K>& a) {
  return joint_torque<K, A::kDof>(d, t.j, t.j_dot, qd, a);
}

// M^M+ of (4.39), (5.12), (6.12) and (7.11): ||M_x^+||_1 = ||J M^-1 J^T||_1 (the induced
// 1-norm, largest absolute column sum), with M_x^+ = J M^-1 J^T the pseudo-inverse of the task
// inertia, for any task Jacobian J (Rows x N). Returns 0 if M is not positive definite.
template <int Rows, int N>
double inertia_pinv_norm(const model::DynamicsTerms<N>& dyn, const Mat<double, Rows, N>& j) {
  const math::Ldlt<N> m(dyn.inertia);
  if (!m.ok()) {
    return 0.0;
  }
  Mat<double, N, Rows> minv_jt;
  for (int c = 0; c < Rows; ++c) {
    minv_jt.col(c) = m.solve(j.row(c).transpose());
  }
  const Mat<double, Rows, Rows> mp = j * minv_jt;
  return mp.cwiseAbs().colwise().sum().maxCoeff();
}

template <model::ArmModel A, int K>
double task_inertia_pinv_norm(const model::DynamicsTerms<A::kDof>& dyn,
                              const TaskJacobian<A, K>& tj) {
  return inertia_pinv_norm<K, A::kDof>(dyn, tj.j);
}

}  // namespace antsm::control
