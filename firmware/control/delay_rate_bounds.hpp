// The compensatory bounds of the slave laws of chapters 6 and 7 behind time-varying delays
// T_k(t): since d/dt x_k(t - T_k(t)) = (1 - T_k_dot) x_k_dot(t - T_k), the velocity error of
// the mixed feedback misses eps_sd (the own rate change over the self-delay and
// -T_k_dot x_k_dot) and the acceleration error -T_k_dot x_k_ddot; with D >= |T_k_dot|
//   B_sd = ||x_i_dot(t) - x_i_dot(t - T_bar)||_1 + D sum w_k ||x_k_dot||_1   (6.15), (7.33)
//   B_a  = D sum w_k ||x_k_ddot||_1                                         (6.16)
// (teleop/slave_adaptive_ntsm.hpp and smms/cooperative_ntsm.hpp say how these correct the
// printed (6.14)-(6.16) and (7.28), (7.33)).
#pragma once

namespace antsm::control {

struct DelayRateBounds {
  double self_delay = 0.0;    // B_sd, m/s
  double acceleration = 0.0;  // B_a, m/s^2
};

// self_rate_change_l1: the own term of B_sd; rate_l1, accel_l1: the weighted sums over the
// senders; d: D.
inline DelayRateBounds delay_rate_bounds(double self_rate_change_l1, double d, double rate_l1,
                                         double accel_l1) {
  return {self_rate_change_l1 + d * rate_l1, d * accel_l1};
}

}  // namespace antsm::control
