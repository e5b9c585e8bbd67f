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
// Non-finite inputs command zero torque and are reported; torques are clipped.
#pragma once

#include "firmware/control/agent_state.hpp"
#include "firmware/control/logistic_gain.hpp"
#include "firmware/control/published_state.hpp"
#include "firmware/control/switching.hpp"
#include "firmware/control/teleop/impedance_reference.hpp"
#include "firmware/control/teleop/sliding_law.hpp"
#include "firmware/model/model_uncertainty.hpp"

#include <utility>

namespace antsm::control::teleop {

struct MasterAdaptiveNtsmConfig {
  math::NtsmExponent alpha = *math::NtsmExponent::from_ratio(7, 5);
  double beta = 1.0;
  SwitchingGain kappa{};  // kappa_m (§6.3: 8)
  Switching switching{};
  double theta0 = 0.0;
  double theta_max = kUnboundedTheta;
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
struct MasterOutput {
  Vec<double, N> tau = Vec<double, N>::Zero();
  Vec3 s = Vec3::Zero();
  Vec3 e_p = Vec3::Zero();
  Vec3 e_v = Vec3::Zero();
  double kappa = 0.0;
  double theta_hat = 0.0;
  double regressor = 0.0;          // Phi of (3.29)
  double inertia_pinv_norm = 0.0;  // M_bar^M+
  StepStatus status = StepStatus::kOk;
  bool singular = false;
  AgentState published{};
};

template <model::ArmModel A>
class MasterAdaptiveNtsm {
 public:
  static constexpr int kDof = A::kDof;
  using Input = MasterInput<kDof>;
  using Output = MasterOutput<kDof>;

  MasterAdaptiveNtsm(A nominal, MasterAdaptiveNtsmConfig config)
      : model_(std::move(nominal)), config_(config), theta_(config.theta0, config.theta_max) {}

  Output step(const Input& in) {
    Output out;
    const TaskReference<kTaskDim>& r = in.reference;
    if (!in.q.allFinite() || !in.qd.allFinite() || !in.f_h.allFinite() || !r.x.allFinite() ||
        !r.x_dot.allFinite() || !r.x_ddot.allFinite()) {
      out.status = StepStatus::kRejectedNonFinite;
      out.theta_hat = theta_.value();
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
    const Vec3 x = tj.pose.template head<3>();
    const Vec3 x_dot = tj.pose_rate.template head<3>();
    const math::NtsmExponent& a = config_.alpha;
    out.e_p = x - r.x;                                           // (6.10)
    out.e_v = x_dot - r.x_dot;                                   // (6.10)
    out.s = sliding_surface(a, config_.beta, out.e_p, out.e_v);  // (6.11)
    out.kappa = config_.kappa.at(to_seconds(in.now - t0_));
    out.regressor = model::uncertainty_regressor<3>(x, x_dot);
    out.inertia_pinv_norm = task_inertia_pinv_norm<A, kTaskDim>(dyn, tj);
    out.theta_hat = theta_.value();
    const double robust = out.inertia_pinv_norm * out.theta_hat * out.regressor + out.kappa;
    const Vec3 accel = ntsm_term(a, config_.beta, out.e_v) + r.x_ddot -
                       robust * config_.switching(out.s);  // (6.12), the braces
    const LawTorque<kDof> torque = law_torque<A>(model_, dyn, tj, in.qd, accel, -in.f_h);
    out.tau = torque.tau;
    out.status = torque.status;
    out.singular = torque.singular;
    if (config_.adapt) {  // Theorem 6.1
      theta_.integrate(
          adaptation_rate(a, config_.beta, out.s, out.e_v, out.inertia_pinv_norm, out.regressor),
          dt);
    }
    const typename A::JointVector acting = out.tau + tj.j.transpose() * in.f_h;
    out.published =
        published_state<A>(dyn, tj.pose, tj.pose_rate, tj.analytic, tj.analytic_dot, in.qd, acting);
    out.published.theta_hat = out.theta_hat;
    out.published.regressor = out.regressor;
    out.published.inertia_pinv_norm = out.inertia_pinv_norm;
    if (config_.acceleration_filter_s > 0.0) {
      out.published.pose_accel.template head<3>() = differentiated_acceleration(x_dot, dt);
    }
    return out;
  }

  double theta_hat() const { return theta_.value(); }
  const MasterAdaptiveNtsmConfig& config() const { return config_; }

 private:
  // x_m_ddot by the filtered difference of x_m_dot (zero on the first call).
  Vec3 differentiated_acceleration(const Vec3& x_dot, double dt) {
    if (dt > 0.0 && velocity_primed_) {
      const double k = dt / (config_.acceleration_filter_s + dt);
      acceleration_ += k * ((x_dot - last_velocity_) / dt - acceleration_);
    }
    last_velocity_ = x_dot;
    velocity_primed_ = true;
    return acceleration_;
  }

  A model_;
  MasterAdaptiveNtsmConfig config_;
  AdaptiveEstimate theta_;
  TimeNs t0_ = 0;
  TimeNs last_ = 0;
  Vec3 last_velocity_ = Vec3::Zero();
  Vec3 acceleration_ = Vec3::Zero();
  bool started_ = false;
  bool velocity_primed_ = false;
};

}  // namespace antsm::control::teleop
