// Remote environment of the slave (§6.1): the spring-damper of (6.3),
//   f_e = B_e x_dot + K_e x + C_e 1,
// optionally active only inside a half-space (a wall: n . x > offset), in which case x is
// measured from the wall. The force the environment exerts on the end effector is -f_e.
#pragma once

#include "firmware/math/types.hpp"

namespace antsm::sil {

struct EnvironmentSpec {
  bool enabled = false;
  Mat3 damping = Mat3::Zero();    // B_e, N s/m
  Mat3 stiffness = Mat3::Zero();  // K_e, N/m
  Vec3 constant = Vec3::Zero();   // C_e 1, N
  bool half_space = false;
  Vec3 normal = Vec3::UnitZ();  // unit normal pointing into the environment
  double offset = 0.0;          // wall at n . x = offset, m
};

// f_e of (6.3) at end-effector position x and velocity xd; zero outside the half-space.
inline Vec3 environment_force(const EnvironmentSpec& e, const Vec3& x, const Vec3& xd) {
  if (!e.enabled) {
    return Vec3::Zero();
  }
  if (e.half_space) {
    const double depth = e.normal.dot(x) - e.offset;
    if (depth <= 0.0) {
      return Vec3::Zero();
    }
    const Vec3 xn = depth * e.normal;
    return e.damping * xd + e.stiffness * xn + e.constant;
  }
  return e.damping * xd + e.stiffness * x + e.constant;
}

}  // namespace antsm::sil
