// Adaptive NTSM of the slave manipulator with mixed-type feedback (§6.2.3, Theorem 6.2), in
// task space (end-effector position), following the delayed master state x_m(t - T1(t)):
//   (6.13)  e_p = x_s(t - T_bar) - x_m(t - T1),   e_v = x_s_dot(t) - x_m_dot(t - T1)
//   (6.14)  eps_sd = e_v - e_p_dot = x_s_dot(t) - x_s_dot(t - T_bar) - delta1_dot x_m_dot(t - T1)
//   (6.15)  B_sd = ||x_s_dot(t) - x_s_dot(t - T_bar)||_1 + D ||x_m_dot(t - T1)||_1
//   (6.16)  B_a  = D ||x_m_ddot(t - T1)||_1
//   (6.17)  s_s = e_p + beta e_v^alpha
//   (6.18)  u_s = C_bar x_s_dot + g_bar + M_bar { -e_v^(2-alpha)/(alpha beta) + x_m_ddot(t - T1)
//                 - [(1/(alpha beta)) B_sd diag(e_v^(1-alpha)) + B_a] sgn(s_s)
//                 - M_bar^M+ Theta_hat Phi sgn(s_s) - kappa sgn(s_s) } + f_e,   tau = J^T u_s
//   (6.19)  Theta_hat_dot = alpha beta ||s^T diag(e_v^(alpha-1))||_1 M_bar^M+ Phi
// with T1 = T_bar + delta1(t) and D >= |delta1_dot| the delay-rate bound (§5.2.1 assumes 1).
// Seed typos corrected, from d/dt x_m(t - T1(t)) = (1 - delta1_dot) x_m_dot(t - T1): (6.14)
// prints -x_m_dot (1 + delta1_dot) where -delta1_dot x_m_dot belongs, and (C.5) prints
// eps_a = x_m_ddot (1 - delta1_dot) where e_v_dot = x_s_ddot - x_m_ddot(t - T1) + delta1_dot
// x_m_ddot(t - T1) gives eps_a = -delta1_dot x_m_ddot(t - T1). The printed factor 2 of
// (6.15)-(6.16) bounds the wrong terms; the right bounds carry D (1 by default); D = 2
// reproduces the printed bounds exactly. Feedback, delays and the self-delayed history are
// those of mixed_feedback.hpp (FeedbackType::kMixedInexact, the master as the only sender).
// The master sample's weight is ignored (b = 1 for the single teleoperation channel).
// Until the first master packet the slave holds gravity. Non-finite inputs command zero torque
// and are reported; torques are clipped.
#pragma once

#include "firmware/control/agent_state.hpp"
#include "firmware/control/logistic_gain.hpp"
#include "firmware/control/mixed_feedback.hpp"
#include "firmware/control/pose_history.hpp"
#include "firmware/control/published_state.hpp"
#include "firmware/control/switching.hpp"
#include "firmware/control/teleop/slave_input.hpp"
#include "firmware/control/teleop/sliding_law.hpp"
#include "firmware/model/model_uncertainty.hpp"

#include <cstddef>
#include <utility>

namespace antsm::control::teleop {

struct SlaveAdaptiveNtsmConfig {
  math::NtsmExponent alpha = *math::NtsmExponent::from_ratio(7, 5);
  double beta = 1.0;
  SwitchingGain kappa{};  // kappa_s (§6.3: 8)
  Switching switching{};
  TimeNs nominal_delay = 0;       // T_bar
  double delay_rate_bound = 1.0;  // D >= |delta1_dot|; 2 gives the printed (6.15)-(6.16)
  double theta0 = 0.0;
  double theta_max = kUnboundedTheta;
  bool environment_compensation = true;  // the + f_e of (6.18)
  // kMixedInexact: (6.13). kNoSelfDelay: e_p = x_s(t) - x_m(t - T1), the "feedback without
  // self-delays" of Fig. 6.2 Cases I-II, with the same adaptive law and bounds.
  FeedbackType feedback = FeedbackType::kMixedInexact;
};

struct SlaveBounds {
  double self_delay = 0.0;    // B_sd (6.15), m/s
  double acceleration = 0.0;  // B_a (6.16), m/s^2
};

template <int N>
struct SlaveOutput {
  Vec<double, N> tau = Vec<double, N>::Zero();
  Vec3 s = Vec3::Zero();
  Vec3 e_p = Vec3::Zero();
  Vec3 e_v = Vec3::Zero();
  double kappa = 0.0;
  double theta_hat = 0.0;
  double regressor = 0.0;          // Phi of (3.29)
  double inertia_pinv_norm = 0.0;  // M_bar^M+
  SlaveBounds bounds{};
  StepStatus status = StepStatus::kOk;
  bool singular = false;
  bool history_short = false;  // x_s(t - T_bar) reached past the recorded history
  bool waiting = false;        // no master state received yet: gravity hold
  AgentState published{};
};

template <model::ArmModel A, std::size_t HistoryCapacity = 1024>
class SlaveAdaptiveNtsm {
 public:
  static constexpr int kDof = A::kDof;
  using Input = SlaveInput<kDof>;
  using Output = SlaveOutput<kDof>;

  SlaveAdaptiveNtsm(A nominal, SlaveAdaptiveNtsmConfig config)
      : model_(std::move(nominal)), config_(config), theta_(config.theta0, config.theta_max) {}

  Output step(const Input& in) {
    Output out;
    out.theta_hat = theta_.value();
    if (!finite_slave_input<kDof>(in)) {
      out.status = StepStatus::kRejectedNonFinite;
      return out;
    }
    const double dt = started_ && in.now > last_ ? to_seconds(in.now - last_) : 0.0;
    if (!started_) {
      started_ = true;
      t0_ = in.now;
    }
    last_ = in.now;
    const TaskJacobian<A, kTaskDim> tj = task_jacobian<A, kTaskDim>(model_, in.q, in.qd);
    const model::DynamicsTerms<kDof> dyn = model_.dynamics(in.q, in.qd);
    AgentState self;
    self.pose = tj.pose;
    self.pose_rate = tj.pose_rate;
    history_.record(in.now, self.pose, self.pose_rate);
    FollowerInput<kDof> follower;
    follower.now = in.now;
    follower.q = in.q;
    follower.qd = in.qd;
    follower.leader = in.master;
    follower.leader.weight = 1.0;
    const FeedbackSignals<kTaskDim> f = mixed_feedback<kTaskDim>(
        config_.feedback, config_.nominal_delay, self, history_, follower);  // (6.13)
    out.history_short = f.history_short;
    out.kappa = config_.kappa.at(to_seconds(in.now - t0_));
    out.regressor = model::uncertainty_regressor<3>(Vec3(tj.pose.template head<3>()),
                                                    Vec3(tj.pose_rate.template head<3>()));
    out.inertia_pinv_norm = task_inertia_pinv_norm<A, kTaskDim>(dyn, tj);
    const Vec3 f_e = config_.environment_compensation ? in.f_e : Vec3::Zero();
    LawTorque<kDof> torque;
    if (!(f.weight > 0.0)) {
      out.waiting = true;
      torque.tau = dyn.gravity;
      torque.status = finish(torque.tau);
    } else {
      torque = law(f, dyn, tj, in.qd, f_e, out);
      theta_.integrate(adaptation_rate(config_.alpha, config_.beta, out.s, out.e_v,
                                       out.inertia_pinv_norm, out.regressor),
                       dt);  // (6.19)
    }
    out.tau = torque.tau;
    out.status = torque.status;
    out.singular = torque.singular;
    const typename A::JointVector acting = out.tau - tj.j.transpose() * in.f_e;
    out.published =
        published_state<A>(dyn, tj.pose, tj.pose_rate, tj.analytic, tj.analytic_dot, in.qd, acting);
    out.published.theta_hat = out.theta_hat;
    out.published.regressor = out.regressor;
    out.published.inertia_pinv_norm = out.inertia_pinv_norm;
    return out;
  }

  double theta_hat() const { return theta_.value(); }
  const SlaveAdaptiveNtsmConfig& config() const { return config_; }
  const PoseHistory<HistoryCapacity>& history() const { return history_; }

 private:
  StepStatus finish(Vec<double, kDof>& tau) const {
    return clip_torque<kDof>(tau, model_.limits().torque_max) ? StepStatus::kSaturated
                                                              : StepStatus::kOk;
  }

  LawTorque<kDof> law(const FeedbackSignals<kTaskDim>& f, const model::DynamicsTerms<kDof>& dyn,
                      const TaskJacobian<A, kTaskDim>& tj, const typename A::JointVector& qd,
                      const Vec3& f_e, Output& out) const {
    const math::NtsmExponent& a = config_.alpha;
    const double ab = a.template alpha<double>() * config_.beta;
    const double d = config_.delay_rate_bound;
    out.e_p = f.e_p;
    out.e_v = f.e_v;
    out.bounds.self_delay = f.self_rate_change_l1 + d * f.neighbour_rate_l1;  // (6.15)
    out.bounds.acceleration = d * f.neighbour_accel_l1;                       // (6.16)
    out.s = sliding_surface(a, config_.beta, out.e_p, out.e_v);               // (6.17)
    const Vec3 sw = config_.switching(out.s);
    const double robust =
        out.bounds.acceleration + out.inertia_pinv_norm * out.theta_hat * out.regressor + out.kappa;
    const Vec3 accel =
        ntsm_term(a, config_.beta, out.e_v) + f.neighbour_accel -
        (out.bounds.self_delay / ab) * a.pow_one_minus_alpha(out.e_v).cwiseProduct(sw) -
        robust * sw;  // (6.18), the braces
    return law_torque<A>(model_, dyn, tj, qd, accel, f_e);
  }

  A model_;
  SlaveAdaptiveNtsmConfig config_;
  AdaptiveEstimate theta_;
  PoseHistory<HistoryCapacity> history_;
  TimeNs t0_ = 0;
  TimeNs last_ = 0;
  bool started_ = false;
};

}  // namespace antsm::control::teleop
