// Adaptive NTSM of the master manipulator in full pose (§7.2.1), tracking the reference x_r of
// the joint-space impedance (7.3) (joint_impedance.hpp):
//   (7.8)-(7.10)  e = [p_m - p_r; e^a(xi_m, xi_r)],  e_dot = [p_m_dot - p_r_dot; w_m - w_r]
//   s_m = e + beta e_dot^alpha
//   (7.11)  u_m = C_bar x_m_dot + g_bar - h_h + M_bar { -e_dot^(2-alpha)/(alpha beta) + x_r_ddot
//                 - M_bar^M+ Theta_hat Phi sgn(s_m) - kappa sgn(s_m) },   tau = J^T u_m
//   (7.12)  Theta_hat_dot = alpha beta ||s_m^T diag(e_dot^(alpha-1))||_1 M_bar^M+ Phi
// (pose_law.hpp for the shared terms). Seed typo corrected: the text under (7.12) writes the
// surface with (e_dot_m^v)^alpha; there is no such v, the surface is (7.29)'s form.
// The -h_h term cancels the measured human wrench acting on the master (7.1). The published
// motion carries the master's pose, twist and model-based twist rate of the torque applied
// plus the human wrench, which the slaves take as the object motion (Remark 7.2).
// Non-finite inputs: zero torque, status kRejectedNonFinite, counted in rejected().
#pragma once

#include "firmware/control/logistic_gain.hpp"
#include "firmware/control/smms/pose_law.hpp"
#include "firmware/control/switching.hpp"

#include <cstdint>
#include <optional>
#include <utility>

namespace antsm::control::smms {

struct MasterNtsmConfig {
  math::NtsmExponent alpha = *math::NtsmExponent::from_ratio(7, 5);
  double beta = 1.0;
  SwitchingGain kappa{};  // kappa_m (§7.3: 13)
  Switching switching{};
  double theta0 = 0.0;
  double theta_max = kUnboundedTheta;
  bool adapt = true;  // false: Theta_hat frozen at theta0
};

template <int N>
struct MasterNtsmInput {
  TimeNs now = 0;
  Vec<double, N> q = Vec<double, N>::Zero();
  Vec<double, N> qd = Vec<double, N>::Zero();
  Vec6 h_h = Vec6::Zero();  // measured human wrench on the end effector [N; N m]
  TaskMotion reference{};   // x_r, x_r_dot, x_r_ddot from (7.3)
};

template <int N>
struct MasterNtsmOutput {
  Vec<double, N> tau = Vec<double, N>::Zero();
  Vec6 e = Vec6::Zero();      // (7.10)
  Vec6 e_dot = Vec6::Zero();  // (7.10)
  Vec6 s = Vec6::Zero();
  double kappa = 0.0;
  double theta_hat = 0.0;
  double regressor = 0.0;          // Phi
  double inertia_pinv_norm = 0.0;  // M_bar^M+
  StepStatus status = StepStatus::kOk;
  bool singular = false;
  TaskMotion published{};  // x_m, x_m_dot, x_m_ddot_hat for the leader
};

template <model::ArmModel A>
class MasterNtsm {
 public:
  static constexpr int kDof = A::kDof;
  using Input = MasterNtsmInput<kDof>;
  using Output = MasterNtsmOutput<kDof>;

  // nullopt unless the gains are valid (pose_gains_valid); the constructor does not check.
  static std::optional<MasterNtsm> create(A nominal, const MasterNtsmConfig& c) {
    if (!pose_gains_valid(c.beta, c.kappa, c.switching, c.theta0, c.theta_max)) {
      return std::nullopt;
    }
    return MasterNtsm(std::move(nominal), c);
  }

  MasterNtsm(A nominal, MasterNtsmConfig config)
      : model_(std::move(nominal)), config_(config), theta_(config.theta0, config.theta_max) {}

  Output step(const Input& in) {
    Output out;
    out.theta_hat = theta_.value();
    if (!in.q.allFinite() || !in.qd.allFinite() || !in.h_h.allFinite() || !in.reference.finite()) {
      out.status = StepStatus::kRejectedNonFinite;
      ++rejected_;
      return out;
    }
    const double dt = started_ && in.now > last_ ? to_seconds(in.now - last_) : 0.0;
    if (!started_) {
      started_ = true;
      t0_ = in.now;
    }
    last_ = in.now;
    const PoseJacobian<kDof> pj = pose_jacobian<A>(model_, in.q, in.qd);
    const model::DynamicsTerms<kDof> dyn = model_.dynamics(in.q, in.qd);
    const TaskMotion& r = in.reference;
    const math::NtsmExponent& a = config_.alpha;
    out.e = pose_error(pj.motion.pose, r.pose);  // (7.8)-(7.10)
    out.e_dot = pj.motion.twist - r.twist;       // (7.8)
    out.s = pose_sliding_surface(a, config_.beta, out.e, out.e_dot);
    out.kappa = config_.kappa.at(to_seconds(in.now - t0_));
    out.regressor = pose_regressor(pj.motion);
    out.inertia_pinv_norm = pose_inertia_pinv_norm<A>(dyn, pj);
    const double robust = out.inertia_pinv_norm * out.theta_hat * out.regressor + out.kappa;
    const Vec6 accel = pose_ntsm_term(a, config_.beta, out.e_dot) + r.accel -
                       robust * config_.switching(out.s);  // (7.11), the braces
    const LawTorque<kDof> torque = pose_law_torque<A>(model_, dyn, pj, in.qd, accel, -in.h_h);
    out.tau = torque.tau;
    out.status = torque.status;
    out.singular = torque.singular;
    if (config_.adapt) {  // (7.12)
      theta_.integrate(pose_adaptation_rate(a, config_.beta, 1.0, out.s, out.e_dot,
                                            out.inertia_pinv_norm, out.regressor),
                       dt);
    }
    out.published = published_motion<A>(dyn, pj, in.qd, out.tau + pj.j.transpose() * in.h_h);
    return out;
  }

  double theta_hat() const { return theta_.value(); }
  std::uint32_t rejected() const { return rejected_; }
  const MasterNtsmConfig& config() const { return config_; }

 private:
  A model_;
  MasterNtsmConfig config_;
  AdaptiveEstimate theta_;
  TimeNs t0_ = 0;
  TimeNs last_ = 0;
  std::uint32_t rejected_ = 0;
  bool started_ = false;
};

}  // namespace antsm::control::smms
