// The three compensatory bounds of §5.2.2, computed online from available signals:
//   (5.7)  B_sd = W ||x_i_dot(t) - x_i_dot(t - T_bar)||_1 + sum_j a_ij ||x_j_dot(t - T_ij)||_1
//                 + b_i ||x_0_dot(t - T_i0)||_1          (self-delay-induced velocity error)
//   (5.12) B_ae = sum_j a_ij ||M_bar_j^+||_1 Theta_hat_j Phi_j  (acceleration-estimate error)
//   (5.14) B_tv = sum_j a_ij ||x_j_ddot_hat||_1 + b_i ||x_0_ddot||_1 + B_ae
//                                                          (delay-variation acceleration error)
// The neighbour terms arrive in the neighbours' packets (AgentState), so each bound is a sum
// over the latest received states; mixed_feedback() accumulates those sums.
#pragma once

#include "firmware/control/mixed_feedback.hpp"

namespace antsm::control {

struct CompensatoryBounds {
  double self_delay = 0.0;          // B_sd
  double acceleration_error = 0.0;  // B_ae
  double time_varying = 0.0;        // B_tv
};

template <int K>
CompensatoryBounds compensatory_bounds(const FeedbackSignals<K>& f) {
  CompensatoryBounds b;
  b.self_delay = f.weight * f.self_rate_change_l1 + f.neighbour_rate_l1;
  b.acceleration_error = f.acceleration_error_bound;
  b.time_varying = f.neighbour_accel_l1 + b.acceleration_error;
  return b;
}

}  // namespace antsm::control
