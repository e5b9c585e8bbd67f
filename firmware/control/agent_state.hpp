// What an agent publishes to its neighbours every period, and what a follower's control law
// receives: its own joint state plus the latest (delayed) states of its neighbours and, if
// b_i > 0, of the leader. Task-space quantities use the full pose x = [p; xi] in R^7 of
// §4.2.2 so the same packet serves the translational laws of chapters 4.3 and 5 and the
// full-pose law of §4.2. Fixed capacity: at most kMaxNeighbours neighbours per follower.
#pragma once

#include "firmware/math/types.hpp"

#include <array>
#include <cstdint>

namespace antsm::control {

inline constexpr int kMaxNeighbours = 8;

struct AgentState {
  Vec7 pose = (Vec7() << 0, 0, 0, 1, 0, 0, 0).finished();  // [p; xi]
  Vec7 pose_rate = Vec7::Zero();                           // [p_dot; xi_dot]
  Vec7 pose_accel = Vec7::Zero();  // [p_ddot; xi_ddot]: model-based estimate (5.8) or exact
  // Chapter 5: the sender's adaptive estimate Theta_hat, regressor Phi (3.29) and
  // ||M_bar^+||_1, from which a receiver forms the bound B_ae of (5.12).
  double theta_hat = 0.0;
  double regressor = 0.0;
  double inertia_pinv_norm = 0.0;
  // §4.3.3: the sender's mechanical energy index varpi in [0, 1] (4.35); 1 = nothing stored.
  double energy_index = 1.0;

  Vec3 position() const { return pose.head<3>(); }
  Vec3 velocity() const { return pose_rate.head<3>(); }
  Vec3 acceleration() const { return pose_accel.head<3>(); }
  Quatd orientation() const { return pose.tail<4>(); }
  Quatd orientation_rate() const { return pose_rate.tail<4>(); }
  Quatd orientation_accel() const { return pose_accel.tail<4>(); }
};

struct NeighbourSample {
  double weight = 0.0;  // a_ij (or b_i for the leader)
  AgentState state{};   // x_j(t - T_ij): the latest state received
  TimeNs sent = 0;      // sender time stamp of that state
  bool valid = false;   // false until the first packet arrived
};

template <int N>
struct FollowerInput {
  TimeNs now = 0;
  Vec<double, N> q = Vec<double, N>::Zero();
  Vec<double, N> qd = Vec<double, N>::Zero();
  std::array<NeighbourSample, kMaxNeighbours> neighbours{};
  int neighbour_count = 0;
  NeighbourSample leader{};  // weight b_i; weight 0 when not connected to the leader
};

}  // namespace antsm::control
