// Denavit-Hartenberg kinematics of an m-joint revolute chain (§3.2.1-§3.2.4):
// homogeneous transforms (3.3)-(3.4), the quaternion forward kinematics of Lemma 3.1
// (3.16), and the geometric Jacobian (3.5)-(3.8).
#pragma once

#include "firmware/math/quaternion.hpp"
#include "firmware/math/types.hpp"
#include "firmware/model/pose.hpp"

#include <array>
#include <cmath>

namespace antsm::model {

// One row of a D-H table: link length a, link twist alpha, link offset d; the joint angle
// is theta = q + theta_offset.
struct DhLink {
  double a = 0.0;
  double alpha = 0.0;
  double d = 0.0;
  double theta_offset = 0.0;
};

template <int N>
using DhTable = std::array<DhLink, static_cast<std::size_t>(N)>;

// Homogeneous transform T_i^{i-1} of (3.4).
// Seed typo: its (1,3) entry reads s(theta) c(alpha); the D-H transform
// Rz(theta) Tz(d) Tx(a) Rx(alpha) has s(theta) s(alpha) there (tested: R orthonormal and
// equal to the quaternion form of Lemma 3.1).
inline Mat4 dh_transform(const DhLink& l, double q) {
  const double th = q + l.theta_offset;
  const double ct = std::cos(th);
  const double st = std::sin(th);
  const double ca = std::cos(l.alpha);
  const double sa = std::sin(l.alpha);
  Mat4 t;
  t << ct, -st * ca, st * sa, l.a * ct,  //
      st, ct * ca, -ct * sa, l.a * st,   //
      0.0, sa, ca, l.d,                  //
      0.0, 0.0, 0.0, 1.0;
  return t;
}

template <int N>
using DhFrames = std::array<Mat4, static_cast<std::size_t>(N) + 1U>;

// T_k^0 for k = 0..N, products of (3.3); frames[0] is the identity (base frame).
template <int N>
DhFrames<N> dh_frames(const DhTable<N>& table, const Vec<double, N>& q) {
  DhFrames<N> frames;
  frames[0] = Mat4::Identity();
  for (int k = 0; k < N; ++k) {
    const auto i = static_cast<std::size_t>(k);
    frames[i + 1] = frames[i] * dh_transform(table[i], q(k));
  }
  return frames;
}

// End-effector pose from the homogeneous transforms (3.3); orientation converted from R.
template <int N>
Pose fk_homogeneous(const DhTable<N>& table, const Vec<double, N>& q) {
  const Mat4 t = dh_frames<N>(table, q).back();
  return {t.block<3, 1>(0, 3), math::quat_from_rotation<double>(t.block<3, 3>(0, 0))};
}

// Joint quaternion xi_k and extended position p_bar_k of Lemma 3.1 (3.16) (half angles).
inline Quatd dh_link_quaternion(const DhLink& l, double q) {
  const double th = 0.5 * (q + l.theta_offset);
  const double al = 0.5 * l.alpha;
  return {std::cos(th) * std::cos(al), std::cos(th) * std::sin(al), std::sin(th) * std::sin(al),
          std::sin(th) * std::cos(al)};
}

inline Quatd dh_link_position(const DhLink& l, double q) {
  const double th = q + l.theta_offset;
  return {0.0, l.a * std::cos(th), l.a * std::sin(th), l.d};
}

// Forward kinematics of Lemma 3.1:
//   xi(q)    = xi_1 (x) ... (x) xi_m
//   p_bar(q) = sum_k (xi_1 (x) ... (x) xi_{k-1}) (x) p_bar_k (x) (xi_1 (x) ... (x) xi_{k-1})*.
template <int N>
Pose fk_quaternion(const DhTable<N>& table, const Vec<double, N>& q) {
  Quatd orientation = math::identity_quat<double>();
  Quatd position = Quatd::Zero();
  for (int k = 0; k < N; ++k) {
    const DhLink& l = table[static_cast<std::size_t>(k)];
    const Quatd pk = dh_link_position(l, q(k));
    position += math::quat_product<double>(math::quat_product<double>(orientation, pk),
                                           math::conjugate<double>(orientation));
    orientation = math::quat_product<double>(orientation, dh_link_quaternion(l, q(k)));
  }
  return {position.tail<3>(), math::canonical<double>(orientation)};
}

// Geometric Jacobian (3.5)-(3.8) of a revolute chain: column i is
// [z_{i-1} x (p_e - p_{i-1}) ; z_{i-1}] with z and p read off T_{i-1}^0.
template <int N>
Mat<double, 6, N> dh_geometric_jacobian(const DhTable<N>& table, const Vec<double, N>& q) {
  const auto frames = dh_frames<N>(table, q);
  const Vec3 pe = frames.back().template block<3, 1>(0, 3);
  Mat<double, 6, N> j;
  for (int i = 0; i < N; ++i) {
    const Mat4& t = frames[static_cast<std::size_t>(i)];
    const Vec3 z = t.block<3, 1>(0, 2);
    const Vec3 p = t.block<3, 1>(0, 3);
    j.template block<3, 1>(0, i) = z.cross(pe - p);
    j.template block<3, 1>(3, i) = z;
  }
  return j;
}

}  // namespace antsm::model
