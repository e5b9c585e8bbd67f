// Quaternion algebra of firmware/math/quaternion.hpp on the target FPU, against identities
// that hold exactly in real arithmetic; tolerances are a few units of rounding of the type
// (double: 2.2e-16, float: 1.2e-7) times the number of operations.
#include "firmware/math/quaternion.hpp"
#include "target_test.hpp"

namespace {

using namespace antsm;
using namespace antsm::math;

template <typename S>
Quat<S> unit(S a, S b, S c, S d) {
  Quat<S> q(a, b, c, d);
  normalize(q);
  return q;
}

}  // namespace

TARGET_TEST(quaternion, product_with_conjugate_is_identity) {
  const Quatd q = unit(0.3, -0.5, 0.7, 0.1);
  const Quatd e = quat_product(q, conjugate(q));
  EXPECT_NEAR(e(0), 1.0, 1e-15);  // |q| = 1 to rounding
  EXPECT_NEAR(e.tail<3>().norm(), 0.0, 1e-15);
}

TARGET_TEST(quaternion, rotation_matrix_is_orthonormal) {
  const Mat3 r = rotation_matrix(unit(0.9, 0.2, -0.3, 0.25));
  EXPECT_NEAR((r.transpose() * r - Mat3::Identity()).norm(), 0.0, 1e-14);
  EXPECT_NEAR(r.determinant(), 1.0, 1e-14);
}

TARGET_TEST(quaternion, product_composes_rotations) {
  const Quatd a = unit(0.9, 0.2, -0.3, 0.25);
  const Quatd b = unit(-0.1, 0.8, 0.4, -0.2);
  const Mat3 lhs = rotation_matrix(quat_product(a, b));
  const Mat3 rhs = rotation_matrix(a) * rotation_matrix(b);
  EXPECT_NEAR((lhs - rhs).norm(), 0.0, 1e-14);
}

TARGET_TEST(quaternion, from_rotation_round_trip_every_branch) {
  // One quaternion per branch of the trace test (trace largest, then each diagonal term).
  const Quatd cases[] = {unit(0.9, 0.1, 0.2, 0.3), unit(0.1, 0.9, 0.2, 0.3),
                         unit(0.1, 0.2, 0.9, 0.3), unit(0.1, 0.2, 0.3, 0.9)};
  for (const Quatd& q : cases) {
    const Quatd back = quat_from_rotation(rotation_matrix(q));
    const double sign = back.dot(q) < 0 ? -1.0 : 1.0;  // q and -q are the same rotation
    EXPECT_NEAR((sign * back - q).norm(), 0.0, 1e-14);
  }
}

TARGET_TEST(quaternion, rate_and_angular_velocity_are_inverse) {
  const Quatd xi = unit(0.6, -0.2, 0.5, 0.3);
  const Vec3 w(0.4, -1.1, 0.7);
  const Vec3 back = angular_velocity(xi, quaternion_rate(xi, w));
  EXPECT_NEAR((back - w).norm(), 0.0, 1e-14);
}

TARGET_TEST(quaternion, single_precision_on_the_fpu) {
  const Quat<float> a = unit(0.9F, 0.2F, -0.3F, 0.25F);
  const Quat<float> b = unit(-0.1F, 0.8F, 0.4F, -0.2F);
  const Mat<float, 3, 3> r = rotation_matrix(quat_product(a, b));
  const Mat<float, 3, 3> rr = rotation_matrix(a) * rotation_matrix(b);
  EXPECT_NEAR((r.transpose() * r - Mat<float, 3, 3>::Identity()).norm(), 0.0, 2e-6);
  EXPECT_NEAR((r - rr).norm(), 0.0, 2e-6);  // ~20 float roundings
}
