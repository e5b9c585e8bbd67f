#include "firmware/model/dh.hpp"

#include "tests/support/numeric.hpp"

#include <Eigen/Geometry>

#include <gtest/gtest.h>

#include <numbers>

namespace antsm::model {
namespace test_dh_local {

// A generic 6-joint chain with non-trivial a, alpha, d and offsets.
DhTable<6> random_table(test::Sampler& s) {
  DhTable<6> t;
  for (auto& l : t) {
    l = DhLink{s.uniform(-0.5, 0.5), s.uniform(-3.0, 3.0), s.uniform(-0.5, 0.5),
               s.uniform(-1.0, 1.0)};
  }
  return t;
}

TEST(Dh, TransformHasAnOrthonormalRotation) {
  test::Sampler s(31);
  for (int k = 0; k < 100; ++k) {
    const DhLink l{s.uniform(-1, 1), s.uniform(-3, 3), s.uniform(-1, 1), 0.0};
    const Mat4 t = dh_transform(l, s.uniform(-3, 3));
    const Mat3 r = t.block<3, 3>(0, 0);
    EXPECT_LT((r * r.transpose() - Mat3::Identity()).norm(), 1e-14);
    EXPECT_NEAR(r.determinant(), 1.0, 1e-14);
  }
}

TEST(Dh, TransformEqualsRzTzTxRx) {
  const DhLink l{0.3, 0.7, -0.2, 0.1};
  const double q = 0.9;
  const double th = q + l.theta_offset;
  Mat4 rz = Mat4::Identity();
  rz.block<3, 3>(0, 0) = Eigen::AngleAxisd(th, Vec3::UnitZ()).toRotationMatrix();
  Mat4 tz = Mat4::Identity();
  tz(2, 3) = l.d;
  Mat4 tx = Mat4::Identity();
  tx(0, 3) = l.a;
  Mat4 rx = Mat4::Identity();
  rx.block<3, 3>(0, 0) = Eigen::AngleAxisd(l.alpha, Vec3::UnitX()).toRotationMatrix();
  EXPECT_LT((dh_transform(l, q) - rz * tz * tx * rx).norm(), 1e-14);
}

TEST(Dh, Lemma31QuaternionFkEqualsHomogeneousFk) {
  test::Sampler s(32);
  for (int k = 0; k < 100; ++k) {
    const DhTable<6> table = random_table(s);
    const Vec<double, 6> q = s.uniform<6>(-3.0, 3.0);
    const Pose a = fk_homogeneous<6>(table, q);
    const Pose b = fk_quaternion<6>(table, q);
    EXPECT_LT((a.p - b.p).norm(), 1e-13);
    EXPECT_LT((math::canonical<double>(a.xi) - math::canonical<double>(b.xi)).norm(), 1e-12);
    EXPECT_NEAR(b.xi.norm(), 1.0, 1e-14);
  }
}

TEST(Dh, GeometricJacobianMatchesDifferentiatedFk) {
  test::Sampler s(33);
  const double h = 1e-6;
  for (int k = 0; k < 30; ++k) {
    const DhTable<6> table = random_table(s);
    const Vec<double, 6> q = s.uniform<6>(-3.0, 3.0);
    const Mat<double, 6, 6> j = dh_geometric_jacobian<6>(table, q);
    for (int i = 0; i < 6; ++i) {
      Vec<double, 6> dq = Vec<double, 6>::Zero();
      dq(i) = h;
      const Pose p = fk_quaternion<6>(table, Vec<double, 6>(q + dq));
      const Pose m = fk_quaternion<6>(table, Vec<double, 6>(q - dq));
      const Vec3 v = (p.p - m.p) / (2.0 * h);
      Quatd xp = p.xi;
      Quatd xm = m.xi;
      const Quatd x0 = fk_quaternion<6>(table, q).xi;
      if (xp.dot(x0) < 0)
        xp = -xp;
      if (xm.dot(x0) < 0)
        xm = -xm;
      const Vec3 w = math::angular_velocity<double>(x0, Quatd((xp - xm) / (2.0 * h)));
      EXPECT_LT((j.block<3, 1>(0, i) - v).norm(), 1e-8);
      EXPECT_LT((j.block<3, 1>(3, i) - w).norm(), 1e-8);
    }
  }
}

}  // namespace test_dh_local
}  // namespace antsm::model
