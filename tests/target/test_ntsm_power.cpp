// The NTSM powers of firmware/math/ntsm_power.hpp with newlib's libm: exact odd/odd
// exponents for negative arguments (no NaN, the thesis's Fig. 4.4(b) problem), the zero
// rule, NaN propagation; against repeated multiplication and fifth roots.
#include "firmware/math/ntsm_power.hpp"
#include "target_test.hpp"

#include <cmath>
#include <limits>

namespace {
using antsm::math::NtsmExponent;
}

TARGET_TEST(ntsm_power, only_odd_over_odd_ratios_are_accepted) {
  EXPECT_TRUE(NtsmExponent::from_ratio(7, 5).has_value());
  EXPECT_EQ(NtsmExponent::from_ratio(7, 5)->h(), 3);
  EXPECT_TRUE(!NtsmExponent::from_ratio(5, 4).has_value());
  EXPECT_TRUE(!NtsmExponent::from_ratio(3, 1).has_value());  // h = 1: alpha = 3 > 2
}

TARGET_TEST(ntsm_power, seven_fifths_against_fifth_root_of_seventh_power) {
  const NtsmExponent a = *NtsmExponent::from_ratio(7, 5);
  for (const double x : {0.02, 0.5, 1.0, 3.0, 17.0}) {
    const double x7 = x * x * x * x * x * x * x;
    const double expected = std::pow(x7, 0.2);
    EXPECT_NEAR(a.pow_alpha(x), expected, 1e-14 * expected);    // relative, a few roundings
    EXPECT_NEAR(a.pow_alpha(-x), -expected, 1e-14 * expected);  // odd/odd keeps the sign
  }
}

TARGET_TEST(ntsm_power, even_numerator_powers_are_nonnegative) {
  const NtsmExponent a = *NtsmExponent::from_ratio(7, 5);
  // alpha - 1 = 2/5: (-x)^(2/5) = |x|^(2/5)
  EXPECT_NEAR(a.pow_alpha_minus_one(-32.0), 4.0, 1e-13);
  EXPECT_NEAR(a.pow_alpha_minus_one(32.0), 4.0, 1e-13);
  // 2 - alpha = 3/5, odd/odd: (-32)^(3/5) = -8
  EXPECT_NEAR(a.pow_two_minus_alpha(-32.0), -8.0, 1e-13);
}

TARGET_TEST(ntsm_power, zero_rule_and_nan) {
  const NtsmExponent a = *NtsmExponent::from_ratio(7, 5);
  EXPECT_EQ(a.pow_one_minus_alpha(0.0) == 0.0, 1);  // the zero rule under (4.18)
  EXPECT_TRUE(std::isnan(a.pow_alpha(std::numeric_limits<double>::quiet_NaN())));
  EXPECT_TRUE(a.pow_alpha(std::numeric_limits<double>::infinity()) > 0.0);
}

TARGET_TEST(ntsm_power, single_precision) {
  const NtsmExponent a = *NtsmExponent::from_ratio(7, 5);
  EXPECT_NEAR(a.pow_alpha_minus_one(-32.0F), 4.0F, 4e-6F);  // a few float roundings of 4
  EXPECT_NEAR(a.pow_two_minus_alpha(-32.0F), -8.0F, 8e-6F);
}
