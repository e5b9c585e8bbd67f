// The sufficient condition (6.21) of Theorem 6.3, in its printed and its corrected direction,
// against the error bounds of its proof (C.15)-(C.17) evaluated directly.
#include "firmware/control/teleop/teleop_condition.hpp"

#include "tests/support/numeric.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace antsm::control::teleop {
namespace test_teleop_condition_local {

const math::NtsmExponent kAlpha = *math::NtsmExponent::from_ratio(7, 5);

TEST(TeleopCondition, ThesisGainsSatisfyThePrintedFormOnly) {
  // §6.3: alpha = 7/5, beta = 1, B_v = 0.25 m/s, T_bar = 0.3 s, "chosen to satisfy (6.21)".
  // By hand: (4^1.4)^(-2.5) = 4^(-3.5) = 1/128; 0.25 * 0.3^(-2.5) = 5.0715. The printed
  // "<" holds; the bounds of (C.15)-(C.17) say beta (4 B_v)^alpha = 1 m > T_bar B_v = 0.075 m,
  // so the corrected condition (E_p < 0) does not.
  const TeleopCondition c = teleop_condition(kAlpha, 1.0, 0.25, 0.3);
  ASSERT_TRUE(c.valid);
  EXPECT_NEAR(c.lhs, 1.0 / 128.0, 1e-15);
  EXPECT_NEAR(c.rhs, 0.25 / std::pow(0.3, 2.5), 1e-12);
  EXPECT_NEAR(c.rhs, 5.0715, 1e-4);
  EXPECT_TRUE(c.holds_as_printed);
  EXPECT_FALSE(c.mixed_feedback_better);
  EXPECT_NEAR(c.mixed_error_bound, 1.0, 1e-12);
  EXPECT_NEAR(c.phase_shift_error, 0.075, 1e-15);
  EXPECT_NEAR(c.max_velocity, std::pow(0.3 / std::pow(4.0, 1.4), 2.5), 1e-15);
}

TEST(TeleopCondition, ADeliberatelyBadSetForThePrintedForm) {
  // beta = 0.01: beta (4 B_v)^alpha = 0.01 m < 0.075 m, so mixed feedback is certified better
  // and the printed inequality (the opposite case) fails.
  const TeleopCondition c = teleop_condition(kAlpha, 0.01, 0.25, 0.3);
  ASSERT_TRUE(c.valid);
  EXPECT_FALSE(c.holds_as_printed);
  EXPECT_TRUE(c.mixed_feedback_better);
}

TEST(TeleopCondition, CorrectedFormIsTheSignOfTheProofsErrorBound) {
  // (C.17): E_p <= beta (4 B_v)^alpha - T_bar B_v. Over random gains, velocities and delays the
  // corrected (6.21) must say "better" exactly when that bound is negative, the printed one
  // exactly when it is positive, and B_v < max_velocity must agree too.
  test::Sampler s(621);
  int better = 0;
  for (int n = 0; n < 2000; ++n) {
    const int h = 2 + static_cast<int>(s.uniform(0.0, 6.0));
    const math::NtsmExponent alpha = *math::NtsmExponent::from_h(h);
    const double beta = std::pow(10.0, s.uniform(-3.0, 1.0));
    const double bv = std::pow(10.0, s.uniform(-5.0, 0.0));
    const double tbar = std::pow(10.0, s.uniform(-3.0, 0.0));
    const double a = alpha.alpha<double>();
    const double e_bound = beta * std::pow(4.0 * bv, a) - tbar * bv;
    if (std::abs(e_bound) < 1e-9 * tbar * bv) {
      continue;  // on the boundary rounding decides
    }
    const TeleopCondition c = teleop_condition(alpha, beta, bv, tbar);
    ASSERT_TRUE(c.valid);
    EXPECT_EQ(c.mixed_feedback_better, e_bound < 0.0);
    EXPECT_EQ(c.holds_as_printed, e_bound > 0.0);
    EXPECT_EQ(bv < c.max_velocity, e_bound < 0.0);
    better += c.mixed_feedback_better ? 1 : 0;
  }
  EXPECT_GT(better, 100);  // both outcomes were exercised
  EXPECT_LT(better, 1900);
}

TEST(TeleopCondition, InvalidArgumentsAreReported) {
  EXPECT_FALSE(teleop_condition(kAlpha, 0.0, 0.25, 0.3).valid);
  EXPECT_FALSE(teleop_condition(kAlpha, 1.0, -0.25, 0.3).valid);
  EXPECT_FALSE(teleop_condition(kAlpha, 1.0, 0.25, 0.0).valid);
  EXPECT_FALSE(teleop_condition(kAlpha, 1.0, std::numeric_limits<double>::quiet_NaN(), 0.3).valid);
  const TeleopCondition c = teleop_condition(kAlpha, 1.0, 0.25, 0.0);
  EXPECT_FALSE(c.holds_as_printed);
  EXPECT_FALSE(c.mixed_feedback_better);
}

}  // namespace test_teleop_condition_local
}  // namespace antsm::control::teleop
