// NTSM synchronisation law of §4.2.2 with the feedback types of §4.2.1 (mixed-type by
// default), in task space of dimension K (7: full pose with unit quaternions, 3: position):
//   sliding surface (4.17):  s = e_p + beta e_v^alpha
//   law (4.18):  u = C x_dot + g + W^-1 M { -e_v^(2-alpha) / (alpha beta)
//                    + (W / (alpha beta)) diag(e_v^(1-alpha)) e_c_dot
//                    + sum_j a_ij x_j_ddot(t - T) + b_i x_0_ddot(t - T) - kappa sgn(s) },
//   tau = J^T u, clipped to the torque limits,
// where W = sum a_ij + b_i, the rational powers follow ntsm_power.hpp (the zero rule of
// (4.18) included) and sgn may be the saturation (4.22). With feedback without self-delay or
// with exact self-delay e_c_dot = 0 and the law reduces to the one for those signals.
// With estimated states (§4.3.4) the law (4.39) adds, inside the braces, the term
//   -W C_bar_x L M^M+ sgn(s)
// for the velocity-estimation error bound L >= ||p_hat_dot - p_dot||_1 and M^M+ >= ||M_x^+||_1
// (C_bar_x the task-space Coriolis matrix of Property 3.8); it is active when
// velocity_error_bound > 0. The neighbour weights are the Omega_j of neighbour_selection.hpp
// when the caller applies a selection to the input.
// The start and end of the step are the law core's (sliding_law_core.hpp): statically sized,
// no allocation; non-finite inputs command zero torque and are reported.
#pragma once

#include "firmware/control/agent_state.hpp"
#include "firmware/control/mixed_feedback.hpp"
#include "firmware/control/ntsm_terms.hpp"
#include "firmware/control/sliding_law_core.hpp"
#include "firmware/control/task_space.hpp"
#include "firmware/model/task_space_dynamics.hpp"

#include <cstddef>
#include <utility>

namespace antsm::control {

struct NtsmConfig : SlidingGains {
  FeedbackType feedback = FeedbackType::kMixed;
  TimeNs nominal_delay = 0;           // T_bar, for FeedbackType::kMixedInexact
  double velocity_error_bound = 0.0;  // L of (4.39), m/s (0: the term is off)
};

template <int K, int N>
struct NtsmOutput : SlidingStepOutput<N, AgentState> {
  Vec<double, K> s = Vec<double, K>::Zero();
  Vec<double, K> e_p = Vec<double, K>::Zero();
  Vec<double, K> e_v = Vec<double, K>::Zero();
  bool history_short = false;
  bool waiting = false;  // no neighbour or leader state received yet: gravity hold only
};

template <model::ArmModel A, int K, std::size_t HistoryCapacity = 1024>
class Ntsm
    : public SlidingLawCore<Ntsm<A, K, HistoryCapacity>, TaskSpace<A, K>, NtsmConfig,
                            FollowerInput<A::kDof>, NtsmOutput<K, A::kDof>, HistoryCapacity> {
 public:
  // Ntsm(A model, NtsmConfig config)
  using Ntsm::SlidingLawCore::SlidingLawCore;

  NtsmOutput<K, A::kDof> step(const FollowerInput<A::kDof>& in) { return this->run(in); }

 private:
  using Step = typename Ntsm::Step;

  FeedbackSignals<K> feedback(const Step& st, NtsmOutput<K, A::kDof>& out) const {
    const NtsmConfig& c = this->config();
    FeedbackSignals<K> f =
        TaskSpace<A, K>::feedback(c.feedback, c.nominal_delay, this->history(), st.jac, st.in);
    out.history_short = f.history_short;
    return f;
  }

  Vec<double, K> braces(const Step& st, const FeedbackSignals<K>& f,
                        NtsmOutput<K, A::kDof>& out) const {
    const NtsmConfig& c = this->config();
    const math::NtsmExponent& a = c.alpha;
    const double ab = a.template alpha<double>() * c.beta;
    out.e_p = f.e_p;
    out.e_v = f.e_v;
    out.s = sliding_surface<K>(a, c.beta, f.e_p, f.e_v);  // (4.17)
    Vec<double, K> acc = (ntsm_term<K>(a, c.beta, f.e_v) +
                          (f.weight / ab) * a.pow_one_minus_alpha(f.e_v).cwiseProduct(f.e_c_dot) +
                          f.neighbour_accel - out.kappa * c.switching(out.s)) /
                         f.weight;  // (4.18), the braces over W
    if (c.velocity_error_bound > 0.0) {
      acc -= estimation_error_term(st, out.s);  // (4.39): W (...) / W
    }
    return acc;
  }

  // C_bar_x L M^M+ sgn(s) of (4.39).
  Vec<double, K> estimation_error_term(const Step& st, const Vec<double, K>& s) const {
    const NtsmConfig& c = this->config();
    const auto tsd = model::task_space_dynamics<K, A::kDof>(
        st.dyn.inertia, this->model().coriolis(st.in.q, st.in.qd), st.dyn.gravity, st.jac.j,
        st.jac.j_dot);
    const double m_pinv = task_inertia_pinv_norm<A, K>(st.dyn, st.jac);
    return c.velocity_error_bound * m_pinv * (tsd.coriolis * c.switching(s));
  }

  friend typename Ntsm::SlidingLawCore;
};

}  // namespace antsm::control
