#include "firmware/control/logistic_gain.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace antsm::control {
namespace test_logistic_gain_local {

TEST(LogisticGain, Equation518) {
  // a + L / (1 + b^(-p (t - t_mid))): a at -inf, a + L/2 at t_mid, a + L at +inf.
  EXPECT_DOUBLE_EQ(logistic(1.0, 4.0, std::exp(1.0), 10.0, 0.5, 0.5), 3.0);
  EXPECT_NEAR(logistic(1.0, 4.0, std::exp(1.0), 10.0, 100.0, 0.5), 5.0, 1e-12);
  EXPECT_NEAR(logistic(1.0, 4.0, std::exp(1.0), 10.0, -100.0, 0.5), 1.0, 1e-12);
  // The base is a parameter: with base 1.1 the curve is ln(1.1) times as steep.
  const double t = 0.6;
  EXPECT_NEAR(logistic(0.0, 1.0, 1.1, 10.0, t, 0.5),
              1.0 / (1.0 + std::exp(-10.0 * std::log(1.1) * 0.1)), 1e-15);
}

TEST(LogisticGain, OverflowSafe) {
  // p = 1000 with base e at t = 0, t_sm = 10: exp(10000) would overflow; the limit is a.
  EXPECT_EQ(logistic(2.0, 5.0, std::exp(1.0), 1000.0, 0.0, 10.0), 2.0);
}

TEST(LogisticGain, FullLogistic519) {
  SwitchingGain g;
  g.kind = GainKind::kFullLogistic;
  g.kappa0 = 1.1;
  g.l1 = 2.0;
  g.l2 = 18.0;
  g.p = 1000.0;
  g.t_sm = 0.13;
  g.base = 1.1;
  EXPECT_NEAR(g.at(0.13), 1.1 + 1.0, 1e-12);  // midpoint of the first logistic
  EXPECT_NEAR(g.at(0.0), 1.1 + 2.0 / (1.0 + std::pow(1.1, 130.0)), 1e-12);
  // Just before 2 t_sm: kappa0 + L1 (almost); just after: the second logistic,
  // L2 / (1 + 1.1^(-1000 (t - 1.8 t_sm))), which at 2 t_sm is already near L2: the jump.
  EXPECT_NEAR(g.at(0.26), 1.1 + 2.0 / (1.0 + std::pow(1.1, -130.0)), 1e-9);
  EXPECT_NEAR(g.at(0.2600001), 18.0 / (1.0 + std::pow(1.1, -1000.0 * (0.2600001 - 0.234))), 1e-9);
  EXPECT_NEAR(g.at(5.0), 18.0, 1e-9);
}

TEST(LogisticGain, HalfLogistic520) {
  SwitchingGain g;
  g.kind = GainKind::kHalfLogistic;
  g.kappa0 = 1.1;
  g.l1 = 15.0;
  g.t_sm = 0.13;
  g.p = 1000.0;
  g.base = 1.1;
  EXPECT_NEAR(g.at(0.13), 1.1 + 7.5, 1e-12);
  EXPECT_EQ(g.at(0.2), 1.1 + 7.5);  // held at kappa0 + L1/2 after t_sm: continuous
  EXPECT_EQ(g.at(100.0), 1.1 + 7.5);
}

TEST(LogisticGain, ConstantByDefault) {
  SwitchingGain g;
  g.kappa0 = 6.0;
  EXPECT_EQ(g.at(0.0), 6.0);
  EXPECT_EQ(g.at(123.0), 6.0);
}

}  // namespace test_logistic_gain_local
}  // namespace antsm::control
