// Internal wrench of the point-contact-with-friction model (7.37): the consistent spring form
// (zero for a common motion, positive for a squeeze, 1/2 K (d_0 - d_1) for two contacts,
// self-cancelling) and the printed form kept for comparison.
#include "firmware/control/smms/internal_wrench.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <limits>

namespace antsm::control::smms {
namespace test_smms_internal_wrench_local {

Vec7 pose(const Vec3& p, const Eigen::Quaterniond& q) {
  Vec7 x;
  x << p, q.w(), q.x(), q.y(), q.z();
  return x;
}

const Eigen::Quaterniond kTilt(Eigen::AngleAxisd(0.4, Vec3(0.3, 0.9, -0.2).normalized()));

PerArm<Vec7, 2> targets() {
  return {pose(Vec3(0.01, 0.1, 0.05), kTilt), pose(Vec3(-0.01, 0.1, 0.05), kTilt)};
}

TEST(SmmsInternalWrench, ZeroWhenBothGraspsMoveTogether) {
  // A common displacement (1 mm and 0.02 rad about z for both arms): the object moves with them,
  // nothing is squeezed (the printed sum form reports 1/2 150 (2 mm)^2 = 3e-4 on x instead).
  const PerArm<Vec7, 2> d = targets();
  const Eigen::Quaterniond turn(Eigen::AngleAxisd(0.02, Vec3::UnitZ()));
  PerArm<Vec7, 2> a{};
  for (std::size_t i = 0; i < 2; ++i) {
    const Eigen::Quaterniond q(d[i](3), d[i](4), d[i](5), d[i](6));
    a[i] = pose(Vec3(d[i].head<3>() + Vec3(1e-3, 0.0, 0.0)), turn * q);
  }
  const InternalWrench<2> h = internal_wrench<2>(ContactStiffness{}, a, d);
  ASSERT_TRUE(h.valid);
  EXPECT_LT(h.magnitude.norm(), 1e-12);
  EXPECT_NEAR(h.printed(0), 0.5 * 150.0 * 4e-6, 1e-12);
}

TEST(SmmsInternalWrench, SqueezeGivesHalfTheSpringForceOfTheRelativeDisplacement) {
  // The arms 1 mm closer together along x: d_0 - d_1 = (-2 mm, 0, 0), so each contact carries
  // 1/2 K_f 2 mm = 0.15 N, opposite in sign (sum zero); the printed sum form sees nothing.
  const PerArm<Vec7, 2> d = targets();
  PerArm<Vec7, 2> a = d;
  a[0](0) -= 1e-3;
  a[1](0) += 1e-3;
  const InternalWrench<2> h = internal_wrench<2>(ContactStiffness{}, a, d);
  ASSERT_TRUE(h.valid);
  EXPECT_NEAR(h.wrench[0](0), -0.15, 1e-12);
  EXPECT_NEAR(h.wrench[1](0), 0.15, 1e-12);
  EXPECT_NEAR(h.magnitude(0), 0.15, 1e-12);
  EXPECT_LT((h.wrench[0] + h.wrench[1]).norm(), 1e-15);
  EXPECT_LT(h.printed.head<3>().norm(), 1e-15);
}

TEST(SmmsInternalWrench, RelativeTwistGivesATorqueFromTheOrientationError) {
  // Arm 0 turned by +0.01 rad and arm 1 by -0.01 rad about world x: e^a = 1/2 sin(theta) n
  // (7.9), the mean is zero, so h_int,0 = 1/2 K_t (d_0 - d_1) = K_t 1/2 sin(0.01) about x.
  const PerArm<Vec7, 2> d = targets();
  PerArm<Vec7, 2> a = d;
  for (std::size_t i = 0; i < 2; ++i) {
    const double angle = i == 0 ? 0.01 : -0.01;
    const Eigen::Quaterniond q(Eigen::AngleAxisd(angle, Vec3::UnitX()));
    a[i] = pose(Vec3(d[i].head<3>()), q * kTilt);
  }
  const InternalWrench<2> h = internal_wrench<2>(ContactStiffness{}, a, d);
  ASSERT_TRUE(h.valid);
  EXPECT_NEAR(h.wrench[0](3), 10.0 * 0.5 * std::sin(0.01), 1e-12);
  EXPECT_NEAR(h.wrench[1](3), -10.0 * 0.5 * std::sin(0.01), 1e-12);
  EXPECT_LT(h.wrench[0].head<3>().norm(), 1e-15);
}

TEST(SmmsInternalWrench, ThreeContactsCancelAndNonFiniteIsInvalid) {
  PerArm<Vec7, 3> d{};
  d[0] = pose(Vec3(0.1, 0, 0), kTilt);
  d[1] = pose(Vec3(-0.05, 0.08, 0), kTilt);
  d[2] = pose(Vec3(-0.05, -0.08, 0), kTilt);
  PerArm<Vec7, 3> a = d;
  a[0](0) += 3e-3;
  a[2](1) -= 1e-3;
  const InternalWrench<3> h = internal_wrench<3>(ContactStiffness{}, a, d);
  ASSERT_TRUE(h.valid);
  EXPECT_LT((h.wrench[0] + h.wrench[1] + h.wrench[2]).norm(), 1e-14);
  EXPECT_NEAR(h.wrench[0](0), 150.0 * (3e-3 - 1e-3), 1e-12);  // d - mean: 3 mm - 1 mm
  a[1](4) = std::numeric_limits<double>::quiet_NaN();
  const InternalWrench<3> bad = internal_wrench<3>(ContactStiffness{}, a, d);
  EXPECT_FALSE(bad.valid);
  EXPECT_EQ(bad.magnitude, Vec6::Zero());
}

}  // namespace test_smms_internal_wrench_local
}  // namespace antsm::control::smms
