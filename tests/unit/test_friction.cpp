#include "firmware/model/friction.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace antsm::model {
namespace test_friction_local {

TEST(Friction, Equation327ByHand) {
  const FrictionCoefficients c = kThesisFriction;  // (3, 6, 1, 2, 4, 1)
  const double v = 0.25;
  const double expected = 3.0 * (std::tanh(1.5) - std::tanh(0.25)) + 2.0 * std::tanh(1.0) + 0.25;
  EXPECT_NEAR(friction_torque(c, v), expected, 2e-15);
  EXPECT_EQ(friction_torque(c, 0.0), 0.0);
}

TEST(Friction, OddAndDissipative) {
  const FrictionCoefficients c = kThesisFriction;
  for (int k = -200; k <= 200; ++k) {
    const double v = 0.01 * k;
    EXPECT_NEAR(friction_torque(c, -v), -friction_torque(c, v), 1e-15);
    // With gamma2 > gamma3 the Stribeck term has the sign of v: friction never adds energy.
    EXPECT_GE(v * friction_torque(c, v), 0.0);
  }
}

TEST(Friction, HighSpeedLimitIsCoulombPlusViscous) {
  const FrictionCoefficients c = kThesisFriction;
  // tanh terms saturate: tau -> gamma4 + gamma6 v (Stribeck difference -> 0).
  EXPECT_NEAR(friction_torque(c, 20.0), 2.0 + 20.0, 1e-9);
}

TEST(Friction, ElementWiseOnJointVectors) {
  const FrictionCoefficients c = kThesisFriction;
  const Vec3 qd(-0.3, 0.0, 1.1);
  const Vec3 tau = friction_torque<3>(c, qd);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(tau(i), friction_torque(c, qd(i)));
  }
}

TEST(Friction, ThesisTaskSpaceFormIsJacobianWeighted) {
  // tau_f = J^T J phi(qd), equal to phi for an orthonormal J.
  const FrictionCoefficients c = kThesisFriction;
  const Vec3 qd(0.4, -0.2, 0.1);
  Mat3 j;
  j << 0.1, 0.02, 0.0, -0.03, 0.12, 0.05, 0.0, 0.2, 0.13;
  const Vec3 tau = thesis_friction_torque<3>(c, j, qd);
  EXPECT_LT((tau - j.transpose() * j * friction_torque<3>(c, qd)).norm(), 1e-15);
  EXPECT_LT((thesis_friction_torque<3>(c, Mat3::Identity().eval(), qd) - friction_torque<3>(c, qd))
                .norm(),
            1e-15);
}

}  // namespace test_friction_local
}  // namespace antsm::model
