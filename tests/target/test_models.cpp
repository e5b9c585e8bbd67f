// The robot models on the target: the closed-form Omni kinematics against the generic D-H
// chain of Lemma 3.1, Jacobians against finite differences of the kinematics, and the
// dynamics' structural properties (M symmetric positive definite, G the gradient of the
// potential energy, qd^T (M_dot - 2 C) qd = 0 of Property 3.2).
#include "firmware/math/cholesky.hpp"
#include "firmware/model/dh.hpp"
#include "firmware/model/phantom_omni.hpp"
#include "firmware/model/two_link_planar.hpp"
#include "target_test.hpp"

namespace {

using namespace antsm;
using model::PhantomOmni;
using model::TwoLinkPlanar;

const Vec3 kPoses[] = {Vec3(0.1, 0.8, -1.2), Vec3(-0.7, 0.2, 0.4), Vec3(0.9, 1.3, -0.3)};

// Central difference, step h: truncation ~h^2 |p'''| ~ 1e-12, rounding ~1e-16 / h ~ 1e-10.
template <typename A>
double jacobian_fd_error(const A& arm, const typename A::JointVector& q) {
  constexpr double h = 1e-6;
  const auto j = arm.geometric_jacobian(q);
  double worst = 0.0;
  for (int i = 0; i < A::kDof; ++i) {
    typename A::JointVector dq = A::JointVector::Zero();
    dq(i) = h;
    const Vec3 fd = (arm.forward_kinematics(q + dq).p - arm.forward_kinematics(q - dq).p) / (2 * h);
    const double e = (fd - j.template block<3, 1>(0, i)).norm();
    worst = e > worst ? e : worst;
  }
  return worst;
}

}  // namespace

TARGET_TEST(phantom_omni, closed_form_fk_matches_dh_chain) {
  const PhantomOmni omni;
  for (const Vec3& q : kPoses) {
    const model::Pose a = omni.forward_kinematics(q);
    const model::Pose b = model::fk_quaternion(omni.dh_table(), q);
    EXPECT_NEAR((a.p - b.p).norm(), 0.0, 1e-12);  // metres; rounding of ~30 operations
  }
}

TARGET_TEST(phantom_omni, jacobian_matches_finite_difference) {
  const PhantomOmni omni;
  for (const Vec3& q : kPoses) {
    EXPECT_NEAR(jacobian_fd_error(omni, q), 0.0, 1e-8);
  }
}

TARGET_TEST(phantom_omni, inertia_symmetric_positive_definite) {
  const PhantomOmni omni;
  for (const Vec3& q : kPoses) {
    const Mat3 m = omni.inertia(q);
    EXPECT_NEAR((m - m.transpose()).norm(), 0.0, 1e-15);
    math::Cholesky<3> c(m);
    EXPECT_TRUE(c.ok());
  }
}

TARGET_TEST(phantom_omni, gravity_is_gradient_of_potential) {
  const PhantomOmni omni;
  constexpr double h = 1e-6;
  for (const Vec3& q : kPoses) {
    const Vec3 g = omni.gravity(q);
    for (int i = 0; i < 3; ++i) {
      Vec3 dq = Vec3::Zero();
      dq(i) = h;
      const double fd = (omni.potential_energy(q + dq) - omni.potential_energy(q - dq)) / (2 * h);
      EXPECT_NEAR(g(i), fd, 1e-8);  // N m; central difference as above
    }
  }
}

TARGET_TEST(phantom_omni, passivity_property) {
  const PhantomOmni omni;
  constexpr double h = 1e-6;
  const Vec3 qd(0.7, -0.4, 1.1);
  for (const Vec3& q : kPoses) {
    const Mat3 m_dot = (omni.inertia(q + h * qd) - omni.inertia(q - h * qd)) / (2 * h);
    const double r = qd.dot((m_dot - 2.0 * omni.coriolis(q, qd)) * qd);
    EXPECT_NEAR(r, 0.0, 1e-8);  // Property 3.2; finite-difference M_dot
  }
}

TARGET_TEST(two_link_planar, jacobian_and_inertia) {
  const TwoLinkPlanar arm;
  const Vec<double, 2> q(1.5, 2.0);
  EXPECT_NEAR(jacobian_fd_error(arm, q), 0.0, 1e-8);
  const Mat<double, 2, 2> m = arm.inertia(q);
  EXPECT_NEAR(m(0, 1) - m(1, 0), 0.0, 1e-15);
  EXPECT_TRUE(m.determinant() > 0.0);
}
