// What the chapter-7 full-pose laws share, in the six-dimensional task space of twists
// x_dot = [p_dot; w] = J q_dot with J the geometric Jacobian (6 x m; 6 x 3 for the Omni):
//   sliding surfaces (7.11), (7.29), (7.34):  s = e + beta e_dot^alpha
//   the NTSM term:                           -e_dot^(2-alpha) / (alpha beta)
//   the adaptive laws (7.12), (7.31), (7.36): Theta_hat_dot = alpha beta W
//       ||s^T diag(e_dot^(alpha-1))||_1 M_bar^M+ Phi (printed for Theta_tilde = Theta -
//       Theta_hat, so the estimate grows; see teleop/sliding_law.hpp), Phi of (3.29) at the pose
//       coordinates X = [p; eta eps] of (7.4) and the twist;
//   the torque: u = C_bar x_dot + g_bar + M_bar a + h, tau = J^T u, evaluated as
//       tau = M J+ (a - J_dot q_dot) + C q_dot + G + J^T h (J^T J+^T = I for full column rank,
//       the route of task_space_law.hpp), clipped; a non-finite torque becomes zero.
// With m < 6 joints (the Omni) J+ is the least-squares inverse: the arm realises the part of the
// commanded twist rate in the range of J, as the thesis's M_bar = J+^T M J+ in R^{6x6} implies.
// The terms are ntsm_terms.hpp's; PoseSpace is this task space for the law core
// (sliding_law_core.hpp), with the members of task_space.hpp's TaskSpace.
#pragma once

#include "firmware/control/adaptive_estimate.hpp"
#include "firmware/control/joint_pd.hpp"
#include "firmware/control/ntsm_terms.hpp"
#include "firmware/control/pose_history.hpp"
#include "firmware/control/sliding_gains.hpp"
#include "firmware/control/sliding_law_core.hpp"
#include "firmware/control/smms/pose_error.hpp"
#include "firmware/control/smms/task_motion.hpp"
#include "firmware/control/task_space_law.hpp"
#include "firmware/math/ldlt.hpp"
#include "firmware/model/arm_model.hpp"
#include "firmware/model/model_uncertainty.hpp"

#include <cmath>
#include <cstddef>

namespace antsm::control::smms {

template <int N>
struct PoseJacobian {
  Mat<double, 6, N> j = Mat<double, 6, N>::Zero();      // geometric Jacobian [J_p; J_o]
  Mat<double, 6, N> j_dot = Mat<double, 6, N>::Zero();  // its time derivative
  TaskMotion motion{};                                  // pose and twist J q_dot (accel 0)
};

template <model::ArmModel A>
PoseJacobian<A::kDof> pose_jacobian(const A& arm, const typename A::JointVector& q,
                                    const typename A::JointVector& qd) {
  PoseJacobian<A::kDof> t;
  t.j = arm.geometric_jacobian(q);
  t.j_dot = arm.geometric_jacobian_derivative(q, qd);
  t.motion.pose = arm.forward_kinematics(q).stacked();
  t.motion.twist = t.j * qd;
  return t;
}

// The gains every chapter-7 law needs to be well defined: beta > 0, a finite non-negative
// kappa(0) and Theta_hat(0) <= theta_max, a positive boundary layer.
inline bool pose_gains_valid(const AdaptiveGains& g) {
  const auto finite_nonnegative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  return std::isfinite(g.beta) && g.beta > 0.0 && finite_nonnegative(g.kappa.kappa0) &&
         finite_nonnegative(g.theta0) && !(g.theta_max < g.theta0) && !std::isnan(g.theta_max) &&
         std::isfinite(g.switching.delta) && g.switching.delta > 0.0;
}

// Phi of (3.29) at X = [p; eta eps] and the twist.
inline double pose_regressor(const TaskMotion& x) {
  return model::uncertainty_regressor<6>(pose_coordinates(x.pose), x.twist);
}

template <model::ArmModel A>
struct PoseSpace {
  using Arm = A;
  using JointVector = typename A::JointVector;
  using Dynamics = model::DynamicsTerms<A::kDof>;
  using Jacobian = PoseJacobian<A::kDof>;
  static constexpr int kDim = 6;
  using Vector = Vec6;
  using Published = TaskMotion;

  static Jacobian jacobian(const A& arm, const JointVector& q, const JointVector& qd) {
    return pose_jacobian<A>(arm, q, qd);
  }

  // The history's rate slot holds the twist.
  template <std::size_t Capacity>
  static void record(PoseHistory<Capacity>& history, TimeNs now, const Jacobian& pj) {
    Vec7 rate;
    rate << pj.motion.twist, 0.0;
    history.record(now, pj.motion.pose, rate);
  }

  static double regressor(const Jacobian& pj) { return pose_regressor(pj.motion); }

  // M_bar^M+ >= ||M_bar^+||_1 of (7.11), (7.30), (7.35).
  static double inertia_pinv_norm(const Dynamics& dyn, const Jacobian& pj) {
    return control::inertia_pinv_norm<6, A::kDof>(dyn, pj.j);
  }

  // u = C_bar x_dot + g_bar + M_bar a + h, tau = J^T u.
  static JointCommand<A::kDof> torque(const Dynamics& dyn, const Jacobian& pj,
                                      const JointVector& qd, const Vec6& a, const Vec6& h) {
    JointCommand<A::kDof> c = joint_torque<6, A::kDof>(dyn, pj.j, pj.j_dot, qd, a);
    c.tau = c.tau + pj.j.transpose() * h;
    return c;
  }

  // The motion with the model-based twist rate (5.8), x_ddot_hat = J qdd_hat + J_dot q_dot,
  // qdd_hat = M^-1 (tau_acting - C q_dot - G).
  static Published publish(const Dynamics& dyn, const Jacobian& pj, const JointVector& qd,
                           const JointVector& tau_acting) {
    TaskMotion m = pj.motion;
    const math::Ldlt<A::kDof> inertia(dyn.inertia);
    if (inertia.ok()) {
      m.accel = pj.j * inertia.solve(tau_acting - dyn.coriolis_qd - dyn.gravity) + pj.j_dot * qd;
    }
    return m;
  }
};

}  // namespace antsm::control::smms
