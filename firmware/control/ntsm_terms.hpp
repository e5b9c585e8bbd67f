// The terms the NTSM laws of chapters 4-7 have in common, in a task space of dimension K
// (3: position, 7: full pose with quaternions, 6: chapter 7's twists); e is the law's position
// (or pose) error and e_dot its velocity error:
//   sliding surface (4.17), (5.15), (6.11), (6.17), (3.36), (7.11), (7.29), (7.34):
//       s = e + beta e_dot^alpha
//   the NTSM term of the braces of (4.18), (5.16), (6.12), (6.18), (3.37), (7.11), (7.30), (7.35):
//       -e_dot^(2-alpha) / (alpha beta)
//   the self-delay compensation of (5.16), (6.18), (7.30), (7.35):
//       (1/(alpha beta)) B_sd diag(e_dot^(1-alpha)) sgn(s)
//   the adaptive laws (5.17), Theorem 6.1, (6.19), (7.12), (7.31), (7.36):
//       Theta_hat_dot = alpha beta W ||s^T diag(e_dot^(alpha-1))||_1 M_bar^M+ Phi
//     with W = sum a_ij + b_i (1 for a law with a single sender: chapter 6, the master and the
//     leader of chapter 7); ||s^T diag(e_dot^(alpha-1))||_1 = sum |s_k| |e_dot_k|^(alpha-1).
// The rational powers follow ntsm_power.hpp (the zero rule of (4.18) included). Each term is
// forced inline: a few vector operations that the compiler must see inside the law's braces
// (alpha beta computed once, no call per term), as when every law wrote them out; the control
// steps' instruction counts are budgeted.
#pragma once

#include "firmware/control/sliding_gains.hpp"
#include "firmware/math/ntsm_power.hpp"
#include "firmware/math/types.hpp"

namespace antsm::control {

template <int K>
[[gnu::always_inline]] inline Vec<double, K> sliding_surface(const math::NtsmExponent& alpha,
                                                             double beta, const Vec<double, K>& e,
                                                             const Vec<double, K>& e_dot) {
  return e + beta * alpha.pow_alpha(e_dot);
}

template <int K>
[[gnu::always_inline]] inline Vec<double, K> ntsm_term(const math::NtsmExponent& alpha, double beta,
                                                       const Vec<double, K>& e_dot) {
  return -alpha.pow_two_minus_alpha(e_dot) / (alpha.template alpha<double>() * beta);
}

// The braces of a law with a single sender and no compensatory bounds, (3.37), (6.12), (7.11):
//   -e_dot^(2-alpha)/(alpha beta) + x_r_ddot - gain sgn(s)
// (x_r_ddot the reference's or the sender's acceleration).
template <int K>
[[gnu::always_inline]] inline Vec<double, K> tracking_braces(const SlidingGains& g,
                                                             const Vec<double, K>& e_dot,
                                                             const Vec<double, K>& s,
                                                             const Vec<double, K>& x_r_ddot,
                                                             double gain) {
  return ntsm_term<K>(g.alpha, g.beta, e_dot) + x_r_ddot - gain * g.switching(s);
}

// sw: the switching function of s, sgn(s) or its saturation.
template <int K>
[[gnu::always_inline]] inline Vec<double, K> self_delay_term(const math::NtsmExponent& alpha,
                                                             double beta, double b_sd,
                                                             const Vec<double, K>& e_dot,
                                                             const Vec<double, K>& sw) {
  const double ab = alpha.template alpha<double>() * beta;
  return (b_sd / ab) * alpha.pow_one_minus_alpha(e_dot).cwiseProduct(sw);
}

template <int K>
[[gnu::always_inline]] inline double adaptation_rate(const math::NtsmExponent& alpha, double beta,
                                                     double weight, const Vec<double, K>& s,
                                                     const Vec<double, K>& e_dot,
                                                     double inertia_pinv_norm, double regressor) {
  const double weighted_s = s.cwiseAbs().cwiseProduct(alpha.pow_alpha_minus_one(e_dot)).sum();
  return alpha.template alpha<double>() * beta * weight * weighted_s * inertia_pinv_norm *
         regressor;
}

}  // namespace antsm::control
