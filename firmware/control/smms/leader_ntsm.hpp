// Adaptive NTSM of the leader slave (§7.2.2), tracking the allocated target x_0^d, i.e. the
// delayed master motion x_m(t - T_m0) taken as the object motion (Remark 7.2) and mapped to the
// leader's grasp by (7.16)-(7.18) (grasp.hpp), with the allocated wrench h_0 of Lemma 7.1:
//   (7.27)  e_0 = [p_0(t - T1) - p_0^d; e^a(xi_0(t - T1), xi_0^d)],  e_0_dot = x_0_dot(t) -
//           x_0^d_dot
//   (7.28)  eps_sd = x_0_dot(t) - x_0_dot(t - T1),   (7.29)  s_0 = e_0 + beta e_0_dot^alpha
//   (7.30)  u_0 = h_0 + C_bar x_0_dot + g_bar + M_bar { -e_0_dot^(2-alpha)/(alpha beta) +
//           x_0^d_ddot - (1/(alpha beta)) B_sd diag(e_0_dot^(1-alpha)) sgn(s_0)
//           - M_bar^M+ Theta_hat Phi sgn(s_0) - kappa sgn(s_0) }
//   (7.31)  Theta_hat_dot = alpha beta ||s_0^T diag(e_0_dot^(alpha-1))||_1 M_bar^M+ Phi
// This is the cooperative law (7.32)-(7.36) with the target as its only sender (weight 1) and
// the self-delay T1 (cooperative_ntsm.hpp, where the delay-rate bound D is discussed).
#pragma once

#include "firmware/control/smms/cooperative_ntsm.hpp"

#include <cstddef>
#include <optional>
#include <utility>

namespace antsm::control::smms {

// kappa: kappa_0 (§7.3: 13).
struct LeaderNtsmConfig : AdaptiveGains {
  TimeNs nominal_delay = 0;         // T1, the average master-to-leader delay
  double delay_rate_bound = 1.0;    // D; 0 gives the printed (7.28), (7.30)
  bool wrench_compensation = true;  // the h_0 of (7.30)
};

template <int N>
struct LeaderNtsmInput {
  TimeNs now = 0;
  Vec<double, N> q = Vec<double, N>::Zero();
  Vec<double, N> qd = Vec<double, N>::Zero();
  MotionSample target{};       // x_0^d from x_m(t - T_m0); its weight is ignored (1)
  Vec6 wrench = Vec6::Zero();  // h_0, in the leader's base axes
};

template <model::ArmModel A, std::size_t HistoryCapacity = 1024>
class LeaderNtsm {
 public:
  static constexpr int kDof = A::kDof;
  using Input = LeaderNtsmInput<kDof>;
  using Output = CooperativeNtsmOutput<kDof>;

  // nullopt unless CooperativeNtsm::create accepts the equivalent configuration.
  static std::optional<LeaderNtsm> create(A nominal, const LeaderNtsmConfig& c) {
    if (!CooperativeNtsm<A, HistoryCapacity>::create(nominal, cooperative(c))) {
      return std::nullopt;
    }
    return LeaderNtsm(std::move(nominal), c);
  }

  LeaderNtsm(A nominal, const LeaderNtsmConfig& c) : law_(std::move(nominal), cooperative(c)) {}

  Output step(const Input& in) {
    typename CooperativeNtsm<A, HistoryCapacity>::Input x;
    x.now = in.now;
    x.q = in.q;
    x.qd = in.qd;
    x.target = in.target;
    x.target.weight = 1.0;
    x.wrench = in.wrench;
    return law_.step(x);
  }

  double theta_hat() const { return law_.theta_hat(); }
  std::uint32_t rejected() const { return law_.rejected(); }

 private:
  static CooperativeNtsmConfig cooperative(const LeaderNtsmConfig& c) {
    CooperativeNtsmConfig k;
    static_cast<AdaptiveGains&>(k) = static_cast<const AdaptiveGains&>(c);  // the same gains
    k.target_delay = c.nominal_delay;
    k.delay_rate_bound = c.delay_rate_bound;
    k.wrench_compensation = c.wrench_compensation;
    return k;
  }

  CooperativeNtsm<A, HistoryCapacity> law_;
};

}  // namespace antsm::control::smms
