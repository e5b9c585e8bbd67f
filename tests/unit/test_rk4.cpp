#include "firmware/math/rk4.hpp"

#include "firmware/math/types.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace antsm::math {
namespace test_rk4_local {

using V2 = Vec<double, 2>;

double oscillator_error(double h) {
  // x'' = -x from (1, 0): exact x(t) = cos t. Integrate to t = 10.
  const auto f = [](double, const V2& x) { return V2(x(1), -x(0)); };
  V2 x(1.0, 0.0);
  const int n = static_cast<int>(std::lround(10.0 / h));
  for (int k = 0; k < n; ++k) {
    x = rk4_step(f, k * h, x, h);
  }
  return std::hypot(x(0) - std::cos(10.0), x(1) + std::sin(10.0));
}

TEST(Rk4, FourthOrderConvergence) {
  const double e1 = oscillator_error(0.1);
  const double e2 = oscillator_error(0.05);
  // Halving h divides the global error by 2^4 = 16 for a fourth-order method.
  EXPECT_NEAR(e1 / e2, 16.0, 1.0);
  EXPECT_LT(e2, 1e-5);
}

TEST(Rk4, TimeDependentRightHandSide) {
  // x' = cos t, x(0) = 0 -> x = sin t; RK4 integrates it like Simpson's rule.
  const auto f = [](double t, const Vec<double, 1>&) { return Vec<double, 1>(std::cos(t)); };
  Vec<double, 1> x(0.0);
  const double h = 0.01;
  for (int k = 0; k < 100; ++k) {
    x = rk4_step(f, k * h, x, h);
  }
  EXPECT_NEAR(x(0), std::sin(1.0), 1e-11);
}

}  // namespace test_rk4_local
}  // namespace antsm::math
