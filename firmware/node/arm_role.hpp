// What the arm-controller node runs once per control period: a law role. Every role of the
// thesis is one of these (firmware/node/roles/): a consensus follower (chapters 4-5), the
// teleoperation master or slave (chapter 6), the SMMS master, leader or follower (chapter 7).
// The node hands it the joint state its boards reported for the period and sends the torque
// it returns; what else a role needs (its neighbours' packets, a force sensor, the operator's
// handle) the composition root gives it through the role's own inputs before the step. The
// role is a template parameter of the node: chosen at composition time, no virtual call and
// no heap on the 1 kHz path.
#pragma once

#include "firmware/math/types.hpp"

#include <concepts>

namespace antsm::node {

template <int N>
struct JointSample {
  TimeNs now = 0;                              // the instant the state was sampled (SYNC)
  Vec<double, N> q = Vec<double, N>::Zero();   // rad
  Vec<double, N> qd = Vec<double, N>::Zero();  // rad/s
};

template <typename R, int N>
concept ArmRole = requires(R& role, const JointSample<N>& s) {
  { role.step(s) } -> std::convertible_to<Vec<double, N>>;
};

}  // namespace antsm::node
