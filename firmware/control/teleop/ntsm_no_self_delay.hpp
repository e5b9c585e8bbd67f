// Baseline of Tables 6.1-6.2: the model-based NTSM of [108] on the slave, with feedback
// without self-delay (Case I, (4.3)), no adaptation and no compensatory bounds; robust through
// a known disturbance bound D_rho as in (3.37):
//   e_p = x_s(t) - x_m(t - T1),   e_v = x_s_dot(t) - x_m_dot(t - T1)
//   s = e_p + beta e_v^alpha                                                      (3.36)
//   u = C_bar x_s_dot + g_bar + M_bar { -e_v^(2-alpha)/(alpha beta) + x_m_ddot(t - T1)
//       - (D_rho + kappa) sgn(s) } + f_e,   tau = J^T u                           (3.37)
// with the measured environment force compensated as in (6.18) (environment_compensation).
// Table 6.1's "direct transmission" is the master's part: it feeds the delayed measured f_e,
// not the prediction (6.8), into the reference generator (6.9). Same input as the slave
// ANTSM (SlaveInput); the master sample's weight is ignored. Gravity hold until the first
// master packet; non-finite inputs command zero torque; torques are clipped (the law core,
// sliding_law_core.hpp).
#pragma once

#include "firmware/control/agent_state.hpp"
#include "firmware/control/teleop/slave_input.hpp"
#include "firmware/control/teleop/slave_law.hpp"
#include "firmware/control/teleop/sliding_law.hpp"

#include <utility>

namespace antsm::control::teleop {

struct NtsmNoSelfDelayConfig : SlidingGains {
  double disturbance_bound = 0.0;  // D_rho, m/s^2 (the known bound of [108])
  bool environment_compensation = true;
};

template <int N>
struct NtsmNoSelfDelayOutput : SlidingStepOutput<N, AgentState> {
  Vec3 s = Vec3::Zero();
  Vec3 e_p = Vec3::Zero();
  Vec3 e_v = Vec3::Zero();
  bool waiting = false;  // no master state received yet: gravity hold
};

template <model::ArmModel A>
class NtsmNoSelfDelay : public SlaveLaw<NtsmNoSelfDelay<A>, A, NtsmNoSelfDelayConfig,
                                        NtsmNoSelfDelayOutput<A::kDof>> {
 public:
  // NtsmNoSelfDelay(A nominal, NtsmNoSelfDelayConfig config)
  using NtsmNoSelfDelay::SlaveLaw::SlaveLaw;

  NtsmNoSelfDelayOutput<A::kDof> step(const SlaveInput<A::kDof>& in) { return this->run(in); }

 private:
  using Step = typename NtsmNoSelfDelay::Step;

  // The master is the one sender (b = 1) once its first packet arrived.
  static SingleSender feedback(const Step& st, NtsmNoSelfDelayOutput<A::kDof>& /*out*/) {
    return {st.in.master.valid ? 1.0 : 0.0};
  }

  Vec3 braces(const Step& st, SingleSender /*f*/, NtsmNoSelfDelayOutput<A::kDof>& out) const {
    const NtsmNoSelfDelayConfig& c = this->config();
    const AgentState& m = st.in.master.state;
    out.e_p = st.jac.pose.template head<3>() - m.position();
    out.e_v = st.jac.pose_rate.template head<3>() - m.velocity();
    out.s = sliding_surface<3>(c.alpha, c.beta, out.e_p, out.e_v);  // (3.36)
    return tracking_braces<3>(c, out.e_v, out.s, m.acceleration(),
                              c.disturbance_bound + out.kappa);  // (3.37)
  }

  friend typename NtsmNoSelfDelay::SlidingLawCore;
};

}  // namespace antsm::control::teleop
