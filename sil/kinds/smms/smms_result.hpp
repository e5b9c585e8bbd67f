// The figures of a chapter-7 single-master-multiple-slave run (the smms kind, smms_run.cpp).
#pragma once

#include "firmware/math/types.hpp"
#include "sil/report/metrics.hpp"

#include <string>

namespace antsm::sil {

// Chapter 7 (an [smms] run): the figures of §7.3. Windowed values are over the metrics window.
struct SmmsResult {
  std::string master;
  std::string leader;
  std::string follower;
  // Figs. 7.11-7.13: the allocation of Lemma 7.1 on the leader (world axes), mean over the
  // window: the object wrench h_O (7.15), each slave's allocated wrench [f; t], the
  // displacement Delta, the additional torque Delta x f_O and the sum of the allocated torques.
  Vec6 object_wrench_mean = Vec6::Zero();
  Vec6 leader_wrench_mean = Vec6::Zero();
  Vec6 follower_wrench_mean = Vec6::Zero();
  Vec3 displacement = Vec3::Zero();
  Vec3 additional_torque_mean = Vec3::Zero();
  Vec3 allocated_torque_mean = Vec3::Zero();  // t_0 + t_1
  double resultant_error_max = 0.0;           // max ||G h - h_O||, N or N m
  // Figs. 7.7-7.8: the internal wrench of the point contacts (consistent (7.37)), largest
  // |component| over the contacts per axis, window maximum; its norm's statistics; and (7.37)
  // as printed (element-wise squares), window maximum per axis.
  Vec3 internal_force_max = Vec3::Zero();
  Vec3 internal_torque_max = Vec3::Zero();
  BoxStats internal_force;   // max_i ||f_int,i|| per period, N
  BoxStats internal_torque;  // max_i ||t_int,i|| per period, N m
  Vec3 printed_force_max = Vec3::Zero();
  Vec3 printed_torque_max = Vec3::Zero();
  // The grasp squeeze: || (p_1 - p_0) - R(xi_O) (r_1 - r_0) || with the object pose from the
  // leader, window maximum, m; and the same at t = 0.
  double squeeze_max = 0.0;
  double squeeze_initial = 0.0;
  // Figs. 7.5-7.6: the master's end effector against its reference x_r of (7.3): the position
  // components pooled over x, y, z (m) and the orientation error e^a components (rad).
  BoxStats master_position_error;
  BoxStats master_orientation_error;
  // Figs. 7.9-7.10: the object (its pose from the leader's grasp, (7.20)-(7.21)) against its
  // desired pose, the master's pose delayed by T_m0 (Remark 7.2), and the follower's end
  // effector against its grasp of that pose (7.16)-(7.17).
  BoxStats object_position_error;
  BoxStats object_orientation_error;
  BoxStats follower_position_error;
  BoxStats follower_orientation_error;
  double master_convergence_s = 0.0;  // last time ||p_m - p_r|| exceeded 1 mm
  double object_convergence_s = 0.0;  // last time ||p_O - p_O^d|| exceeded 5 mm
  // Fig. 7.4: ||h_hat_0 - h_0|| of the force part the master predicts against the wrench the
  // leader applies at the same instant, over the window, N; and the final values.
  BoxStats force_prediction_error;
  // The same window: mean and standard deviation (pooled over x, y, z about each axis's mean)
  // of the measured force and of the prediction: the predictor smooths (Fig. 7.4).
  Vec3 measured_force_mean = Vec3::Zero();
  Vec3 predicted_force_mean = Vec3::Zero();
  double measured_force_sd = 0.0;
  double predicted_force_sd = 0.0;
  Vec6 leader_wrench_final = Vec6::Zero();
  Vec6 predicted_wrench_final = Vec6::Zero();
  // Largest |tau_k| / tau_max_k over the whole run, with each arm's own limit.
  double master_torque_ratio = 0.0;
  double leader_torque_ratio = 0.0;
  double follower_torque_ratio = 0.0;
  Vec3 slave_torque_limit = Vec3::Zero();  // the slaves' tau_max (N m)
};

}  // namespace antsm::sil
