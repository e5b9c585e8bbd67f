// Adaptive NTSM of chapter 5 (§5.2) in task space of dimension K (3 in the thesis):
// mixed-type feedback with inexact self-delay (5.3)-(5.4), sliding surface (5.15)
// s = e_p + beta e_v^alpha, the law (5.16)
//   u = C_bar x_dot + g_bar + W^-1 M_bar { -e_v^(2-alpha)/(alpha beta)
//       + sum_j a_ij x_j_ddot_hat(t - T_ij) + b_i x_0_ddot(t - T_i0)
//       - W M_bar^M+ Theta_hat Phi sgn(s)
//       - [B_ae + B_tv + (1/(alpha beta)) B_sd diag(e_v^(1-alpha))] sgn(s) - kappa(t) sgn(s) },
// tau = J^T u clipped, with the adaptive law (5.17) integrated once per step,
//   Theta_hat_dot = alpha beta W ||s^T diag(e_v^(alpha-1))||_1 M_bar^M+ Phi,
// Phi = 1 + ||x||_1 + ||x_dot||_1^2 (3.29) and M_bar^M+ = ||M_bar^+||_1 with the task-space
// inertia's pseudo-inverse M_bar^+ = J M_bar(q)^-1 J^T. (5.17) is printed for the error
// Theta_tilde = Theta - Theta_hat; the estimate therefore grows. An optional ceiling
// (theta_max, +inf by default as in the thesis) bounds it as a real controller should.
// kappa(t) is constant or logistic (5.19)-(5.20); sgn may be the saturation (4.22).
#pragma once

#include "firmware/control/compensatory_bounds.hpp"
#include "firmware/control/ntsm.hpp"
#include "firmware/model/model_uncertainty.hpp"

#include <algorithm>
#include <limits>

namespace antsm::control {

struct AdaptiveNtsmConfig {
  math::NtsmExponent alpha = *math::NtsmExponent::from_ratio(7, 5);
  double beta = 1.0;
  SwitchingGain kappa{};
  Switching switching{};
  TimeNs nominal_delay = 0;  // T_bar
  double theta0 = 0.0;
  double theta_max = std::numeric_limits<double>::infinity();
};

template <int K, int N>
struct AdaptiveNtsmOutput : NtsmOutput<K, N> {
  double theta_hat = 0.0;
  double regressor = 0.0;          // Phi
  double inertia_pinv_norm = 0.0;  // M_bar^M+
  CompensatoryBounds bounds{};
};

template <model::ArmModel A, int K, std::size_t HistoryCapacity = 1024>
class AdaptiveNtsm {
 public:
  static constexpr int kDof = A::kDof;
  using JointVector = typename A::JointVector;
  using Output = AdaptiveNtsmOutput<K, kDof>;

  AdaptiveNtsm(A nominal, AdaptiveNtsmConfig config)
      : model_(std::move(nominal)), config_(config), theta_hat_(config.theta0) {}

  Output step(const FollowerInput<kDof>& in) {
    Output out;
    if (!in.q.allFinite() || !in.qd.allFinite()) {
      out.status = StepStatus::kRejectedNonFinite;
      return out;
    }
    const double dt = started_ ? to_seconds(in.now - last_) : 0.0;
    if (!started_) {
      started_ = true;
      t0_ = in.now;
    }
    last_ = in.now;
    const TaskJacobian<A, K> tj = task_jacobian<A, K>(model_, in.q, in.qd);
    const model::DynamicsTerms<kDof> dyn = model_.dynamics(in.q, in.qd);
    AgentState self;
    self.pose = tj.pose;
    self.pose_rate = tj.pose_rate;
    history_.record(in.now, self.pose, self.pose_rate);
    const FeedbackSignals<K> f =
        mixed_feedback<K>(FeedbackType::kMixedInexact, config_.nominal_delay, self, history_, in);
    out.history_short = f.history_short;
    out.kappa = config_.kappa.at(to_seconds(in.now - t0_));
    out.regressor =
        model::uncertainty_regressor<K>(Vec<double, K>(tj.pose.template head<K>()),
                                        Vec<double, K>(tj.pose_rate.template head<K>()));
    out.inertia_pinv_norm = task_inertia_pinv_norm<A, K>(dyn, tj);
    out.bounds = compensatory_bounds<K>(f);
    if (!(f.weight > 0.0)) {
      out.waiting = true;
      out.tau = dyn.gravity;
    } else {
      law(f, dyn, tj, in.qd, dt, out);
    }
    out.theta_hat = theta_hat_;
    if (!out.tau.allFinite()) {
      out.tau.setZero();
      out.status = StepStatus::kRejectedNonFinite;
    } else if (clip_torque<kDof>(out.tau, model_.limits().torque_max)) {
      out.status = StepStatus::kSaturated;
    }
    out.published = published_state<A>(dyn, tj.pose, tj.pose_rate, tj.analytic, tj.analytic_dot,
                                       in.qd, out.tau);
    out.published.theta_hat = theta_hat_;
    out.published.regressor = out.regressor;
    out.published.inertia_pinv_norm = out.inertia_pinv_norm;
    return out;
  }

  double theta_hat() const { return theta_hat_; }
  const AdaptiveNtsmConfig& config() const { return config_; }

 private:
  void law(const FeedbackSignals<K>& f, const model::DynamicsTerms<kDof>& dyn,
           const TaskJacobian<A, K>& tj, const JointVector& qd, double dt, Output& out) {
    const math::NtsmExponent& a = config_.alpha;
    const double ab = a.template alpha<double>() * config_.beta;
    out.e_p = f.e_p;
    out.e_v = f.e_v;
    out.s = f.e_p + config_.beta * a.pow_alpha(f.e_v);  // (5.15)
    const Vec<double, K> sw = config_.switching(out.s);
    const double robust = f.weight * out.inertia_pinv_norm * theta_hat_ * out.regressor +
                          out.bounds.acceleration_error + out.bounds.time_varying + out.kappa;
    const Vec<double, K> acc =
        (-a.pow_two_minus_alpha(f.e_v) / ab + f.neighbour_accel - robust * sw -
         (out.bounds.self_delay / ab) * a.pow_one_minus_alpha(f.e_v).cwiseProduct(sw)) /
        f.weight;  // (5.16), the braces over W
    const JointCommand<kDof> cmd = torque_for_task_acceleration<A, K>(dyn, tj, qd, acc);
    out.tau = cmd.tau;
    out.singular = cmd.singular;
    // (5.17), explicit Euler over the control period.
    const double rate = ab * f.weight *
                        out.s.cwiseAbs().cwiseProduct(a.pow_alpha_minus_one(f.e_v)).sum() *
                        out.inertia_pinv_norm * out.regressor;
    if (std::isfinite(rate) && dt > 0.0) {
      theta_hat_ = std::min(config_.theta_max, theta_hat_ + rate * dt);
    }
  }

  A model_;
  AdaptiveNtsmConfig config_;
  PoseHistory<HistoryCapacity> history_;
  double theta_hat_;
  TimeNs t0_ = 0;
  TimeNs last_ = 0;
  bool started_ = false;
};

}  // namespace antsm::control
