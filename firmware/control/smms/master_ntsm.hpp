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
// Non-finite inputs: zero torque, status kRejectedNonFinite, counted in rejected() (the law
// core, sliding_law_core.hpp).
#pragma once

#include "firmware/control/smms/pose_law.hpp"

#include <optional>
#include <utility>

namespace antsm::control::smms {

// kappa: kappa_m (§7.3: 13).
struct MasterNtsmConfig : AdaptiveGains {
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

// published: x_m, x_m_dot, x_m_ddot_hat for the leader.
template <int N>
struct MasterNtsmOutput : AdaptiveStepOutput<N, TaskMotion> {
  Vec6 e = Vec6::Zero();      // (7.10)
  Vec6 e_dot = Vec6::Zero();  // (7.10)
  Vec6 s = Vec6::Zero();
};

template <model::ArmModel A>
class MasterNtsm : public SlidingLawCore<MasterNtsm<A>, PoseSpace<A>, MasterNtsmConfig,
                                         MasterNtsmInput<A::kDof>, MasterNtsmOutput<A::kDof>> {
 public:
  // nullopt unless the gains are valid (pose_gains_valid); the constructor does not check.
  static std::optional<MasterNtsm> create(A nominal, const MasterNtsmConfig& c) {
    if (!pose_gains_valid(c)) {
      return std::nullopt;
    }
    return MasterNtsm(std::move(nominal), c);
  }

  // MasterNtsm(A nominal, MasterNtsmConfig config)
  using MasterNtsm::SlidingLawCore::SlidingLawCore;

  MasterNtsmOutput<A::kDof> step(const MasterNtsmInput<A::kDof>& in) { return this->run(in); }

 private:
  using Step = typename MasterNtsm::Step;

  static bool finite_input(const MasterNtsmInput<A::kDof>& in) {
    return in.q.allFinite() && in.qd.allFinite() && in.h_h.allFinite() && in.reference.finite();
  }

  Vec6 braces(const Step& st, SingleSender /*f*/, MasterNtsmOutput<A::kDof>& out) const {
    const MasterNtsmConfig& c = this->config();
    const TaskMotion& r = st.in.reference;
    out.e = pose_error(st.jac.motion.pose, r.pose);  // (7.8)-(7.10)
    out.e_dot = st.jac.motion.twist - r.twist;       // (7.8)
    out.s = sliding_surface<6>(c.alpha, c.beta, out.e, out.e_dot);
    return tracking_braces<6>(c, out.e_dot, out.s, r.accel,
                              this->uncertainty_gain(1.0, out) + out.kappa);  // (7.11)
  }

  // The -h_h of (7.11).
  static Vec6 wrench(const MasterNtsmInput<A::kDof>& in) { return -in.h_h; }

  void adapt(SingleSender /*f*/, const MasterNtsmOutput<A::kDof>& out, double dt) {
    if (this->config().adapt) {
      this->integrate_estimate(1.0, out.s, out.e_dot, out, dt);  // (7.12)
    }
  }

  // The human wrench acts on the master as well.
  static typename A::JointVector acting_torque(const Step& st, const typename A::JointVector& tau) {
    return tau + st.jac.j.transpose() * st.in.h_h;
  }

  friend typename MasterNtsm::SlidingLawCore;
};

}  // namespace antsm::control::smms
