#include "firmware/model/phantom_omni.hpp"

#include "tests/support/arm_checks.hpp"

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include <numbers>

namespace antsm::model {
namespace test_phantom_omni_local {

TEST(PhantomOmni, ClosedFormFkEqualsBothDhForms) {
  const PhantomOmni omni;
  test::Sampler s(41);
  for (int k = 0; k < 200; ++k) {
    const Vec3 q = s.uniform<3>(-3.0, 3.0);
    const Pose closed = omni.forward_kinematics(q);
    const Pose homogeneous = fk_homogeneous<3>(omni.dh_table(), q);
    const Pose quaternion = fk_quaternion<3>(omni.dh_table(), q);
    EXPECT_LT((closed.p - homogeneous.p).norm(), 1e-14);
    EXPECT_LT((closed.p - quaternion.p).norm(), 1e-14);
    EXPECT_LT((closed.xi - math::canonical<double>(homogeneous.xi)).norm(), 1e-12);
    EXPECT_LT((closed.xi - quaternion.xi).norm(), 1e-12);
  }
}

TEST(PhantomOmni, Fk322AtAKnownPose) {
  // q = 0: arm stretched along x, r = l2 + l3, h = 0; R = [1 0 0; 0 0 -1; 0 1 0].
  const PhantomOmni omni;
  const Pose p = omni.forward_kinematics(Vec3::Zero());
  EXPECT_LT((p.p - Vec3(0.265, 0.0, 0.0)).norm(), 1e-15);
  Mat3 r;
  r << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  EXPECT_LT((math::rotation_matrix<double>(p.xi) - r).norm(), 1e-14);
}

TEST(PhantomOmni, Jacobian323EqualsDhAndNumericJacobians) {
  const PhantomOmni omni;
  test::Sampler s(42);
  for (int k = 0; k < 100; ++k) {
    const Vec3 q = s.uniform<3>(-3.0, 3.0);
    const auto j = omni.geometric_jacobian(q);
    EXPECT_LT((j - dh_geometric_jacobian<3>(omni.dh_table(), q)).norm(), 1e-14);
    EXPECT_LT((j - test::numeric_geometric_jacobian(omni, q)).norm(), 1e-8);
  }
}

TEST(PhantomOmni, JacobianDerivativeMatchesNumeric) {
  const PhantomOmni omni;
  test::Sampler s(43);
  const double h = 1e-6;
  for (int k = 0; k < 100; ++k) {
    const Vec3 q = s.uniform<3>(-3.0, 3.0);
    const Vec3 qd = s.uniform<3>(-2.0, 2.0);
    const PhantomOmni::Jacobian numeric =
        (omni.geometric_jacobian(q + h * qd) - omni.geometric_jacobian(q - h * qd)) / (2.0 * h);
    EXPECT_LT((omni.geometric_jacobian_derivative(q, qd) - numeric).norm(), 1e-8);
  }
}

TEST(PhantomOmni, InertiaIsSymmetricPositiveDefiniteOverTheJointRange) {
  const PhantomOmni omni;
  const auto l = omni.limits();
  constexpr int kGrid = 15;
  double min_eig = 1e9;
  for (int a = 0; a <= kGrid; ++a) {
    for (int b = 0; b <= kGrid; ++b) {
      const Vec3 q(0.0, l.position_min(1) + (l.position_max(1) - l.position_min(1)) * a / kGrid,
                   l.position_min(2) + (l.position_max(2) - l.position_min(2)) * b / kGrid);
      const Mat3 m = omni.inertia(q);
      EXPECT_LT((m - m.transpose()).norm(), 1e-18);
      min_eig = std::min(min_eig, Eigen::SelfAdjointEigenSolver<Mat3>(m).eigenvalues()(0));
    }
  }
  // Smallest eigenvalue is bounded away from zero (M depends on q2, q3 only).
  EXPECT_GT(min_eig, 1e-3);
}

TEST(PhantomOmni, CoriolisIsTheChristoffelForm) {
  const PhantomOmni omni;
  test::Sampler s(44);
  for (int k = 0; k < 100; ++k) {
    const Vec3 q = s.uniform<3>(-3.0, 3.0);
    const Vec3 qd = s.uniform<3>(-3.0, 3.0);
    const Mat3 c = omni.coriolis(q, qd);
    EXPECT_LT((c - test::christoffel_coriolis(omni, q, qd)).norm(), 1e-9);
    // Property: dM/dt - 2C is skew-symmetric.
    const Mat3 n = test::numeric_inertia_rate(omni, q, qd) - 2.0 * c;
    EXPECT_LT((n + n.transpose()).norm(), 1e-9);
  }
}

TEST(PhantomOmni, PrintedCoriolisFailsSkewSymmetry) {
  // The seed's a1 (theta4 cos(2q2+q3)) breaks the property; documented in phantom_omni.hpp.
  const PhantomOmni omni;
  const Vec3 q(0.2, 0.6, -1.0);
  const Vec3 qd(1.0, 0.5, -0.3);
  const Mat3 n = test::numeric_inertia_rate(omni, q, qd) - 2.0 * omni.coriolis_as_printed(q, qd);
  EXPECT_GT((n + n.transpose()).norm(), 1e-5);
  // Both forms agree where cos(2q2+q3) = sin(2q2+q3), i.e. 2 q2 + q3 = pi/4.
  const Vec3 q_eq(0.0, 0.5, std::numbers::pi / 4.0 - 1.0);
  EXPECT_LT((omni.coriolis(q_eq, qd) - omni.coriolis_as_printed(q_eq, qd)).norm(), 1e-15);
}

TEST(PhantomOmni, CombinedDynamicsTermsEqualTheSeparateOnes) {
  const PhantomOmni omni;
  test::Sampler s(47);
  for (int k = 0; k < 100; ++k) {
    const Vec3 q = s.uniform<3>(-3.0, 3.0);
    const Vec3 qd = s.uniform<3>(-3.0, 3.0);
    const DynamicsTerms<3> t = omni.dynamics(q, qd);
    EXPECT_LT((t.inertia - omni.inertia(q)).norm(), 1e-15);
    EXPECT_LT((t.coriolis_qd - omni.coriolis(q, qd) * qd).norm(), 1e-14);
    EXPECT_LT((t.gravity - omni.gravity(q)).norm(), 1e-15);
  }
}

TEST(PhantomOmni, GravityIsTheGradientOfThePotential) {
  const PhantomOmni omni;
  test::Sampler s(45);
  for (int k = 0; k < 100; ++k) {
    const Vec3 q = s.uniform<3>(-3.0, 3.0);
    const Vec3 g =
        test::numeric_gradient<3>([&](const Vec3& x) { return omni.potential_energy(x); }, q);
    EXPECT_LT((omni.gravity(q) - g).norm(), 1e-9);
  }
}

TEST(PhantomOmni, MeasuredAngleConversion324RoundTrips) {
  test::Sampler s(46);
  for (int k = 0; k < 50; ++k) {
    const Vec3 qo = s.uniform<3>(-2.0, 2.0);
    EXPECT_LT((omni_measured_from_model(omni_model_from_measured(qo)) - qo).norm(), 1e-15);
  }
  // Matrix form of (3.24).
  Mat3 a;
  a << -1, 0, 0, 0, 1, 0, 0, -1, 1;
  const Vec3 qo(0.3, 0.4, 0.9);
  EXPECT_LT((omni_model_from_measured(qo) - (a * qo - Vec3(0, 0, std::numbers::pi / 2))).norm(),
            1e-15);
}

TEST(PhantomOmni, Table34Limits) {
  const auto l = PhantomOmni().limits();
  EXPECT_EQ(l.torque_max, Vec3(0.30, 0.29, 0.20));
  EXPECT_EQ(l.static_friction, Vec3(0.0, 0.065, 0.028));
  EXPECT_DOUBLE_EQ(l.position_max(0), std::numbers::pi / 3.0);
  EXPECT_DOUBLE_EQ(l.position_min(2), -2.45);
}

}  // namespace test_phantom_omni_local
}  // namespace antsm::model
