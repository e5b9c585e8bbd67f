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
// and are reported; torques are clipped (the law core, sliding_law_core.hpp).
#pragma once

#include "firmware/control/agent_state.hpp"
#include "firmware/control/delay_rate_bounds.hpp"
#include "firmware/control/mixed_feedback.hpp"
#include "firmware/control/pose_history.hpp"
#include "firmware/control/teleop/slave_input.hpp"
#include "firmware/control/teleop/slave_law.hpp"
#include "firmware/control/teleop/sliding_law.hpp"

#include <cstddef>
#include <utility>

namespace antsm::control::teleop {

// kappa: kappa_s (§6.3: 8).
struct SlaveAdaptiveNtsmConfig : AdaptiveGains {
  TimeNs nominal_delay = 0;              // T_bar
  double delay_rate_bound = 1.0;         // D >= |delta1_dot|; 2 gives the printed (6.15)-(6.16)
  bool environment_compensation = true;  // the + f_e of (6.18)
  // kMixedInexact: (6.13). kNoSelfDelay: e_p = x_s(t) - x_m(t - T1), the "feedback without
  // self-delays" of Fig. 6.2 Cases I-II, with the same adaptive law and bounds.
  FeedbackType feedback = FeedbackType::kMixedInexact;
};

using SlaveBounds = DelayRateBounds;  // B_sd (6.15), B_a (6.16)

template <int N>
struct SlaveOutput : AdaptiveStepOutput<N, AgentState> {
  Vec3 s = Vec3::Zero();
  Vec3 e_p = Vec3::Zero();  // (6.13)
  Vec3 e_v = Vec3::Zero();
  SlaveBounds bounds{};
  bool history_short = false;  // x_s(t - T_bar) reached past the recorded history
  bool waiting = false;        // no master state received yet: gravity hold
};

template <model::ArmModel A, std::size_t HistoryCapacity = 1024>
class SlaveAdaptiveNtsm
    : public SlaveLaw<SlaveAdaptiveNtsm<A, HistoryCapacity>, A, SlaveAdaptiveNtsmConfig,
                      SlaveOutput<A::kDof>, HistoryCapacity> {
 public:
  // SlaveAdaptiveNtsm(A nominal, SlaveAdaptiveNtsmConfig config)
  using SlaveAdaptiveNtsm::SlaveLaw::SlaveLaw;

  SlaveOutput<A::kDof> step(const SlaveInput<A::kDof>& in) { return this->run(in); }

 private:
  using Step = typename SlaveAdaptiveNtsm::Step;

  FeedbackSignals<kTaskDim> feedback(const Step& st, SlaveOutput<A::kDof>& out) const {
    const SlaveAdaptiveNtsmConfig& c = this->config();
    FollowerInput<A::kDof> follower;
    follower.now = st.in.now;
    follower.q = st.in.q;
    follower.qd = st.in.qd;
    follower.leader = st.in.master;
    follower.leader.weight = 1.0;
    FeedbackSignals<kTaskDim> f = TeleopSpace<A>::feedback(
        c.feedback, c.nominal_delay, this->history(), st.jac, follower);  // (6.13)
    out.history_short = f.history_short;
    return f;
  }

  Vec3 braces(const Step& /*st*/, const FeedbackSignals<kTaskDim>& f,
              SlaveOutput<A::kDof>& out) const {
    const SlaveAdaptiveNtsmConfig& c = this->config();
    out.e_p = f.e_p;
    out.e_v = f.e_v;
    out.bounds = delay_rate_bounds(f.self_rate_change_l1, c.delay_rate_bound, f.neighbour_rate_l1,
                                   f.neighbour_accel_l1);           // (6.15)-(6.16)
    out.s = sliding_surface<3>(c.alpha, c.beta, out.e_p, out.e_v);  // (6.17)
    const Vec3 sw = c.switching(out.s);
    const double robust = out.bounds.acceleration + this->uncertainty_gain(1.0, out) + out.kappa;
    return ntsm_term<3>(c.alpha, c.beta, out.e_v) + f.neighbour_accel -
           self_delay_term<3>(c.alpha, c.beta, out.bounds.self_delay, out.e_v, sw) -
           robust * sw;  // (6.18), the braces
  }

  void adapt(const FeedbackSignals<kTaskDim>& /*f*/, const SlaveOutput<A::kDof>& out, double dt) {
    this->integrate_estimate(1.0, out.s, out.e_v, out, dt);  // (6.19)
  }

  friend typename SlaveAdaptiveNtsm::SlidingLawCore;
};

}  // namespace antsm::control::teleop
