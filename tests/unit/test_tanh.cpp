#include "firmware/math/tanh.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace antsm::math {
namespace test_tanh_local {

TEST(Tanh, AbsoluteErrorAgainstStdTanh) {
  double worst = 0.0;
  for (int k = -400000; k <= 400000; ++k) {
    const double x = 1e-4 * k;  // [-40, 40] in 1e-4 steps
    worst = std::max(worst, std::fabs(tanh_abs_accurate(x) - std::tanh(x)));
  }
  EXPECT_LT(worst, 3e-16);
  for (double x : {1e-300, 1e-12, 1e-6, 0.3, 18.9, 19.6, 700.0}) {
    EXPECT_LT(std::fabs(tanh_abs_accurate(x) - std::tanh(x)), 3e-16) << x;
    EXPECT_EQ(tanh_abs_accurate(-x), -tanh_abs_accurate(x));
  }
}

TEST(Tanh, SpecialValues) {
  EXPECT_EQ(tanh_abs_accurate(0.0), 0.0);
  EXPECT_EQ(tanh_abs_accurate(std::numeric_limits<double>::infinity()), 1.0);
  EXPECT_EQ(tanh_abs_accurate(-std::numeric_limits<double>::infinity()), -1.0);
  EXPECT_TRUE(std::isnan(tanh_abs_accurate(std::numeric_limits<double>::quiet_NaN())));
}

}  // namespace test_tanh_local
}  // namespace antsm::math
