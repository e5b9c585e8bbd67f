#include "firmware/math/quaternion.hpp"

#include "tests/support/numeric.hpp"

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include <cmath>

namespace antsm::math {
namespace test_quaternion_local {

Eigen::Quaterniond to_eigen(const Quatd& q) {
  return {q(0), q(1), q(2), q(3)};
}
Quatd from_eigen(const Eigen::Quaterniond& q) {
  return {q.w(), q.x(), q.y(), q.z()};
}

// Exact rotation by a constant base-frame angular velocity w over dt: xi(t+dt) = dq (x) xi.
Quatd rotate_in_base(const Quatd& xi, const Vec3& w, double dt) {
  const double angle = w.norm() * dt;
  const Vec3 axis = w.normalized();
  const Quatd dq = make_quat<double>(std::cos(0.5 * angle), std::sin(0.5 * angle) * axis);
  return quat_product<double>(dq, xi);
}

TEST(Quaternion, ProductMatchesEigen) {
  test::Sampler s(2);
  for (int k = 0; k < 200; ++k) {
    const Quatd a = s.unit_quaternion();
    const Quatd b = s.unit_quaternion();
    const Quatd ours = quat_product<double>(a, b);
    const Quatd eigen = from_eigen(to_eigen(a) * to_eigen(b));
    EXPECT_LT((ours - eigen).norm(), 1e-14);
  }
}

TEST(Quaternion, PropertiesThreeToFour) {
  test::Sampler s(3);
  const Quatd a = s.unit_quaternion();
  const Quatd b = s.unit_quaternion();
  const Quatd c = s.unit_quaternion();
  // Property 3.2: identity.
  EXPECT_LT((quat_product<double>(identity_quat<double>(), a) - a).norm(), 1e-15);
  EXPECT_LT((quat_product<double>(a, identity_quat<double>()) - a).norm(), 1e-15);
  // Property 3.3: norm of a product of unit quaternions is one, either order.
  EXPECT_NEAR(quat_product<double>(a, b).norm(), 1.0, 1e-14);
  EXPECT_NEAR(quat_product<double>(b, a).norm(), 1.0, 1e-14);
  // Property 3.4: associative and distributive over the sum.
  EXPECT_LT((quat_product<double>(quat_product<double>(a, b), c) -
             quat_product<double>(a, quat_product<double>(b, c)))
                .norm(),
            1e-14);
  EXPECT_LT((quat_product<double>(Quatd(a + b), c) -
             (quat_product<double>(a, c) + quat_product<double>(b, c)))
                .norm(),
            1e-14);
  // xi (x) xi* = xi^I.
  EXPECT_LT((quat_product<double>(a, conjugate<double>(a)) - identity_quat<double>()).norm(),
            1e-14);
}

TEST(Quaternion, ErrorEquals317ExpandedForm) {
  test::Sampler s(4);
  for (int k = 0; k < 100; ++k) {
    const Quatd x1 = s.unit_quaternion();
    const Quatd x2 = s.unit_quaternion();
    const Quatd e = quaternion_error<double>(x1, x2);
    EXPECT_LT((e - quat_product<double>(x1, conjugate<double>(x2))).norm(), 1e-14);
    // The error is the rotation taking xi2 to xi1: e (x) xi2 = xi1.
    EXPECT_LT((quat_product<double>(e, x2) - x1).norm(), 1e-14);
  }
}

TEST(Quaternion, RotationMatrixMatchesEigenNotTheSeedPrint) {
  test::Sampler s(5);
  for (int k = 0; k < 200; ++k) {
    const Quatd q = s.unit_quaternion();
    const Mat3 r = rotation_matrix<double>(q);
    EXPECT_LT((r - to_eigen(q).toRotationMatrix()).norm(), 1e-14);
    EXPECT_LT((r * r.transpose() - Mat3::Identity()).norm(), 1e-14);
    EXPECT_NEAR(r.determinant(), 1.0, 1e-14);
  }
  // The formula as printed in Property 3.5 is not a rotation (documents the correction).
  const Quatd q = s.unit_quaternion();
  const Vec3 e = eps(q);
  const Mat3 printed = (q(0) * q(0) + e.dot(e)) * Mat3::Identity() + 2.0 * q(0) * skew<double>(e) +
                       3.0 * e * e.transpose();
  EXPECT_GT((printed * printed.transpose() - Mat3::Identity()).norm(), 1e-3);
}

TEST(Quaternion, FromRotationRoundTripsEveryBranch) {
  test::Sampler s(6);
  for (int k = 0; k < 500; ++k) {
    const Quatd q = canonical<double>(s.unit_quaternion());
    const Quatd back = quat_from_rotation<double>(rotation_matrix<double>(q));
    EXPECT_LT((back - q).norm(), 1e-12) << "q = " << q.transpose();
  }
  // Half-turns about each axis exercise the non-trace branches.
  for (int axis = 0; axis < 3; ++axis) {
    Quatd q = Quatd::Zero();
    q(1 + axis) = 1.0;
    const Quatd back = quat_from_rotation<double>(rotation_matrix<double>(q));
    EXPECT_LT((back - q).norm(), 1e-14);
  }
}

TEST(Quaternion, AngularVelocity319MatchesFiniteDifferences) {
  test::Sampler s(7);
  const double dt = 1e-6;
  for (int k = 0; k < 50; ++k) {
    const Quatd xi = s.unit_quaternion();
    const Vec3 w = s.uniform<3>(-3.0, 3.0);
    const Quatd xi_dot = (rotate_in_base(xi, w, dt) - rotate_in_base(xi, w, -dt)) / (2.0 * dt);
    EXPECT_LT((angular_velocity<double>(xi, xi_dot) - w).norm(), 1e-8);
    EXPECT_LT((quaternion_rate<double>(xi, w) - xi_dot).norm(), 1e-8);
  }
}

TEST(Quaternion, HMatrixRowsAreOrthonormal) {
  // H H^T = I for a unit quaternion, which is why E^-1 = 1/2 H^T in (3.13).
  test::Sampler s(8);
  const Quatd q = s.unit_quaternion();
  const Mat<double, 3, 4> h = h_matrix<double>(q);
  EXPECT_LT((h * h.transpose() - Mat3::Identity()).norm(), 1e-14);
  EXPECT_LT((h * q).norm(), 1e-14);  // xi is in the kernel: the norm does not change.
}

TEST(Quaternion, ErrorRate318MatchesFiniteDifferences) {
  test::Sampler s(9);
  const double dt = 1e-6;
  for (int k = 0; k < 50; ++k) {
    const Quatd x1 = s.unit_quaternion();
    const Quatd x2 = s.unit_quaternion();
    const Vec3 w1 = s.uniform<3>(-2.0, 2.0);
    const Vec3 w2 = s.uniform<3>(-2.0, 2.0);
    const Quatd ep =
        quaternion_error<double>(rotate_in_base(x1, w1, dt), rotate_in_base(x2, w2, dt));
    const Quatd em =
        quaternion_error<double>(rotate_in_base(x1, w1, -dt), rotate_in_base(x2, w2, -dt));
    const Quatd numeric = (ep - em) / (2.0 * dt);
    const Quatd e = quaternion_error<double>(x1, x2);
    EXPECT_LT((quaternion_error_rate<double>(e, w1, w2) - numeric).norm(), 1e-8);
  }
}

TEST(Quaternion, ErrorRateAsPrintedIsWrong) {
  // (3.18) as printed has +S(e_eps) inside the bracket; it disagrees with differentiation.
  test::Sampler s(10);
  const Quatd e = quaternion_error<double>(s.unit_quaternion(), s.unit_quaternion());
  const Vec3 w1(0.4, -0.2, 0.9);
  const Vec3 w2(-0.3, 0.8, 0.1);
  const Vec3 ew = w2 - w1;
  const Mat3 se = skew<double>(eps(e));
  const Vec3 printed = -0.5 * (e(0) * Mat3::Identity() + se) * ew - se * w2;
  EXPECT_GT((printed - eps(quaternion_error_rate<double>(e, w1, w2))).norm(), 1e-3);
}

TEST(Quaternion, Lemma32SignAmbiguity) {
  test::Sampler s(11);
  const Quatd q = s.unit_quaternion();
  // q and -q are the same rotation...
  EXPECT_LT((rotation_matrix<double>(q) - rotation_matrix<double>(Quatd(-q))).norm(), 1e-15);
  // ...and the error between them is -xi^I, against +xi^I for identical quaternions.
  EXPECT_LT((quaternion_error<double>(q, q) - identity_quat<double>()).norm(), 1e-15);
  EXPECT_LT((quaternion_error<double>(q, Quatd(-q)) + identity_quat<double>()).norm(), 1e-15);
  // alignment_error, the (4.10) term, is zero for both.
  EXPECT_LT(alignment_error<double>(quaternion_error<double>(q, q)).norm(), 1e-15);
  EXPECT_LT(alignment_error<double>(quaternion_error<double>(q, Quatd(-q))).norm(), 1e-15);
  // and non-zero for a real misalignment.
  const Quatd other = quat_product<double>(Quatd(std::cos(0.1), std::sin(0.1), 0.0, 0.0), q);
  EXPECT_GT(alignment_error<double>(quaternion_error<double>(q, other)).norm(), 0.09);
  EXPECT_GE(canonical<double>(Quatd(-q))(0), 0.0);
}

TEST(Quaternion, NormalizeRejectsDegenerateInput) {
  Quatd q(0.0, 0.0, 0.0, 0.0);
  EXPECT_FALSE(normalize<double>(q));
  EXPECT_EQ(q, identity_quat<double>());
  q = Quatd(std::nan(""), 0.0, 0.0, 1.0);
  EXPECT_FALSE(normalize<double>(q));
  EXPECT_EQ(q, identity_quat<double>());
  q = Quatd(2.0, 0.0, 0.0, 0.0);
  EXPECT_TRUE(normalize<double>(q));
  EXPECT_EQ(q, identity_quat<double>());
}

TEST(Quaternion, SinglePrecisionAgreesWithDouble) {
  test::Sampler s(12);
  const Quatd a = s.unit_quaternion();
  const Quatd b = s.unit_quaternion();
  const Quat<float> af = a.cast<float>();
  const Quat<float> bf = b.cast<float>();
  EXPECT_LT((quat_product<float>(af, bf).cast<double>() - quat_product<double>(a, b)).norm(), 1e-6);
}

}  // namespace test_quaternion_local
}  // namespace antsm::math
