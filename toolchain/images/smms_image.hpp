// What the two SMMS slave images share (arm_controller_smms_leader.cpp, _follower.cpp): the
// cooperation of §7.3 placed for the start pose, a light object whose share each slave
// carries, and the gains of §7.3.
#pragma once

#include "arm_image.hpp"
#include "firmware/control/smms/cooperation.hpp"

namespace antsm::image {

// The placement pose: the master's joint angles at which each slave, with the same angles,
// holds its grasp exactly (control::smms::Cooperation::place).
inline Vec3 placement() {
  return {-0.3, 0.3, -0.8};
}

inline control::smms::Cooperation cooperation() {
  control::smms::Cooperation c;
  c.object.mass_kg = 0.05;  // a light object: Table 3.4's drives hold its share
  c.place(model::PhantomOmni().forward_kinematics(placement()).stacked().tail<4>(),
          {Vec3(0.0, -0.01, 0.0), Vec3(0.0, 0.01, 0.0)});
  return c;
}

// A slave's share of the object's weight, applied to the object (+z, world axes).
inline Vec6 weight_share(const control::smms::Cooperation& c, int i) {
  Vec6 h = Vec6::Zero();
  h(2) = c.payload(i) * -c.object.gravity_mps2.z();
  return h;
}

template <typename Config>
Config smms_gains() {
  Config c;  // alpha = 7/5, beta = 1, kappa = 13 (§7.3), Theta_hat capped as in ch7-smms
  c.kappa.kappa0 = 13.0;
  c.switching.kind = control::SwitchingKind::kSaturation;
  c.switching.delta = 0.01;
  c.theta_max = 0.001;
  return c;
}

// The end effector's distance from its grasp of the object at the placement pose, in the
// slave's base axes (its base is a translation of the world's).
inline double grasp_error(const Plant& plant) {
  return (plant.position() - plant.arm.forward_kinematics(placement()).p).norm();
}

}  // namespace antsm::image
