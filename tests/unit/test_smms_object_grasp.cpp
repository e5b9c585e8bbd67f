// Object dynamics (7.13)-(7.15) and grasp kinematics (7.16)-(7.23): the grasp matrix against the
// resultant of contact wrenches built from first principles, the desired grasp motions against
// finite differences of the rigid-body pose, and the object pose recovered from every arm.
#include "firmware/control/smms/base_frame.hpp"
#include "firmware/control/smms/grasp.hpp"
#include "firmware/control/smms/object_dynamics.hpp"

#include "tests/support/numeric.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>

namespace antsm::control::smms {
namespace test_smms_object_grasp_local {

Quatd unit(const Vec4& v) {
  return v.normalized();
}

// A rotating, translating object: p(t), xi(t) from a constant angular velocity about a fixed
// axis composed with a time-varying one, so w and w_dot are both non-zero.
TaskMotion object_at(double t) {
  const Eigen::AngleAxisd a(0.3 + 0.5 * t + 0.2 * t * t, Vec3(0.2, -0.5, 0.8).normalized());
  const Eigen::Quaterniond q(a);
  TaskMotion x;
  x.pose << 0.1 + 0.02 * t, -0.05 * t * t, 0.2 + 0.01 * std::sin(t), q.w(), q.x(), q.y(), q.z();
  const Vec3 n = Vec3(0.2, -0.5, 0.8).normalized();
  x.twist << 0.02, -0.1 * t, 0.01 * std::cos(t), (0.5 + 0.4 * t) * n;
  x.accel << 0.0, -0.1, -0.01 * std::sin(t), 0.4 * n;
  return x;
}

GraspGeometry<2> two_arm_grasp() {
  GraspGeometry<2> g;
  g.offset_m[0] = Vec3(0.05, 0.01, -0.02);
  g.offset_m[1] = Vec3(-0.04, 0.0, 0.03);
  g.orientation[0] = unit(Vec4(0.9, 0.1, -0.3, 0.2));
  g.orientation[1] = unit(Vec4(0.2, 0.7, 0.1, -0.4));
  return g;
}

TEST(SmmsObjectDynamics, StaticHoldCarriesTheWeight) {
  // (7.15) at rest: the grippers push up with m_O g = 0.45 * 9.81 = 4.4145 N (the §7.3 "about
  // 4.4 N" z-force), no torque, whatever the orientation.
  const ObjectParameters o;
  TaskMotion x;
  x.pose.tail<4>() = unit(Vec4(0.3, -0.2, 0.9, 0.1));
  const Vec6 h = object_wrench(o, x);
  EXPECT_NEAR(h(2), 0.45 * 9.81, 1e-12);
  EXPECT_NEAR(h.head<2>().norm() + h.tail<3>().norm(), 0.0, 1e-12);
}

TEST(SmmsObjectDynamics, NewtonEulerOfAnAnisotropicBody) {
  // Independent route: h = [m (p_ddot - g); d/dt (I_W w)], the rate of angular momentum by a
  // central difference of I_W(t) w(t) along object_at(). Difference error O(h^2) ~ 1e-9.
  ObjectParameters o;
  o.inertia_kgm2 = Vec3(0.2, 0.5, 0.9).asDiagonal();
  o.inertia_kgm2(0, 1) = o.inertia_kgm2(1, 0) = 0.05;
  const double t = 0.7;
  const double h = 1e-5;
  const auto momentum = [&](double s) {
    const TaskMotion x = object_at(s);
    const Mat3 r = math::rotation_matrix<double>(x.orientation());
    return Vec3(r * o.inertia_kgm2 * r.transpose() * x.twist.tail<3>());
  };
  const TaskMotion x = object_at(t);
  // object_at's w(t) = (0.5 + 0.4 t) n about a fixed axis n: the quaternion rate matches it.
  Vec6 expected;
  expected << o.mass_kg * (x.accel.head<3>() - o.gravity_mps2),
      (momentum(t + h) - momentum(t - h)) / (2.0 * h);
  const Vec6 got = object_wrench(o, x);
  EXPECT_LT((got - expected).norm(), 1e-7);
  EXPECT_GT(got.tail<3>().norm(), 0.1);  // the torque is not trivially zero
}

TEST(SmmsObjectDynamics, ParameterValidation) {
  ObjectParameters o;
  EXPECT_TRUE(o.valid());
  o.mass_kg = 0.0;
  EXPECT_FALSE(o.valid());
  o.mass_kg = 1.0;
  o.inertia_kgm2(0, 2) = 0.1;  // not symmetric
  EXPECT_FALSE(o.valid());
}

TEST(SmmsGrasp, GraspMatrixIsTheResultantOfTheContactWrenches) {
  // Independent construction: contact i applies f_i at p_i = p_O + r_i^W and a couple t_i; about
  // O the resultant is F = sum f_i, T = sum (t_i + (p_i - p_O) x f_i).
  test::Sampler rng(7);
  std::array<Vec3, 3> r{};
  Vec<double, 18> h;
  for (int i = 0; i < 3; ++i) {
    r[static_cast<std::size_t>(i)] = rng.uniform<3>(-0.2, 0.2);
    h.segment<6>(6 * i) = rng.uniform<6>(-3.0, 3.0);
  }
  Vec6 expected = Vec6::Zero();
  for (int i = 0; i < 3; ++i) {
    const Vec3 f = h.segment<3>(6 * i);
    expected.head<3>() += f;
    expected.tail<3>() += h.segment<3>(6 * i + 3) + r[static_cast<std::size_t>(i)].cross(f);
  }
  const Mat<double, 6, 18> g = grasp_matrix<3>(r);
  EXPECT_LT((g * h - expected).norm(), 1e-12);
}

TEST(SmmsGrasp, DesiredGraspMotionIsTheRigidBodyMotion) {
  // (7.16)-(7.18): the pose of grasp i, its twist equal to the G^T rows, and its rate, against
  // central differences of the pose (7.16)-(7.17) along the object trajectory (O(h^2) = 1e-8).
  const GraspGeometry<2> g = two_arm_grasp();
  const double t = 1.1;
  const double h = 1e-4;
  const TaskMotion x_o = object_at(t);
  const Mat<double, 6, 12> gm = grasp_matrix<2>(world_offsets<2>(g, x_o.orientation()));
  const Vec<double, 12> stacked = gm.transpose() * x_o.twist;  // (7.18)
  for (int i = 0; i < 2; ++i) {
    const TaskMotion xi = grasp_motion<2>(g, i, x_o);
    const TaskMotion xp = grasp_motion<2>(g, i, object_at(t + h));
    const TaskMotion xm = grasp_motion<2>(g, i, object_at(t - h));
    const Vec3 p_rate = (xp.position() - xm.position()) / (2.0 * h);
    const Quatd xi_rate = (xp.orientation() - xm.orientation()) / (2.0 * h);
    EXPECT_LT((xi.twist.head<3>() - p_rate).norm(), 1e-7) << i;
    EXPECT_LT(
        (xi.twist.tail<3>() - math::angular_velocity<double>(xi.orientation(), xi_rate)).norm(),
        1e-7)
        << i;
    EXPECT_LT((xi.twist - stacked.segment<6>(6 * i)).norm(), 1e-12) << i;
    // The world orientation of the grasp frame: R_O R_i^O.
    const Mat3 r_expected = math::rotation_matrix<double>(x_o.orientation()) *
                            math::rotation_matrix<double>(g.relative(i));
    EXPECT_LT((math::rotation_matrix<double>(xi.orientation()) - r_expected).norm(), 1e-12);
    const Vec6 accel_fd = (xp.twist - xm.twist) / (2.0 * h);
    EXPECT_LT((xi.accel - accel_fd).norm(), 1e-6) << i;
  }
}

TEST(SmmsGrasp, ObjectPoseFromEveryArmAgreesForARigidGrasp) {
  // (7.20)-(7.21): arms on their targets all report the same object motion, x_Oi = x_O.
  const GraspGeometry<2> g = two_arm_grasp();
  const TaskMotion x_o = object_at(0.4);
  for (int i = 0; i < 2; ++i) {
    const TaskMotion back = object_motion_from_arm<2>(g, i, grasp_motion<2>(g, i, x_o));
    EXPECT_LT((back.position() - x_o.position()).norm(), 1e-12) << i;
    // Same rotation (the quaternion may come back with either sign).
    EXPECT_NEAR(std::abs(back.orientation().dot(x_o.orientation())), 1.0, 1e-12) << i;
    EXPECT_LT((back.twist - x_o.twist).norm(), 1e-12) << i;
    EXPECT_LT((back.accel - x_o.accel).norm(), 1e-12) << i;
  }
  // An arm off its target by 1 mm reports an object off by the same 1 mm.
  TaskMotion off = grasp_motion<2>(g, 1, x_o);
  off.pose(0) += 1e-3;
  EXPECT_NEAR((object_motion_from_arm<2>(g, 1, off).position() - x_o.position()).norm(), 1e-3,
              1e-12);
}

TEST(SmmsGrasp, NeighbourMotionIsWhereThisArmMustBe) {
  // (7.22)-(7.23): arm 1's motion mapped to arm 0 is arm 0's own target, for the rigid grasp.
  const GraspGeometry<2> g = two_arm_grasp();
  const TaskMotion x_o = object_at(2.0);
  const TaskMotion x0 = grasp_motion<2>(g, 0, x_o);
  const TaskMotion mapped = neighbour_motion<2>(g, 0, 1, grasp_motion<2>(g, 1, x_o));
  EXPECT_LT((mapped.position() - x0.position()).norm(), 1e-12);
  EXPECT_NEAR(std::abs(mapped.orientation().dot(x0.orientation())), 1.0, 1e-12);
  EXPECT_LT((mapped.twist - x0.twist).norm(), 1e-12);
  EXPECT_LT((mapped.accel - x0.accel).norm(), 1e-12);
}

TEST(SmmsGrasp, GeometryValidation) {
  GraspGeometry<2> g = two_arm_grasp();
  EXPECT_TRUE(g.valid());
  g.orientation[1] = Quatd(1.0, 1.0, 0.0, 0.0);  // not unit
  EXPECT_FALSE(g.valid());
  g = two_arm_grasp();
  g.offset_m[0](2) = std::nan("");
  EXPECT_FALSE(g.valid());
}

TEST(SmmsBaseFrame, WorldAndLocalAreInverse) {
  BaseFrame b;
  b.origin_m = Vec3(0.3, -0.1, 0.05);
  b.orientation = unit(Vec4(0.8, 0.0, 0.0, 0.6));  // a yaw of about 74 degrees
  const TaskMotion local = object_at(0.9);
  const TaskMotion back = b.to_local(b.to_world(local));
  EXPECT_LT((back.pose - local.pose).norm(), 1e-12);
  EXPECT_LT((back.twist - local.twist).norm(), 1e-12);
  EXPECT_LT((back.accel - local.accel).norm(), 1e-12);
  // The world position is o + R p (a yaw: z unchanged).
  const TaskMotion w = b.to_world(local);
  EXPECT_NEAR(w.pose(2), 0.05 + local.pose(2), 1e-12);
  EXPECT_NEAR((w.position() - b.origin_m).norm(), local.position().norm(), 1e-12);
  Vec6 h;
  h << 1.0, 2.0, 3.0, 0.1, 0.2, 0.3;
  EXPECT_NEAR(b.wrench_to_local(h).head<3>().norm(), h.head<3>().norm(), 1e-12);
}

}  // namespace test_smms_object_grasp_local
}  // namespace antsm::control::smms
