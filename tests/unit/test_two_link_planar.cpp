#include "firmware/model/two_link_planar.hpp"

#include "tests/support/arm_checks.hpp"

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

namespace antsm::model {
namespace test_two_link_planar_local {

using V2 = Vec<double, 2>;
using M2 = Mat<double, 2, 2>;

TEST(TwoLinkPlanar, Fk320EqualsBothDhForms) {
  const TwoLinkPlanar arm;
  test::Sampler s(51);
  for (int k = 0; k < 200; ++k) {
    const V2 q = s.uniform<2>(-3.0, 3.0);
    const Pose closed = arm.forward_kinematics(q);
    const Pose homogeneous = fk_homogeneous<2>(arm.dh_table(), q);
    const Pose quaternion = fk_quaternion<2>(arm.dh_table(), q);
    EXPECT_LT((closed.p - homogeneous.p).norm(), 1e-14);
    EXPECT_LT((closed.p - quaternion.p).norm(), 1e-14);
    EXPECT_LT((closed.xi - math::canonical<double>(homogeneous.xi)).norm(), 1e-12);
    EXPECT_LT((closed.xi - quaternion.xi).norm(), 1e-12);
    // Planar: z = 0 and eps1 = eps2 = 0 (§4.2.3).
    EXPECT_EQ(closed.p(2), 0.0);
    EXPECT_EQ(closed.xi(1), 0.0);
    EXPECT_EQ(closed.xi(2), 0.0);
  }
}

TEST(TwoLinkPlanar, Jacobian321EqualsDhAndNumericJacobians) {
  const TwoLinkPlanar arm;
  test::Sampler s(52);
  for (int k = 0; k < 100; ++k) {
    const V2 q = s.uniform<2>(-3.0, 3.0);
    const auto j = arm.geometric_jacobian(q);
    EXPECT_LT((j - dh_geometric_jacobian<2>(arm.dh_table(), q)).norm(), 1e-14);
    EXPECT_LT((j - test::numeric_geometric_jacobian(arm, q)).norm(), 1e-8);
  }
}

TEST(TwoLinkPlanar, JacobianDerivativeMatchesNumeric) {
  const TwoLinkPlanar arm;
  test::Sampler s(53);
  const double h = 1e-6;
  for (int k = 0; k < 100; ++k) {
    const V2 q = s.uniform<2>(-3.0, 3.0);
    const V2 qd = s.uniform<2>(-2.0, 2.0);
    const TwoLinkPlanar::Jacobian numeric =
        (arm.geometric_jacobian(q + h * qd) - arm.geometric_jacobian(q - h * qd)) / (2.0 * h);
    EXPECT_LT((arm.geometric_jacobian_derivative(q, qd) - numeric).norm(), 1e-8);
  }
}

TEST(TwoLinkPlanar, InertiaIsSymmetricPositiveDefinite) {
  const TwoLinkPlanar arm;
  for (int k = 0; k <= 72; ++k) {
    const V2 q(0.0, -3.14159 + k * 6.28318 / 72);
    const M2 m = arm.inertia(q);
    EXPECT_EQ(m(0, 1), m(1, 0));
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<M2>(m).eigenvalues()(0), 1.0);
  }
}

TEST(TwoLinkPlanar, SeedCoriolisIsTheChristoffelForm) {
  const TwoLinkPlanar arm;
  test::Sampler s(54);
  for (int k = 0; k < 100; ++k) {
    const V2 q = s.uniform<2>(-3.0, 3.0);
    const V2 qd = s.uniform<2>(-3.0, 3.0);
    const M2 c = arm.coriolis(q, qd);
    EXPECT_LT((c - test::christoffel_coriolis(arm, q, qd)).norm(), 1e-8);
    const M2 n = test::numeric_inertia_rate(arm, q, qd) - 2.0 * c;
    EXPECT_LT((n + n.transpose()).norm(), 1e-8);
  }
}

TEST(TwoLinkPlanar, GravityIsTheGradientOfThePotential) {
  const TwoLinkPlanar arm;
  test::Sampler s(55);
  for (int k = 0; k < 100; ++k) {
    const V2 q = s.uniform<2>(-3.0, 3.0);
    const V2 g = test::numeric_gradient<2>([&](const V2& x) { return arm.potential_energy(x); }, q);
    EXPECT_LT((arm.gravity(q) - g).norm(), 1e-8);
  }
}

}  // namespace test_two_link_planar_local
}  // namespace antsm::model
