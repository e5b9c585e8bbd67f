// Model-independent references for the arm models: Christoffel symbols of M, dM/dt, and
// FK derivatives, all by central differences of the model's own M(q) and FK.
#pragma once

#include "firmware/math/quaternion.hpp"
#include "firmware/model/arm_model.hpp"

#include "tests/support/numeric.hpp"

#include <array>
#include <cstddef>

namespace antsm::test {

template <model::ArmModel A>
typename A::JointMatrix numeric_inertia_rate(const A& arm, const typename A::JointVector& q,
                                             const typename A::JointVector& qd, double h = 1e-6) {
  return (arm.inertia(q + h * qd) - arm.inertia(q - h * qd)) / (2.0 * h);
}

// C_ij = sum_k 1/2 (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i) qd_k.
template <model::ArmModel A>
typename A::JointMatrix christoffel_coriolis(const A& arm, const typename A::JointVector& q,
                                             const typename A::JointVector& qd, double h = 1e-6) {
  constexpr int n = A::kDof;
  std::array<typename A::JointMatrix, static_cast<std::size_t>(n)> dm;
  for (int k = 0; k < n; ++k) {
    typename A::JointVector e = A::JointVector::Zero();
    e(k) = h;
    dm[static_cast<std::size_t>(k)] = (arm.inertia(q + e) - arm.inertia(q - e)) / (2.0 * h);
  }
  typename A::JointMatrix c = A::JointMatrix::Zero();
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      for (int k = 0; k < n; ++k) {
        const auto ui = static_cast<std::size_t>(i);
        const auto uj = static_cast<std::size_t>(j);
        const auto uk = static_cast<std::size_t>(k);
        c(i, j) += 0.5 * (dm[uk](i, j) + dm[uj](i, k) - dm[ui](j, k)) * qd(k);
      }
    }
  }
  return c;
}

template <model::ArmModel A>
Vec3 numeric_position_rate(const A& arm, const typename A::JointVector& q,
                           const typename A::JointVector& qd, double h = 1e-6) {
  return (arm.forward_kinematics(q + h * qd).p - arm.forward_kinematics(q - h * qd).p) / (2.0 * h);
}

// Base-frame angular velocity from the FK orientation rate, w = 2 H(xi) xi_dot (3.19). The
// two samples are sign-aligned first (Lemma 3.2) so a canonicalisation flip cannot fake a rate.
template <model::ArmModel A>
Vec3 numeric_angular_velocity(const A& arm, const typename A::JointVector& q,
                              const typename A::JointVector& qd, double h = 1e-6) {
  const Quatd x0 = arm.forward_kinematics(q).xi;
  Quatd xp = arm.forward_kinematics(q + h * qd).xi;
  Quatd xm = arm.forward_kinematics(q - h * qd).xi;
  if (xp.dot(x0) < 0.0)
    xp = -xp;
  if (xm.dot(x0) < 0.0)
    xm = -xm;
  return math::angular_velocity<double>(x0, Quatd((xp - xm) / (2.0 * h)));
}

template <model::ArmModel A>
Mat<double, 6, A::kDof> numeric_geometric_jacobian(const A& arm, const typename A::JointVector& q) {
  Mat<double, 6, A::kDof> j;
  for (int i = 0; i < A::kDof; ++i) {
    typename A::JointVector e = A::JointVector::Zero();
    e(i) = 1.0;
    j.template block<3, 1>(0, i) = numeric_position_rate(arm, q, e);
    j.template block<3, 1>(3, i) = numeric_angular_velocity(arm, q, e);
  }
  return j;
}

}  // namespace antsm::test
