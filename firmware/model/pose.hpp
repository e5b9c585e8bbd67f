// End-effector pose x = [p^T xi^T]^T in R^7 (§4.2.2): translational position and unit
// quaternion orientation.
#pragma once

#include "firmware/math/types.hpp"

namespace antsm::model {

struct Pose {
  Vec3 p = Vec3::Zero();
  Quatd xi = Quatd(1.0, 0.0, 0.0, 0.0);

  Vec7 stacked() const {
    Vec7 x;
    x << p, xi;
    return x;
  }
  static Pose from_stacked(const Vec7& x) { return Pose{x.head<3>(), x.tail<4>()}; }
};

}  // namespace antsm::model
