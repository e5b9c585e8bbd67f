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
#pragma once

#include "firmware/control/joint_pd.hpp"
#include "firmware/control/logistic_gain.hpp"
#include "firmware/control/smms/pose_error.hpp"
#include "firmware/control/smms/task_motion.hpp"
#include "firmware/control/switching.hpp"
#include "firmware/control/task_space_law.hpp"
#include "firmware/control/teleop/sliding_law.hpp"
#include "firmware/control/torque_limit.hpp"
#include "firmware/math/ldlt.hpp"
#include "firmware/math/ntsm_power.hpp"
#include "firmware/math/pseudo_inverse.hpp"
#include "firmware/model/arm_model.hpp"
#include "firmware/model/model_uncertainty.hpp"

#include <cmath>

namespace antsm::control::smms {

using teleop::AdaptiveEstimate;
using teleop::kUnboundedTheta;
using teleop::LawTorque;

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

// ||J M^-1 J^T||_1, the M_bar^M+ >= ||M_bar^+||_1 of (7.11), (7.30), (7.35); 0 if M is not SPD.
template <model::ArmModel A>
double pose_inertia_pinv_norm(const model::DynamicsTerms<A::kDof>& dyn,
                              const PoseJacobian<A::kDof>& pj) {
  const math::Ldlt<A::kDof> m(dyn.inertia);
  if (!m.ok()) {
    return 0.0;
  }
  Mat<double, A::kDof, 6> minv_jt;
  for (int c = 0; c < 6; ++c) {
    minv_jt.col(c) = m.solve(pj.j.row(c).transpose());
  }
  const Mat<double, 6, 6> mp = pj.j * minv_jt;
  return mp.cwiseAbs().colwise().sum().maxCoeff();
}

// tau = J^T (C_bar x_dot + g_bar + M_bar a + h), clipped; zero and rejected if not finite.
template <model::ArmModel A>
LawTorque<A::kDof> pose_law_torque(const A& nominal, const model::DynamicsTerms<A::kDof>& dyn,
                                   const PoseJacobian<A::kDof>& pj,
                                   const typename A::JointVector& qd, const Vec6& accel,
                                   const Vec6& wrench) {
  LawTorque<A::kDof> out;
  const auto pinv = math::pseudo_inverse<6, A::kDof>(pj.j, kJacobianSigmaFloor);
  out.singular = pinv.singular || !pinv.valid;
  out.tau = dyn.inertia * (pinv.inverse * (accel - pj.j_dot * qd)) + dyn.coriolis_qd + dyn.gravity +
            pj.j.transpose() * wrench;
  if (!out.tau.allFinite()) {
    out.tau.setZero();
    out.status = StepStatus::kRejectedNonFinite;
  } else if (clip_torque<A::kDof>(out.tau, nominal.limits().torque_max)) {
    out.status = StepStatus::kSaturated;
  }
  return out;
}

// What an arm publishes: its motion with the model-based twist rate (5.8),
// x_ddot_hat = J qdd_hat + J_dot q_dot, qdd_hat = M^-1 (tau_acting - C q_dot - G).
template <model::ArmModel A>
TaskMotion published_motion(const model::DynamicsTerms<A::kDof>& dyn,
                            const PoseJacobian<A::kDof>& pj, const typename A::JointVector& qd,
                            const typename A::JointVector& tau_acting) {
  TaskMotion m = pj.motion;
  const math::Ldlt<A::kDof> inertia(dyn.inertia);
  if (inertia.ok()) {
    m.accel = pj.j * inertia.solve(tau_acting - dyn.coriolis_qd - dyn.gravity) + pj.j_dot * qd;
  }
  return m;
}

// (7.11), (7.29), (7.34)
inline Vec6 pose_sliding_surface(const math::NtsmExponent& alpha, double beta, const Vec6& e,
                                 const Vec6& e_dot) {
  return e + beta * alpha.pow_alpha(e_dot);
}

// -e_dot^(2-alpha) / (alpha beta) of (7.11), (7.30), (7.35).
inline Vec6 pose_ntsm_term(const math::NtsmExponent& alpha, double beta, const Vec6& e_dot) {
  return -alpha.pow_two_minus_alpha(e_dot) / (alpha.alpha<double>() * beta);
}

// Theta_hat_dot of (7.12), (7.31), (7.36) with the weight W (1 for the master and leader).
inline double pose_adaptation_rate(const math::NtsmExponent& alpha, double beta, double weight,
                                   const Vec6& s, const Vec6& e_dot, double inertia_pinv_norm,
                                   double regressor) {
  const double weighted_s = s.cwiseAbs().cwiseProduct(alpha.pow_alpha_minus_one(e_dot)).sum();
  return alpha.alpha<double>() * beta * weight * weighted_s * inertia_pinv_norm * regressor;
}

// The gains every chapter-7 law needs to be well defined: beta > 0, a finite non-negative
// kappa(0) and Theta_hat(0) <= theta_max, a positive boundary layer.
inline bool pose_gains_valid(double beta, const SwitchingGain& kappa, const Switching& sw,
                             double theta0, double theta_max) {
  const auto finite_nonnegative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  return std::isfinite(beta) && beta > 0.0 && finite_nonnegative(kappa.kappa0) &&
         finite_nonnegative(theta0) && !(theta_max < theta0) && !std::isnan(theta_max) &&
         std::isfinite(sw.delta) && sw.delta > 0.0;
}

// Phi of (3.29) at X = [p; eta eps] and the twist.
inline double pose_regressor(const TaskMotion& x) {
  return model::uncertainty_regressor<6>(pose_coordinates(x.pose), x.twist);
}

}  // namespace antsm::control::smms
