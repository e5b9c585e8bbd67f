// Grasp kinematics of the cooperative slaves (§7.2.2, Fig. 7.2), N grasping arms
// (index 0 the leader, 1..N-1 the followers), everything in the world frame:
//   (7.16)  p_i^d = p_O + R(xi_O) r_i
//   (7.17)  xi_i^d = xi_O (x) xi_i^O
//   (7.18)  x_dot_d = G^T x_O_dot,   (7.19)  G = [I_3 0_3 ... ; S(r_i^W) I_3 ...] in R^{6 x 6N}
//   (7.20)  p_Oi = p_i - R(xi_Oi) r_i,   (7.21)  xi_Oi = xi_i (x) (xi_i^O)^-1
//   (7.22)-(7.23)  x_i^j: neighbour j's pose mapped to the pose arm i must have, i.e. (7.16)-(7.17)
//                  of the object pose (7.20)-(7.21) seen from arm j
// with r_i the constant offset from the centre of mass O to grasp point i in the object frame,
// r_i^W = R(xi_O) r_i, and xi_i^O the constant orientation of grasp frame i in the object frame.
// Seed inconsistencies resolved (from R(a (x) b) = R(a) R(b), §3.2.4):
//  - r_i is defined in the text as "the CoM w.r.t. grasp point i", but (7.16) and the sign of
//    S(r_i) in (7.19) need the offset from O to the grasp point; that reading is used.
//  - (7.16), (7.20), (7.22) rotate r_i by R_i^O only; a frame fixed in the object needs R(xi_O)
//    (R_i^O alone is constant and ignores the object's rotation).
//  - (7.17), (7.21), (7.23) compose xi_O^i (x) xi_O; with xi_O^i the orientation of frame O in
//    frame i the world orientation of frame i is xi_O (x) (xi_O^i)^-1 = xi_O (x) xi_i^O.
// Velocities and accelerations follow by differentiating (7.16) for the rigid grasp:
//   p_i_dot = p_O_dot + w_O x r_i^W (the rows of G^T),  w_i = w_O,
//   p_i_ddot = p_O_ddot + w_O_dot x r_i^W + w_O x (w_O x r_i^W),  w_i_dot = w_O_dot.
#pragma once

#include "firmware/control/smms/task_motion.hpp"
#include "firmware/math/quaternion.hpp"
#include "firmware/math/skew.hpp"

#include <array>
#include <cmath>
#include <cstddef>

namespace antsm::control::smms {

template <int N>
struct GraspGeometry {
  static_assert(N >= 2, "cooperative manipulation needs at least two grasping arms");
  PerArm<Vec3, N> offset_m =
      filled<Vec3, N>(Vec3::Zero());  // r_i: O to grasp point i, object frame
  PerArm<Quatd, N> orientation =
      filled<Quatd, N>(math::identity_quat<double>());  // xi_i^O: grasp frame i in frame O

  const Vec3& offset(int i) const { return offset_m[static_cast<std::size_t>(i)]; }
  const Quatd& relative(int i) const { return orientation[static_cast<std::size_t>(i)]; }

  bool valid() const {
    for (int i = 0; i < N; ++i) {
      if (!offset(i).allFinite() || !relative(i).allFinite() ||
          std::abs(relative(i).norm() - 1.0) > 1e-9) {
        return false;
      }
    }
    return true;
  }
};

// r_i^W = R(xi_O) r_i for every arm: the offsets the grasp matrix (7.19) uses.
template <int N>
PerArm<Vec3, N> world_offsets(const GraspGeometry<N>& g, const Quatd& xi_o) {
  const Mat3 r = math::rotation_matrix<double>(xi_o);
  PerArm<Vec3, N> out = filled<Vec3, N>(Vec3::Zero());
  for (int i = 0; i < N; ++i) {
    out[static_cast<std::size_t>(i)] = r * g.offset(i);
  }
  return out;
}

// (7.19): G = [I_3 0_3 ... I_3 0_3 ; S(r_0^W) I_3 ... S(r_{N-1}^W) I_3].
template <int N>
Mat<double, 6, 6 * N> grasp_matrix(const PerArm<Vec3, N>& r_world) {
  Mat<double, 6, 6 * N> g = Mat<double, 6, 6 * N>::Zero();
  for (int i = 0; i < N; ++i) {
    g.template block<3, 3>(0, 6 * i).setIdentity();
    g.template block<3, 3>(3, 6 * i) = math::skew<double>(r_world[static_cast<std::size_t>(i)]);
    g.template block<3, 3>(3, 6 * i + 3).setIdentity();
  }
  return g;
}

namespace detail {

// A frame rigidly attached at world offset r to a body moving with x_b: (7.16), (7.18) and
// their derivative; the orientation is xi_b (x) xi_rel.
inline TaskMotion attached_motion(const TaskMotion& x_b, const Vec3& r, const Quatd& xi_rel) {
  const Vec3 w = x_b.twist.tail<3>();
  const Vec3 w_dot = x_b.accel.tail<3>();
  TaskMotion out;
  out.pose << x_b.position() + r, math::quat_product<double>(x_b.orientation(), xi_rel);
  out.twist << x_b.twist.head<3>() + w.cross(r), w;
  out.accel << x_b.accel.head<3>() + w_dot.cross(r) + w.cross(w.cross(r)), w_dot;
  return out;
}

}  // namespace detail

// (7.16)-(7.18): the motion grasp point i must have for the object motion x_O.
template <int N>
TaskMotion grasp_motion(const GraspGeometry<N>& g, int i, const TaskMotion& x_o) {
  const Vec3 r = math::rotation_matrix<double>(x_o.orientation()) * g.offset(i);
  return detail::attached_motion(x_o, r, g.relative(i));
}

// (7.20)-(7.21): the object motion x_Oi implied by arm i's measured end-effector motion.
template <int N>
TaskMotion object_motion_from_arm(const GraspGeometry<N>& g, int i, const TaskMotion& x_i) {
  const Quatd xi_o = math::quat_product<double>(x_i.orientation(),
                                                math::conjugate<double>(g.relative(i)));  // (7.21)
  const Vec3 r = math::rotation_matrix<double>(xi_o) * g.offset(i);
  return detail::attached_motion(x_i, -r, math::conjugate<double>(g.relative(i)));  // (7.20)
}

// (7.22)-(7.23): neighbour j's motion x_j mapped to the motion arm i must have.
template <int N>
TaskMotion neighbour_motion(const GraspGeometry<N>& g, int i, int j, const TaskMotion& x_j) {
  return grasp_motion<N>(g, i, object_motion_from_arm<N>(g, j, x_j));
}

}  // namespace antsm::control::smms
