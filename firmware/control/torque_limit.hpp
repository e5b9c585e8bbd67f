// Joint torque clipping to the device limits (Table 3.4), used by every control law before
// a command leaves the controller.
#pragma once

#include "firmware/math/types.hpp"

namespace antsm::control {

// Clips tau element-wise to [-limit, limit]; returns true if any element was clipped.
template <int N>
bool clip_torque(Vec<double, N>& tau, const Vec<double, N>& limit) {
  bool clipped = false;
  for (int k = 0; k < N; ++k) {
    if (tau(k) > limit(k)) {
      tau(k) = limit(k);
      clipped = true;
    } else if (tau(k) < -limit(k)) {
      tau(k) = -limit(k);
      clipped = true;
    }
  }
  return clipped;
}

}  // namespace antsm::control
