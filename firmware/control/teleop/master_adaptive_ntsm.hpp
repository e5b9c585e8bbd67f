// Adaptive NTSM of the master manipulator (§6.2.2, Theorem 6.1), tracking the impedance
// reference x_r of (6.9) (impedance_reference.hpp) in task space (end-effector position):
//   (6.10)  e_p = x_m - x_r,   e_v = x_m_dot - x_r_dot
//   (6.11)  s_m = e_p + beta e_v^alpha
//   (6.12)  u_m = C_bar x_m_dot + g_bar - f_h + M_bar { -e_v^(2-alpha)/(alpha beta) + x_r_ddot
//                 - M_bar^M+ Theta_hat Phi sgn(s_m) - kappa sgn(s_m) },   tau = J^T u_m,
//   Theorem 6.1: Theta_hat_dot = alpha beta ||s^T diag(e_v^(alpha-1))||_1 M_bar^M+ Phi
// with M_bar^M+ = ||J M_bar^-1 J^T||_1 and Phi of (3.29) (see sliding_law.hpp for the sign of
// the printed adaptive law and the Phi naming). The -f_h term cancels the measured human force
// acting on the master (6.1), so the human moves the master only through the reference.
// kappa may be constant or logistic (logistic_gain.hpp), sgn the saturation (4.22).
// adapt = false freezes Theta_hat at theta0 (theta0 = 0 gives the model-based NTSM master of
// the [108] baseline). The published state carries x_m, x_m_dot and the nominal-model
// acceleration (5.8) of the torque applied plus the human force, for the slave's feedforward.
// Non-finite inputs command zero torque and are reported; torques are clipped (the law core,
// sliding_law_core.hpp).
#pragma once

#include "firmware/control/agent_state.hpp"
#include "firmware/control/teleop/impedance_reference.hpp"
#include "firmware/control/teleop/sliding_law.hpp"

#include <utility>

namespace antsm::control::teleop {

// kappa: kappa_m (§6.3: 8).
struct MasterAdaptiveNtsmConfig : AdaptiveGains {
  bool adapt = true;
  // The acceleration published for the slave's feedforward: 0 gives the nominal-model estimate
  // (5.8); tau > 0 the time derivative of x_m_dot through a first-order filter of time constant
  // tau (s), as §6.2.3 acquires it ("by time derivative", (6.16)). Under the 50 % uncertainty
  // of §6.3 the model estimate of a master at rest is M_bar^-1 (G - G_bar), metres per second
  // squared of bias that (6.16) turns into switching gain on the slave.
  double acceleration_filter_s = 0.0;
};

template <int N>
struct MasterInput {
  TimeNs now = 0;
  Vec<double, N> q = Vec<double, N>::Zero();
  Vec<double, N> qd = Vec<double, N>::Zero();
  Vec3 f_h = Vec3::Zero();              // measured human force on the end effector, N
  TaskReference<kTaskDim> reference{};  // x_r, x_r_dot, x_r_ddot of (6.9)
};

template <int N>
struct MasterOutput : AdaptiveStepOutput<N, AgentState> {
  Vec3 s = Vec3::Zero();
  Vec3 e_p = Vec3::Zero();  // (6.10)
  Vec3 e_v = Vec3::Zero();
};

template <model::ArmModel A>
class MasterAdaptiveNtsm
    : public SlidingLawCore<MasterAdaptiveNtsm<A>, TeleopSpace<A>, MasterAdaptiveNtsmConfig,
                            MasterInput<A::kDof>, MasterOutput<A::kDof>> {
 public:
  // MasterAdaptiveNtsm(A nominal, MasterAdaptiveNtsmConfig config)
  using MasterAdaptiveNtsm::SlidingLawCore::SlidingLawCore;

  MasterOutput<A::kDof> step(const MasterInput<A::kDof>& in) { return this->run(in); }

 private:
  using Step = typename MasterAdaptiveNtsm::Step;

  static bool finite_input(const MasterInput<A::kDof>& in) {
    const TaskReference<kTaskDim>& r = in.reference;
    return in.q.allFinite() && in.qd.allFinite() && in.f_h.allFinite() && r.x.allFinite() &&
           r.x_dot.allFinite() && r.x_ddot.allFinite();
  }

  Vec3 braces(const Step& st, SingleSender /*f*/, MasterOutput<A::kDof>& out) const {
    const MasterAdaptiveNtsmConfig& c = this->config();
    const TaskReference<kTaskDim>& r = st.in.reference;
    out.e_p = Vec3(st.jac.pose.template head<3>()) - r.x;           // (6.10)
    out.e_v = Vec3(st.jac.pose_rate.template head<3>()) - r.x_dot;  // (6.10)
    out.s = sliding_surface<3>(c.alpha, c.beta, out.e_p, out.e_v);  // (6.11)
    return tracking_braces<3>(c, out.e_v, out.s, r.x_ddot,
                              this->uncertainty_gain(1.0, out) + out.kappa);  // (6.12)
  }

  // The -f_h of (6.12).
  static Vec3 wrench(const MasterInput<A::kDof>& in) { return -in.f_h; }

  void adapt(SingleSender /*f*/, const MasterOutput<A::kDof>& out, double dt) {
    if (this->config().adapt) {
      this->integrate_estimate(1.0, out.s, out.e_v, out, dt);  // Theorem 6.1
    }
  }

  // The human force acts on the master as well.
  static typename A::JointVector acting_torque(const Step& st, const typename A::JointVector& tau) {
    return tau + st.jac.j.transpose() * st.in.f_h;
  }

  // With a filter the slave's feedforward (6.16) gets the derivative of x_m_dot instead.
  void finish(const Step& st, MasterOutput<A::kDof>& out) {
    if (this->config().acceleration_filter_s > 0.0) {
      out.published.pose_accel.template head<3>() =
          differentiated_acceleration(Vec3(st.jac.pose_rate.template head<3>()), st.dt_s);
    }
  }

  // x_m_ddot by the filtered difference of x_m_dot (zero on the first call).
  Vec3 differentiated_acceleration(const Vec3& x_dot, double dt) {
    if (dt > 0.0 && velocity_primed_) {
      const double k = dt / (this->config().acceleration_filter_s + dt);
      acceleration_ += k * ((x_dot - last_velocity_) / dt - acceleration_);
    }
    last_velocity_ = x_dot;
    velocity_primed_ = true;
    return acceleration_;
  }

  Vec3 last_velocity_ = Vec3::Zero();
  Vec3 acceleration_ = Vec3::Zero();
  bool velocity_primed_ = false;

  friend typename MasterAdaptiveNtsm::SlidingLawCore;
};

}  // namespace antsm::control::teleop
