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
// Until a sender is heard from the arm holds still (qdd = 0: gravity, C q_dot and h_i).
// Non-finite inputs: zero torque, status kRejectedNonFinite, counted in rejected(). Torques are
// clipped (the law core, sliding_law_core.hpp; delay_rate_bounds.hpp for B_sd and B_a).
#pragma once

#include "firmware/control/agent_state.hpp"
#include "firmware/control/delay_rate_bounds.hpp"
#include "firmware/control/pose_history.hpp"
#include "firmware/control/smms/pose_law.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <optional>
#include <utility>

namespace antsm::control::smms {

// kappa: kappa_i (§7.3: 13).
struct CooperativeNtsmConfig : AdaptiveGains {
  TimeNs neighbour_delay = 0;       // T2 (nominal a_ij channel delay)
  TimeNs target_delay = 0;          // T1 + T2 for a follower, T1 for the leader
  double delay_rate_bound = 1.0;    // D >= |T_dot|; 0 gives the printed bounds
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

using CooperativeBounds = DelayRateBounds;  // B_sd of (7.33), B_a

template <int N>
struct CooperativeNtsmOutput : AdaptiveStepOutput<N, TaskMotion> {
  Vec6 e = Vec6::Zero();  // (7.32)
  Vec6 e_dot = Vec6::Zero();
  Vec6 s = Vec6::Zero();
  double weight = 0.0;  // W
  CooperativeBounds bounds{};
  bool history_short = false;  // a self-delay reached past the recorded history
  bool waiting = false;        // no sender heard from yet: holding still
};

template <model::ArmModel A, std::size_t HistoryCapacity = 1024>
class CooperativeNtsm : public SlidingLawCore<CooperativeNtsm<A, HistoryCapacity>, PoseSpace<A>,
                                              CooperativeNtsmConfig, CooperativeNtsmInput<A::kDof>,
                                              CooperativeNtsmOutput<A::kDof>, HistoryCapacity> {
 public:
  // nullopt unless the gains are valid (pose_gains_valid), the delays non-negative and within
  // the history (at the 1 ms period), and D finite and non-negative.
  static std::optional<CooperativeNtsm> create(A nominal, const CooperativeNtsmConfig& c) {
    constexpr TimeNs kSpan = static_cast<TimeNs>(HistoryCapacity - 2) * 1'000'000;
    const auto delay_ok = [](TimeNs d) { return d >= 0 && d <= kSpan; };
    if (!pose_gains_valid(c) || !delay_ok(c.neighbour_delay) || !delay_ok(c.target_delay) ||
        !std::isfinite(c.delay_rate_bound) || c.delay_rate_bound < 0.0) {
      return std::nullopt;
    }
    return CooperativeNtsm(std::move(nominal), c);
  }

  // CooperativeNtsm(A nominal, CooperativeNtsmConfig config)
  using CooperativeNtsm::SlidingLawCore::SlidingLawCore;

  CooperativeNtsmOutput<A::kDof> step(const CooperativeNtsmInput<A::kDof>& in) {
    return this->run(in);
  }

 private:
  using Step = typename CooperativeNtsm::Step;

  struct Feedback {
    Vec6 accel = Vec6::Zero();  // sum w_k x_k_ddot
    Vec6 eps_sd = Vec6::Zero();
    double rate_l1 = 0.0;   // sum w_k ||x_k_dot||_1
    double accel_l1 = 0.0;  // sum w_k ||x_k_ddot||_1
    double weight = 0.0;    // W
  };

  static bool finite_input(const CooperativeNtsmInput<A::kDof>& in) {
    bool ok = in.q.allFinite() && in.qd.allFinite() && in.wrench.allFinite() &&
              std::isfinite(in.target.weight) && (!in.target.valid || in.target.motion.finite());
    for (int k = 0; k < in.neighbour_count && k < kMaxNeighbours; ++k) {
      const MotionSample& n = in.neighbours[static_cast<std::size_t>(k)];
      ok = ok && std::isfinite(n.weight) && (!n.valid || n.motion.finite());
    }
    return ok;
  }

  // (7.32)-(7.33) over the senders heard from; sets e, e_dot, weight, history_short.
  Feedback feedback(const Step& st, CooperativeNtsmOutput<A::kDof>& out) const {
    Feedback f;
    const TaskMotion& self = st.jac.motion;
    const auto add = [&](const MotionSample& n, TimeNs self_delay) {
      if (!n.valid || !(n.weight > 0.0)) {
        return;
      }
      Vec7 pose_delayed = self.pose;
      Vec7 rate_delayed = Vec7::Zero();
      if (!this->history().at(st.in.now - self_delay, pose_delayed, rate_delayed)) {
        out.history_short = true;
      }
      const double w = n.weight;
      out.e += w * pose_error(pose_delayed, n.motion.pose);
      out.e_dot += w * (self.twist - n.motion.twist);
      f.eps_sd += w * (self.twist - rate_delayed.template head<6>());
      f.accel += w * n.motion.accel;
      f.rate_l1 += w * n.motion.twist.template lpNorm<1>();
      f.accel_l1 += w * n.motion.accel.template lpNorm<1>();
      f.weight += w;
    };
    for (int k = 0; k < st.in.neighbour_count && k < kMaxNeighbours; ++k) {
      add(st.in.neighbours[static_cast<std::size_t>(k)], this->config().neighbour_delay);
    }
    add(st.in.target, this->config().target_delay);
    out.weight = f.weight;
    return f;
  }

  // Until a sender is heard from: qdd = 0 against the wrench the arm carries.
  JointCommand<A::kDof> hold(const Step& st) const {
    return PoseSpace<A>::torque(st.dyn, st.jac, st.in.qd, st.jac.j_dot * st.in.qd, wrench(st.in));
  }

  Vec6 braces(const Step& /*st*/, const Feedback& f, CooperativeNtsmOutput<A::kDof>& out) const {
    const CooperativeNtsmConfig& c = this->config();
    out.bounds = delay_rate_bounds(f.eps_sd.template lpNorm<1>(), c.delay_rate_bound, f.rate_l1,
                                   f.accel_l1);                     // (7.33)
    out.s = sliding_surface<6>(c.alpha, c.beta, out.e, out.e_dot);  // (7.34)
    const Vec6 sw = c.switching(out.s);
    const double robust =
        this->uncertainty_gain(f.weight, out) + out.bounds.acceleration + out.kappa;
    return (ntsm_term<6>(c.alpha, c.beta, out.e_dot) + f.accel - robust * sw -
            self_delay_term<6>(c.alpha, c.beta, out.bounds.self_delay, out.e_dot, sw)) /
           f.weight;  // (7.35), the braces over W
  }

  Vec6 wrench(const CooperativeNtsmInput<A::kDof>& in) const {
    return this->config().wrench_compensation ? in.wrench : Vec6::Zero();
  }

  void adapt(const Feedback& f, const CooperativeNtsmOutput<A::kDof>& out, double dt) {
    this->integrate_estimate(f.weight, out.s, out.e_dot, out, dt);  // (7.36)
  }

  // h_i is the object's reaction on this arm.
  static typename A::JointVector acting_torque(const Step& st, const typename A::JointVector& tau) {
    return tau - st.jac.j.transpose() * st.in.wrench;
  }

  friend typename CooperativeNtsm::SlidingLawCore;
};

}  // namespace antsm::control::smms
