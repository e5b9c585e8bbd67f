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
// kappa(t) is constant or logistic (5.19)-(5.20); sgn may be the saturation (4.22). The start
// and end of the step are the law core's (sliding_law_core.hpp).
#pragma once

#include "firmware/control/compensatory_bounds.hpp"
#include "firmware/control/ntsm.hpp"

#include <cstddef>
#include <utility>

namespace antsm::control {

struct AdaptiveNtsmConfig : AdaptiveGains {
  TimeNs nominal_delay = 0;  // T_bar
};

template <int K, int N>
struct AdaptiveNtsmOutput : NtsmOutput<K, N> {
  double theta_hat = 0.0;
  double regressor = 0.0;          // Phi
  double inertia_pinv_norm = 0.0;  // M_bar^M+
  CompensatoryBounds bounds{};
};

template <model::ArmModel A, int K, std::size_t HistoryCapacity = 1024>
class AdaptiveNtsm : public SlidingLawCore<AdaptiveNtsm<A, K, HistoryCapacity>, TaskSpace<A, K>,
                                           AdaptiveNtsmConfig, FollowerInput<A::kDof>,
                                           AdaptiveNtsmOutput<K, A::kDof>, HistoryCapacity> {
 public:
  // Its neighbours' B_ae (5.12) reads the estimate after this step's update.
  static constexpr bool kReportsUpdatedEstimate = true;

  // AdaptiveNtsm(A nominal, AdaptiveNtsmConfig config)
  using AdaptiveNtsm::SlidingLawCore::SlidingLawCore;

  AdaptiveNtsmOutput<K, A::kDof> step(const FollowerInput<A::kDof>& in) { return this->run(in); }

 private:
  using Step = typename AdaptiveNtsm::Step;

  FeedbackSignals<K> feedback(const Step& st, AdaptiveNtsmOutput<K, A::kDof>& out) const {
    FeedbackSignals<K> f = TaskSpace<A, K>::feedback(
        FeedbackType::kMixedInexact, this->config().nominal_delay, this->history(), st.jac, st.in);
    out.history_short = f.history_short;
    out.bounds = compensatory_bounds<K>(f);
    return f;
  }

  Vec<double, K> braces(const Step& /*st*/, const FeedbackSignals<K>& f,
                        AdaptiveNtsmOutput<K, A::kDof>& out) const {
    const AdaptiveNtsmConfig& c = this->config();
    out.e_p = f.e_p;
    out.e_v = f.e_v;
    out.s = sliding_surface<K>(c.alpha, c.beta, f.e_p, f.e_v);  // (5.15)
    const Vec<double, K> sw = c.switching(out.s);
    const double robust = this->uncertainty_gain(f.weight, out) + out.bounds.acceleration_error +
                          out.bounds.time_varying + out.kappa;
    return (ntsm_term<K>(c.alpha, c.beta, f.e_v) + f.neighbour_accel - robust * sw -
            self_delay_term<K>(c.alpha, c.beta, out.bounds.self_delay, f.e_v, sw)) /
           f.weight;  // (5.16), the braces over W
  }

  void adapt(const FeedbackSignals<K>& f, const AdaptiveNtsmOutput<K, A::kDof>& out, double dt) {
    this->integrate_estimate(f.weight, out.s, f.e_v, out, dt);  // (5.17)
  }

  friend typename AdaptiveNtsm::SlidingLawCore;
};

}  // namespace antsm::control
