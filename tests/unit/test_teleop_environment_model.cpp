// Environment model (6.3)-(6.4) and its per-axis form, against direct evaluation.
#include "firmware/control/teleop/environment_model.hpp"

#include "tests/support/numeric.hpp"

#include <gtest/gtest.h>

namespace antsm::control::teleop {
namespace test_teleop_environment_model_local {

TEST(TeleopEnvironment, StackedFormEqualsTheSpringDamper) {
  // (6.4) Theta_e Phi_e must reproduce (6.3) B x_dot + K x + C 1 for coupled matrices.
  test::Sampler s(601);
  for (int n = 0; n < 20; ++n) {
    EnvironmentModel e;
    for (int c = 0; c < 3; ++c) {
      e.damping.col(c) = s.uniform<3>(-2.0, 2.0);
      e.stiffness.col(c) = s.uniform<3>(-50.0, 50.0);
      e.constant.col(c) = s.uniform<3>(-1.0, 1.0);
    }
    const Vec3 x = s.uniform<3>(-0.2, 0.2);
    const Vec3 v = s.uniform<3>(-0.5, 0.5);
    Vec3 by_hand;
    for (int i = 0; i < 3; ++i) {
      by_hand(i) = 0.0;
      for (int j = 0; j < 3; ++j) {
        by_hand(i) += e.damping(i, j) * v(j) + e.stiffness(i, j) * x(j) + e.constant(i, j);
      }
    }
    const Vec3 stacked = e.stacked() * environment_regressor(x, v);
    // Sums of 27 products of O(10) terms: rounding at 1e-13 is ample.
    EXPECT_LT((stacked - by_hand).norm(), 1e-12);
    EXPECT_LT((e.force(x, v) - by_hand).norm(), 1e-12);
  }
}

TEST(TeleopEnvironment, PerAxisFormOfADecoupledEnvironment) {
  // f_e = diag(b) x_dot + diag(k) (x - x_rest): row k of the axis parameters is [b_k, k_k,
  // -k_k x_rest,k] and Phi{k}^T Theta{k} reproduces each component exactly.
  const Vec3 b(0.5, 1.0, 2.0);
  const Vec3 k(100.0, 200.0, 300.0);
  const Vec3 rest(0.1, -0.05, 0.02);
  const EnvironmentModel e = EnvironmentModel::spring_damper(b, k, rest);
  ASSERT_TRUE(e.decoupled());
  const auto theta = axis_parameters(e);
  ASSERT_TRUE(theta.has_value());
  EXPECT_DOUBLE_EQ((*theta)(1, 0), 1.0);
  EXPECT_DOUBLE_EQ((*theta)(2, 1), 300.0);
  EXPECT_DOUBLE_EQ((*theta)(0, 2), -10.0);
  const Vec3 x(0.12, -0.01, 0.0);
  const Vec3 v(0.3, -0.2, 0.1);
  const Vec3 expected = b.cwiseProduct(v) + k.cwiseProduct(x - rest);
  EXPECT_LT((axis_force<3>(*theta, axis_regressor<3>(x, v)) - expected).norm(), 1e-13);
  EXPECT_LT((e.force(x, v) - expected).norm(), 1e-13);
}

TEST(TeleopEnvironment, StaticForceIsItsOwnOffset) {
  const Vec3 f(0.025, 0.040, 0.030);  // §6.3
  const EnvironmentModel e = EnvironmentModel::static_force(f);
  EXPECT_EQ(e.force(Vec3(0.3, 0.1, -0.2), Vec3(1.0, 2.0, 3.0)), f);
  const auto theta = axis_parameters(e);
  ASSERT_TRUE(theta.has_value());
  EXPECT_EQ(theta->col(2), f);
  EXPECT_EQ(Vec3(theta->col(1)), Vec3::Zero());
}

TEST(TeleopEnvironment, CoupledEnvironmentHasNoPerAxisForm) {
  EnvironmentModel e;
  e.stiffness(0, 1) = 5.0;
  EXPECT_FALSE(e.decoupled());
  EXPECT_FALSE(axis_parameters(e).has_value());
}

TEST(TeleopEnvironment, RegressorLayout) {
  const EnvironmentRegressor phi = environment_regressor(Vec3(1, 2, 3), Vec3(4, 5, 6));
  EXPECT_EQ(phi, (EnvironmentRegressor() << 4, 5, 6, 1, 2, 3, 1, 1, 1).finished());
  const AxisRegressor<3> a = axis_regressor<3>(Vec3(1, 2, 3), Vec3(4, 5, 6));
  EXPECT_EQ(Vec3(a.row(1).transpose()), Vec3(5, 2, 1));  // [x_dot_k, x_k, 1]
}

}  // namespace test_teleop_environment_model_local
}  // namespace antsm::control::teleop
