// Joint-space target impedance (7.3) of the master: q_r follows q_d at the rate M_r, a wrench
// deflects it by M_r^-1 C_r J^T (h_h - h_hat_0), and the task reference x_r, x_r_dot, x_r_ddot
// is consistent with q_r by forward kinematics (checked by finite differences).
#include "firmware/control/smms/joint_impedance.hpp"

#include "firmware/math/pseudo_inverse.hpp"
#include "firmware/model/phantom_omni.hpp"

#include "tests/support/law_fixtures.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace antsm::control::smms {
namespace test_smms_joint_impedance_local {

using model::PhantomOmni;
using Impedance = JointImpedance<PhantomOmni>;
using test::kControlPeriod;

Impedance::Config thesis_config() {
  Impedance::Config c;
  c.rate_gain = Vec3(15.0, 15.0, 21.0).asDiagonal();  // M_r of §7.3
  c.admittance = Mat3::Identity();                    // C_r of §7.3
  return c;
}

TEST(SmmsJointImpedance, CreateValidatesTheGains) {
  Impedance::Config c = thesis_config();
  EXPECT_TRUE(Impedance::create(PhantomOmni(), c, Vec3(0.0, 0.5, -1.0)).has_value());
  c.rate_gain(2, 2) = -1.0;  // not positive definite
  EXPECT_FALSE(Impedance::create(PhantomOmni(), c, Vec3::Zero()).has_value());
  c = thesis_config();
  c.rate_gain(0, 1) = 0.5;  // not symmetric
  EXPECT_FALSE(Impedance::create(PhantomOmni(), c, Vec3::Zero()).has_value());
  c = thesis_config();
  c.admittance(1, 1) = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(Impedance::create(PhantomOmni(), c, Vec3::Zero()).has_value());
}

TEST(SmmsJointImpedance, FollowsTheDesiredJointsAtTheRateGain) {
  // No wrench, constant q_d: q_r - q_d = exp(-M_r t) (q_r(0) - q_d); RK4 at 1 ms: 1e-9.
  auto imp = Impedance::create(PhantomOmni(), thesis_config(), Vec3(0.1, 0.4, -0.9));
  ASSERT_TRUE(imp.has_value());
  Impedance::Input in;
  in.q_d = Vec3(0.0, 0.6, -1.1);
  Impedance::Output out;
  for (int n = 0; n <= 100; ++n) {
    in.now = n * kControlPeriod;
    out = imp->step(in);
  }
  const Vec3 rates(15.0, 15.0, 21.0);
  const Vec3 start_error = Vec3(0.1, 0.4, -0.9) - in.q_d;
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(out.q_r(k) - in.q_d(k), std::exp(-rates(k) * 0.1) * start_error(k), 1e-9) << k;
    EXPECT_NEAR(out.qd_r(k), -rates(k) * (out.q_r(k) - in.q_d(k)), 1e-12) << k;
  }
}

TEST(SmmsJointImpedance, WrenchDeflectsTheReference) {
  // Constant h_h - h_hat: the fixed point of (7.3) satisfies M_r (q_r - q_d) = C_r J^T(q_r) w.
  // After 2 s (30 time constants) the residual is round-off: 1e-10.
  auto imp = Impedance::create(PhantomOmni(), thesis_config(), Vec3(0.0, 0.6, -1.1));
  ASSERT_TRUE(imp.has_value());
  Impedance::Input in;
  in.q_d = Vec3(0.0, 0.6, -1.1);
  in.h_h << 0.13, 0.07, 0.04, 0.0, 0.0, 0.0;
  in.h_hat << 0.0, 0.0, -0.05, 0.01, 0.0, 0.0;
  Impedance::Output out;
  for (int n = 0; n <= 2000; ++n) {
    in.now = n * kControlPeriod;
    out = imp->step(in);
  }
  const Vec3 residual = Vec3(15.0, 15.0, 21.0).asDiagonal() * (out.q_r - in.q_d) -
                        PhantomOmni().geometric_jacobian(out.q_r).transpose() * (in.h_h - in.h_hat);
  EXPECT_LT(residual.norm(), 1e-10);
  EXPECT_GT((out.q_r - in.q_d).norm(), 1e-3);  // really deflected
}

TEST(SmmsJointImpedance, TaskReferenceIsConsistentWithTheJointReference) {
  // A moving q_d (the §7.3 sinusoids, sped up) and a varying human wrench: x_r = FK(q_r), and
  // the twist and its rate agree with central differences of the output over +-1 ms (O(dt^2)
  // with |x_dddot| of order 1: 1e-5 on the twist, 1e-2 relative on the rate, which neglects
  // the wrench's own rate of 0.03 N/s here).
  auto imp = Impedance::create(PhantomOmni(), thesis_config(), Vec3(0.0, 0.6, -1.1));
  ASSERT_TRUE(imp.has_value());
  const auto input_at = [](TimeNs now) {
    const double t = to_seconds(now);
    Impedance::Input in;
    in.now = now;
    const Vec3 a(0.08, 0.02, -0.09);
    const Vec3 ph(0.0, 0.7, -1.0);
    const double w = 2.0;
    for (int k = 0; k < 3; ++k) {
      in.q_d(k) = Vec3(0.0, 0.6, -1.1)(k) + a(k) * std::sin(w * t + ph(k));
      in.qd_d(k) = a(k) * w * std::cos(w * t + ph(k));
      in.qdd_d(k) = -a(k) * w * w * std::sin(w * t + ph(k));
    }
    in.h_h << 0.03 * std::sin(t) + 0.1, 0.07, 0.04 * std::sin(t), 0.0, 0.0, 0.0;
    return in;
  };
  PerArm<Impedance::Output, 3> o{};
  for (int n = 0; n <= 1502; ++n) {
    const Impedance::Output out = imp->step(input_at(n * kControlPeriod));
    if (n >= 1500) {
      o[static_cast<std::size_t>(n - 1500)] = out;
    }
  }
  const PhantomOmni omni;
  EXPECT_LT((o[1].reference.pose - omni.forward_kinematics(o[1].q_r).stacked()).norm(), 1e-15);
  const double dt = to_seconds(kControlPeriod);
  const Vec3 p_rate = (o[2].reference.position() - o[0].reference.position()) / (2.0 * dt);
  EXPECT_LT((o[1].reference.twist.head<3>() - p_rate).norm(), 1e-5);
  const Vec6 accel_fd = (o[2].reference.twist - o[0].reference.twist) / (2.0 * dt);
  EXPECT_LT((o[1].reference.accel - accel_fd).norm(), 1e-2 * accel_fd.norm());
  EXPECT_GT(accel_fd.norm(), 1e-3);
}

TEST(SmmsJointImpedance, NonFiniteInputIsRejectedAndTheReferenceStaysFinite) {
  auto imp = Impedance::create(PhantomOmni(), thesis_config(), Vec3(0.0, 0.6, -1.1));
  ASSERT_TRUE(imp.has_value());
  Impedance::Input in;
  in.q_d = Vec3(0.0, 0.6, -1.1);
  imp->step(in);
  in.now = kControlPeriod;
  in.h_hat(2) = std::numeric_limits<double>::quiet_NaN();
  const Impedance::Output out = imp->step(in);
  EXPECT_EQ(out.status, StepStatus::kRejectedNonFinite);
  EXPECT_TRUE(out.q_r.allFinite() && out.reference.finite());
  in.now = 2 * kControlPeriod;
  in.h_hat.setZero();
  in.qd_d(0) = -std::numeric_limits<double>::infinity();
  EXPECT_EQ(imp->step(in).status, StepStatus::kRejectedNonFinite);
  EXPECT_EQ(imp->rejected(), 2U);
}

}  // namespace test_smms_joint_impedance_local
}  // namespace antsm::control::smms
