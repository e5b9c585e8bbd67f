// Dynamics of the rigidly grasped object (§7.2.2), in the world frame:
//   (7.13)  M_O x_O_ddot + C_O x_O_dot + g_O = h_O
//   (7.14)  M_O = diag(m_O I_3, I_O),  C_O = diag(0_3, S(w_O) I_O),  g_O = [-m_O g; 0]
//   (7.15)  h_O = M_O x_m_ddot(t - T_m0) + C_O x_m_dot(t - T_m0) + g_O   (Remark 7.2: x_O = x_m
//           delayed)
// h_O is the wrench the grasping end effectors apply to the object at its centre of mass O.
// Seed typo corrected in (7.14): C_O prints w_O I_O, a 3-vector times a 3x3 matrix; Euler's
// equation I_O w_dot + w x (I_O w) gives S(w_O) I_O. g_O = [-m_O g; 0] is read with g the
// gravity acceleration vector (default [0 0 -9.81] m/s^2), so at rest h_O = [0 0 m_O 9.81; 0]:
// the grippers hold the weight up. I_O is given in the object frame and rotated to the world
// (I_W = R I_O R^T; the §7.3 value 0.5 I_3 is the same in every frame).
#pragma once

#include "firmware/control/smms/task_motion.hpp"
#include "firmware/math/quaternion.hpp"
#include "firmware/math/skew.hpp"

#include <cmath>

namespace antsm::control::smms {

struct ObjectParameters {
  double mass_kg = 0.45;                       // m_O (§7.3)
  Mat3 inertia_kgm2 = 0.5 * Mat3::Identity();  // I_O in the object frame (§7.3)
  Vec3 gravity_mps2 = Vec3(0.0, 0.0, -9.81);   // g, world frame

  bool valid() const {
    const bool symmetric = (inertia_kgm2 - inertia_kgm2.transpose()).cwiseAbs().maxCoeff() <=
                           1e-12 * inertia_kgm2.cwiseAbs().maxCoeff();
    return std::isfinite(mass_kg) && mass_kg > 0.0 && inertia_kgm2.allFinite() && symmetric &&
           gravity_mps2.allFinite();
  }
};

struct ObjectDynamicsTerms {
  Mat<double, 6, 6> inertia = Mat<double, 6, 6>::Identity();  // M_O
  Mat<double, 6, 6> coriolis = Mat<double, 6, 6>::Zero();     // C_O
  Vec6 gravity = Vec6::Zero();                                // g_O
};

// (7.14) at the object orientation xi_O and angular velocity w_O (world frame).
inline ObjectDynamicsTerms object_dynamics(const ObjectParameters& o, const Quatd& xi_o,
                                           const Vec3& w_o) {
  const Mat3 r = math::rotation_matrix<double>(xi_o);
  const Mat3 inertia_world = r * o.inertia_kgm2 * r.transpose();
  ObjectDynamicsTerms d;
  d.inertia.topLeftCorner<3, 3>() = o.mass_kg * Mat3::Identity();
  d.inertia.bottomRightCorner<3, 3>() = inertia_world;
  d.coriolis.bottomRightCorner<3, 3>() = math::skew<double>(w_o) * inertia_world;  // (7.14)
  d.gravity.head<3>() = -o.mass_kg * o.gravity_mps2;
  return d;
}

// (7.13), (7.15): the wrench needed to move the object along x_O (for (7.15), the delayed
// master motion). Non-finite motion gives a non-finite wrench; the allocation rejects it.
inline Vec6 object_wrench(const ObjectParameters& o, const TaskMotion& x_o) {
  const ObjectDynamicsTerms d = object_dynamics(o, x_o.orientation(), x_o.twist.tail<3>());
  return d.inertia * x_o.accel + d.coriolis * x_o.twist + d.gravity;
}

}  // namespace antsm::control::smms
