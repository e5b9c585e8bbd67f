// The figures of a chapter-6 teleoperation run (the teleop kind, teleop_run.cpp).
#pragma once

#include "firmware/control/teleop/teleop_condition.hpp"
#include "sil/report/metrics.hpp"

#include <string>

namespace antsm::sil {

// Chapter 6 (a [teleop] run): the figures of Table 6.2 and Fig. 6.7.
struct TeleopResult {
  std::string scheme;  // antsm, ntsm, p_like
  std::string master;
  std::string slave;
  // Table 6.2: the components of x_s(t) - x_m(t) (true positions, same instant), pooled over
  // x, y and z in the metrics window, m; and per axis.
  BoxStats error;
  Vec3 error_mean_axis = Vec3::Zero();
  Vec3 error_rms_axis = Vec3::Zero();
  // How far the master moved: the standard deviation of x_m about its window mean, pooled
  // over the axes (the P-like pair, coupled joint to joint, moves less for the same operator).
  double master_motion_sd = 0.0;
  // The master's tracking of its impedance reference, x_m - x_r (n = 0 for P-like: none).
  BoxStats master_error;
  // Fig. 6.7: ||f_hat_e(t) - f_e(t)|| of the force the master feeds its reference (the
  // prediction (6.8) for ours, the delayed measurement for NTSM; none for P-like) against the
  // slave's true environment force at the same instant, over the metrics window, N.
  bool force_channel = false;
  BoxStats force_error;
  Vec3 force_true_final = Vec3::Zero();
  Vec3 force_master_final = Vec3::Zero();
  Vec3 environment_constant_final = Vec3::Zero();  // c_k of Theta_hat_e (ours)
  // Largest |tau_k| / tau_max_k of the torque each device received over the whole run.
  double master_torque_ratio = 0.0;
  double slave_torque_ratio = 0.0;
  // Compensatory bounds of the slave (ours) over the metrics window: largest B_sd, B_a.
  double self_delay_bound_max = 0.0;
  double acceleration_bound_max = 0.0;
  control::teleop::TeleopCondition condition{};  // (6.21) for the slave's gains
};

}  // namespace antsm::sil
