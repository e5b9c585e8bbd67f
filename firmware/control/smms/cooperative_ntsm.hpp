// Adaptive NTSM of the cooperating slaves in full pose (§7.2.2) with mixed-type feedback, for
// follower i over its neighbours j (weights a_ij) and the leader-forwarded target (b_i):
//   (7.32)  e = sum a_ij [p_i(t - T2) - p_i^j; e^a(xi_i(t - T2), xi_i^j)]
//             + b_i [p_i(t - T1 - T2) - p_i^d; e^a(xi_i(t - T1 - T2), xi_i^d)]
//           e_dot = sum a_ij [p_i_dot(t) - p_i^j_dot; w_i(t) - w_i^j] + b_i [... - x_i^d_dot]
//   (7.33)  eps_sd = sum a_ij (x_i_dot(t) - x_i_dot(t - T2)) + b_i (x_i_dot(t) - x_i_dot(t - T1 -
//           T2)),  B_sd >= ||eps_sd||_1
//   (7.34)  s = e + beta e_dot^alpha
//   (7.35)  u = C_bar x_dot + g_bar + W^-1 M_bar { -e_dot^(2-alpha)/(alpha beta)
//               + sum a_ij x_i^j_ddot + b_i x_i^d_ddot - W M_bar^M+ Theta_hat Phi sgn(s)
//               - (1/(alpha beta)) B_sd diag(e_dot^(1-alpha)) sgn(s) - kappa sgn(s) } + h_i
//   (7.36)  Theta_hat_dot = alpha beta W ||s^T diag(e_dot^(alpha-1))||_1 M_bar^M+ Phi
// with W = sum a_ij + b_i over the senders heard from, x_i^j the neighbour motions already
// mapped by (7.22)-(7.23) (grasp.hpp) and x_i^d the target the leader forwards; T2 = the
// nominal neighbour delay, T1 + T2 the nominal target delay (config), each sender's motion as
// received (its own delay). The leader law (7.27)-(7.31) is this law with one sender, the
// target x_0^d of weight 1 and self-delay T1 (leader_ntsm.hpp).
// Seed typos corrected: (7.33) pairs w_i(t) - w_i(t - T2) with the b_i term, whose self-delay
// is T1 + T2 as in its translational row and in (7.32); (7.32)'s mixed subscripts (pose_error).
// Interpretation, as in chapter 6 (teleop/slave_adaptive_ntsm.hpp): with time-varying delays
// d/dt x_k(t - T_k(t)) = (1 - T_k_dot) x_k_dot, so eps_sd also holds -T_k_dot x_k_dot and the
// twist-rate error -T_k_dot x_k_ddot; with D >= |T_k_dot| the bounds are
//   B_sd = ||eps_sd||_1 + D sum w_k ||x_k_dot||_1,   B_a = D sum w_k ||x_k_ddot||_1,
// B_a entering with kappa. D = 0 reproduces (7.28)/(7.33) and (7.30)/(7.35) as printed.
// Until a sender is heard from the arm holds gravity (plus h_i). Non-finite inputs: zero
// torque, status kRejectedNonFinite, counted in rejected(). Torques are clipped.
#pragma once

#include "firmware/control/agent_state.hpp"
#include "firmware/control/logistic_gain.hpp"
#include "firmware/control/pose_history.hpp"
#include "firmware/control/smms/pose_law.hpp"
#include "firmware/control/switching.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <utility>

namespace antsm::control::smms {

struct CooperativeNtsmConfig {
  math::NtsmExponent alpha = *math::NtsmExponent::from_ratio(7, 5);
  double beta = 1.0;
  SwitchingGain kappa{};  // kappa_i (§7.3: 13)
  Switching switching{};
  TimeNs neighbour_delay = 0;     // T2 (nominal a_ij channel delay)
  TimeNs target_delay = 0;        // T1 + T2 for a follower, T1 for the leader
  double delay_rate_bound = 1.0;  // D >= |T_dot|; 0 gives the printed bounds
  double theta0 = 0.0;
  double theta_max = kUnboundedTheta;
  bool wrench_compensation = true;  // the + h_i of (7.35), (7.30)
};

template <int N>
struct CooperativeNtsmInput {
  TimeNs now = 0;
  Vec<double, N> q = Vec<double, N>::Zero();
  Vec<double, N> qd = Vec<double, N>::Zero();
  std::array<MotionSample, kMaxNeighbours> neighbours{};  // a_ij, x_i^j (7.22)-(7.23)
  int neighbour_count = 0;
  MotionSample target{};       // b_i, x_i^d forwarded by the leader
  Vec6 wrench = Vec6::Zero();  // h_i of Lemma 7.1, in this arm's base axes [N; N m]
};

struct CooperativeBounds {
  double self_delay = 0.0;    // B_sd of (7.33)
  double acceleration = 0.0;  // B_a
};

template <int N>
struct CooperativeNtsmOutput {
  Vec<double, N> tau = Vec<double, N>::Zero();
  Vec6 e = Vec6::Zero();
  Vec6 e_dot = Vec6::Zero();
  Vec6 s = Vec6::Zero();
  double weight = 0.0;  // W
  double kappa = 0.0;
  double theta_hat = 0.0;
  double regressor = 0.0;
  double inertia_pinv_norm = 0.0;
  CooperativeBounds bounds{};
  StepStatus status = StepStatus::kOk;
  bool singular = false;
  bool history_short = false;  // a self-delay reached past the recorded history
  bool waiting = false;        // no sender heard from yet: gravity hold
  TaskMotion published{};
};

template <model::ArmModel A, std::size_t HistoryCapacity = 1024>
class CooperativeNtsm {
 public:
  static constexpr int kDof = A::kDof;
  using Input = CooperativeNtsmInput<kDof>;
  using Output = CooperativeNtsmOutput<kDof>;

  // nullopt unless the gains are valid (pose_gains_valid), the delays non-negative and within
  // the history (at the 1 ms period), and D finite and non-negative.
  static std::optional<CooperativeNtsm> create(A nominal, const CooperativeNtsmConfig& c) {
    constexpr TimeNs kSpan = static_cast<TimeNs>(HistoryCapacity - 2) * 1'000'000;
    const auto delay_ok = [](TimeNs d) { return d >= 0 && d <= kSpan; };
    if (!pose_gains_valid(c.beta, c.kappa, c.switching, c.theta0, c.theta_max) ||
        !delay_ok(c.neighbour_delay) || !delay_ok(c.target_delay) ||
        !std::isfinite(c.delay_rate_bound) || c.delay_rate_bound < 0.0) {
      return std::nullopt;
    }
    return CooperativeNtsm(std::move(nominal), c);
  }

  CooperativeNtsm(A nominal, CooperativeNtsmConfig config)
      : model_(std::move(nominal)), config_(config), theta_(config.theta0, config.theta_max) {}

  Output step(const Input& in) {
    Output out;
    out.theta_hat = theta_.value();
    if (!finite_input(in)) {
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
    Vec7 rate;
    rate << pj.motion.twist, 0.0;  // the history's rate slot holds the twist
    history_.record(in.now, pj.motion.pose, rate);
    const Feedback f = feedback(in, pj.motion, out);
    out.kappa = config_.kappa.at(to_seconds(in.now - t0_));
    out.regressor = pose_regressor(pj.motion);
    out.inertia_pinv_norm = pose_inertia_pinv_norm<A>(dyn, pj);
    const Vec6 h = config_.wrench_compensation ? in.wrench : Vec6::Zero();
    LawTorque<kDof> torque;
    if (!(out.weight > 0.0)) {
      out.waiting = true;
      torque = pose_law_torque<A>(model_, dyn, pj, in.qd, pj.j_dot * in.qd, h);  // qdd = 0
    } else {
      torque = law(f, dyn, pj, in.qd, h, out);
      theta_.integrate(pose_adaptation_rate(config_.alpha, config_.beta, out.weight, out.s,
                                            out.e_dot, out.inertia_pinv_norm, out.regressor),
                       dt);  // (7.36)
    }
    out.tau = torque.tau;
    out.status = torque.status;
    out.singular = torque.singular;
    out.published = published_motion<A>(dyn, pj, in.qd, out.tau - pj.j.transpose() * in.wrench);
    return out;
  }

  double theta_hat() const { return theta_.value(); }
  std::uint32_t rejected() const { return rejected_; }
  const CooperativeNtsmConfig& config() const { return config_; }
  const PoseHistory<HistoryCapacity>& history() const { return history_; }

 private:
  struct Feedback {
    Vec6 accel = Vec6::Zero();  // sum w_k x_k_ddot
    Vec6 eps_sd = Vec6::Zero();
    double rate_l1 = 0.0;   // sum w_k ||x_k_dot||_1
    double accel_l1 = 0.0;  // sum w_k ||x_k_ddot||_1
  };

  static bool finite_input(const Input& in) {
    bool ok = in.q.allFinite() && in.qd.allFinite() && in.wrench.allFinite() &&
              std::isfinite(in.target.weight) && (!in.target.valid || in.target.motion.finite());
    for (int k = 0; k < in.neighbour_count && k < kMaxNeighbours; ++k) {
      const MotionSample& n = in.neighbours[static_cast<std::size_t>(k)];
      ok = ok && std::isfinite(n.weight) && (!n.valid || n.motion.finite());
    }
    return ok;
  }

  // (7.32)-(7.33) over the senders heard from; sets e, e_dot, weight, history_short.
  Feedback feedback(const Input& in, const TaskMotion& self, Output& out) const {
    Feedback f;
    const auto add = [&](const MotionSample& n, TimeNs self_delay) {
      if (!n.valid || !(n.weight > 0.0)) {
        return;
      }
      Vec7 pose_delayed = self.pose;
      Vec7 rate_delayed = Vec7::Zero();
      if (!history_.at(in.now - self_delay, pose_delayed, rate_delayed)) {
        out.history_short = true;
      }
      const double w = n.weight;
      out.e += w * pose_error(pose_delayed, n.motion.pose);
      out.e_dot += w * (self.twist - n.motion.twist);
      f.eps_sd += w * (self.twist - rate_delayed.template head<6>());
      f.accel += w * n.motion.accel;
      f.rate_l1 += w * n.motion.twist.template lpNorm<1>();
      f.accel_l1 += w * n.motion.accel.template lpNorm<1>();
      out.weight += w;
    };
    for (int k = 0; k < in.neighbour_count && k < kMaxNeighbours; ++k) {
      add(in.neighbours[static_cast<std::size_t>(k)], config_.neighbour_delay);
    }
    add(in.target, config_.target_delay);
    return f;
  }

  LawTorque<kDof> law(const Feedback& f, const model::DynamicsTerms<kDof>& dyn,
                      const PoseJacobian<kDof>& pj, const typename A::JointVector& qd,
                      const Vec6& h, Output& out) const {
    const math::NtsmExponent& a = config_.alpha;
    const double ab = a.template alpha<double>() * config_.beta;
    const double d = config_.delay_rate_bound;
    out.bounds.self_delay = f.eps_sd.template lpNorm<1>() + d * f.rate_l1;  // (7.33)
    out.bounds.acceleration = d * f.accel_l1;
    out.s = pose_sliding_surface(a, config_.beta, out.e, out.e_dot);  // (7.34)
    const Vec6 sw = config_.switching(out.s);
    const double robust = out.weight * out.inertia_pinv_norm * out.theta_hat * out.regressor +
                          out.bounds.acceleration + out.kappa;
    const Vec6 braces =
        pose_ntsm_term(a, config_.beta, out.e_dot) + f.accel - robust * sw -
        (out.bounds.self_delay / ab) * a.pow_one_minus_alpha(out.e_dot).cwiseProduct(sw);
    return pose_law_torque<A>(model_, dyn, pj, qd, braces / out.weight, h);  // (7.35)
  }

  A model_;
  CooperativeNtsmConfig config_;
  AdaptiveEstimate theta_;
  PoseHistory<HistoryCapacity> history_;
  TimeNs t0_ = 0;
  TimeNs last_ = 0;
  std::uint32_t rejected_ = 0;
  bool started_ = false;
};

}  // namespace antsm::control::smms
