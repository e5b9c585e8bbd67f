// Plausibility bounds on a decoded, authenticated agent message: a key holder that is broken
// (a diverged estimator, a bit flip in RAM before the MAC) must not steer a neighbour's law
// with a state no arm can be in. Bounds are absolute values per component, in SI units, set
// per link from the scenario or the image (the defaults only catch the absurd). The quaternion
// of a pose is bounded by its unit norm (each component within +-quaternion).
#pragma once

#include "firmware/protocol/agent_messages.hpp"

#include <Eigen/Core>

namespace antsm::protocol {

struct PlausibilityBounds {
  double position_m = 10.0;        // |p| components of any position in the messages, m
  double velocity = 100.0;         // m/s, rad/s (rates, twists)
  double acceleration = 1.0e4;     // m/s^2, rad/s^2
  double force = 1.0e4;            // N, N m (measured forces, allocated wrenches)
  double joint_rad = 100.0;        // joint angles q
  double parameter = 1.0e9;        // estimator parameters, energy index, norms
  double quaternion = 1.0 + 1e-3;  // unit quaternion components, with rounding slack
};

namespace detail {

template <typename Derived>
bool within(const Eigen::MatrixBase<Derived>& m, double limit) {
  return (m.array().abs() <= limit).all();
}
inline bool within(double v, double limit) {
  return v <= limit && v >= -limit;
}

inline bool plausible_pose(const Vec7& pose, const PlausibilityBounds& b) {
  return within(pose.head<3>(), b.position_m) && within(pose.tail<4>(), b.quaternion);
}

inline bool plausible_state(const control::AgentState& s, const PlausibilityBounds& b) {
  return plausible_pose(s.pose, b) && within(s.pose_rate, b.velocity) &&
         within(s.pose_accel, b.acceleration) && within(s.theta_hat, b.parameter) &&
         within(s.regressor, b.parameter) && within(s.inertia_pinv_norm, b.parameter) &&
         within(s.energy_index, b.parameter);
}

inline bool plausible_motion(const control::smms::TaskMotion& m, const PlausibilityBounds& b) {
  return plausible_pose(m.pose, b) && within(m.twist, b.velocity) &&
         within(m.accel, b.acceleration);
}

template <int K>
bool plausible_environment(const control::teleop::EnvironmentPacket<K>& e,
                           const PlausibilityBounds& b) {
  return within(e.theta, b.parameter) && within(e.position, b.position_m) &&
         within(e.velocity, b.velocity);
}

}  // namespace detail

inline bool plausible(const StateMessage& m, const PlausibilityBounds& b) {
  return detail::plausible_state(m.state, b);
}
inline bool plausible(const TeleopMasterMessage& m, const PlausibilityBounds& b) {
  return detail::plausible_state(m.state, b) && detail::within(m.q, b.joint_rad);
}
inline bool plausible(const TeleopSlaveMessage& m, const PlausibilityBounds& b) {
  return detail::plausible_environment(m.environment, b) && detail::within(m.f_e, b.force) &&
         detail::within(m.q, b.joint_rad);
}
inline bool plausible(const SmmsMotionMessage& m, const PlausibilityBounds& b) {
  return detail::plausible_motion(m.motion, b);
}
inline bool plausible(const SmmsWrenchMessage& m, const PlausibilityBounds& b) {
  // X_0 is a pose-like vector of the object (6: position and orientation error).
  return detail::within(m.wrench.theta, b.parameter) &&
         detail::within(m.wrench.position, b.position_m) &&
         detail::within(m.wrench.velocity, b.velocity);
}
inline bool plausible(const SmmsForwardMessage& m, const PlausibilityBounds& b) {
  return detail::plausible_motion(m.leader, b) && detail::plausible_motion(m.target, b) &&
         detail::within(m.wrench, b.force);
}

}  // namespace antsm::protocol
