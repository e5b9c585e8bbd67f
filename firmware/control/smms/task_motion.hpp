// The motion of a frame in the full-pose task space of chapter 7 (§7.1): the pose
// x = [p; xi] in R^7 (position, unit quaternion [eta, eps]), the twist x_dot = [p_dot; w] in R^6
// and its rate x_ddot = [p_ddot; w_dot] in R^6, angular rates in the frame the pose is expressed
// in (the convention of (3.19)). Wrenches h = [f; t] in R^6 pair with the twist.
#pragma once

#include "firmware/control/joint_pd.hpp"
#include "firmware/math/types.hpp"

#include <array>
#include <cstddef>

namespace antsm::control::smms {

inline constexpr int kPoseDim = 6;  // twist, wrench and error dimension of chapter 7

// One value per grasping arm (index 0 the leader); N stays an int for Eigen's sizes.
template <typename T, int N>
using PerArm = std::array<T, static_cast<std::size_t>(N)>;

// An array of N copies of v (Eigen members of std::array are not zeroed by `{}`).
template <typename T, int N>
PerArm<T, N> filled(const T& v) {
  PerArm<T, N> a;
  a.fill(v);
  return a;
}

struct TaskMotion {
  Vec7 pose = (Vec7() << 0, 0, 0, 1, 0, 0, 0).finished();  // [p (m); xi]
  Vec6 twist = Vec6::Zero();                               // [p_dot (m/s); w (rad/s)]
  Vec6 accel = Vec6::Zero();                               // [p_ddot (m/s^2); w_dot (rad/s^2)]

  Vec3 position() const { return pose.head<3>(); }
  Quatd orientation() const { return pose.tail<4>(); }
  bool finite() const { return pose.allFinite() && twist.allFinite() && accel.allFinite(); }
};

// A motion received over the network: x(t - T) with the sender's time stamp and the weight
// a_ij (neighbour) or b_i (leader / target) of the feedback it enters.
struct MotionSample {
  double weight = 0.0;
  TaskMotion motion{};
  TimeNs sent = 0;
  bool valid = false;  // false until the first packet arrived
};

}  // namespace antsm::control::smms
