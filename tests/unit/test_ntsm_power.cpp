#include "firmware/math/ntsm_power.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace antsm::math {
namespace test_ntsm_power_local {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(NtsmExponent, AcceptsOnlyTheThesisForm) {
  EXPECT_TRUE(NtsmExponent::from_ratio(7, 5).has_value());    // h = 3, the thesis default
  EXPECT_TRUE(NtsmExponent::from_ratio(5, 3).has_value());    // h = 2
  EXPECT_TRUE(NtsmExponent::from_ratio(47, 45).has_value());  // h = 23 (Table 4.4)
  EXPECT_FALSE(NtsmExponent::from_ratio(3, 1).has_value());   // h = 1 gives alpha = 3 > 2
  EXPECT_FALSE(NtsmExponent::from_ratio(8, 6).has_value());   // even/even
  EXPECT_FALSE(NtsmExponent::from_ratio(9, 5).has_value());   // not (2h+1)/(2h-1)
  EXPECT_FALSE(NtsmExponent::from_ratio(7, -5).has_value());
  EXPECT_FALSE(NtsmExponent::from_h(1).has_value());
  const auto e = NtsmExponent::from_h(3);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->numerator(), 7);
  EXPECT_EQ(e->denominator(), 5);
  EXPECT_DOUBLE_EQ(e->alpha<double>(), 1.4);
}

TEST(NtsmExponent, SevenFifthsIsTheThesisDefault) {
  constexpr NtsmExponent e = NtsmExponent::seven_fifths();
  static_assert(e.numerator() == 7 && e.denominator() == 5);
  EXPECT_EQ(e.h(), NtsmExponent::from_ratio(7, 5)->h());
}

TEST(NtsmExponent, ExactValuesForNegativeArguments) {
  const auto e = *NtsmExponent::from_ratio(7, 5);
  const double x = -0.2;
  EXPECT_DOUBLE_EQ(e.pow_alpha(x), -std::pow(0.2, 1.4));
  EXPECT_DOUBLE_EQ(e.pow_two_minus_alpha(x), -std::pow(0.2, 0.6));
  EXPECT_DOUBLE_EQ(e.pow_alpha_minus_one(x), std::pow(0.2, 0.4));
  EXPECT_DOUBLE_EQ(e.pow_one_minus_alpha(x), std::pow(0.2, -0.4));
  // The real fifth root: (-32)^(1/5) = -2, so (-32)^(7/5) = -128 and (-32)^(2/5) = 4.
  EXPECT_NEAR(e.pow_alpha(-32.0), -128.0, 1e-12);
  EXPECT_NEAR(e.pow_alpha_minus_one(-32.0), 4.0, 1e-13);
  EXPECT_NEAR(e.pow_two_minus_alpha(-32.0), -8.0, 1e-13);
}

TEST(NtsmExponent, AlphaMinusOneIsNonNegativeForEveryH) {
  // Fig. 4.4(b): (-0.2)^(alpha-1) must not turn negative for any admissible h.
  for (int h = NtsmExponent::kMinH; h <= 40; ++h) {
    const auto e = *NtsmExponent::from_h(h);
    EXPECT_GT(e.pow_alpha_minus_one(-0.2), 0.0) << "h = " << h;
    EXPECT_LT(e.pow_alpha(-0.2), 0.0) << "h = " << h;
    EXPECT_LT(e.pow_two_minus_alpha(-0.2), 0.0) << "h = " << h;
  }
}

TEST(NtsmExponent, PowersComposeLikeRealPowers) {
  const auto e = *NtsmExponent::from_ratio(9, 7);
  for (double x : {-3.0, -0.7, -1e-3, 1e-3, 0.5, 2.0}) {
    // x^(2-a) x^(a-1) = x and x^a = x x^(a-1) and x^(1-a) x^(a-1) = 1.
    EXPECT_NEAR(e.pow_two_minus_alpha(x) * e.pow_alpha_minus_one(x), x,
                1e-14 * std::fabs(x) + 1e-15);
    EXPECT_NEAR(e.pow_alpha(x), x * e.pow_alpha_minus_one(x), 1e-14 * std::fabs(x));
    EXPECT_NEAR(e.pow_one_minus_alpha(x) * e.pow_alpha_minus_one(x), 1.0, 1e-14);
  }
}

TEST(NtsmExponent, ZeroRuleOf418) {
  const auto e = *NtsmExponent::from_ratio(7, 5);
  EXPECT_EQ(e.pow_one_minus_alpha(0.0), 0.0);
  EXPECT_EQ(e.pow_one_minus_alpha(-0.0), 0.0);
  EXPECT_EQ(e.pow_alpha(0.0), 0.0);
  EXPECT_EQ(e.pow_alpha_minus_one(0.0), 0.0);
  EXPECT_EQ(e.pow_two_minus_alpha(0.0), 0.0);
}

TEST(NtsmExponent, NonFiniteInputsHaveDefinedResults) {
  const auto e = *NtsmExponent::from_ratio(7, 5);
  EXPECT_TRUE(std::isnan(e.pow_alpha(kNan)));
  EXPECT_TRUE(std::isnan(e.pow_two_minus_alpha(kNan)));
  EXPECT_TRUE(std::isnan(e.pow_alpha_minus_one(kNan)));
  EXPECT_TRUE(std::isnan(e.pow_one_minus_alpha(kNan)));
  EXPECT_EQ(e.pow_alpha(-kInf), -kInf);
  EXPECT_EQ(e.pow_alpha(kInf), kInf);
  EXPECT_EQ(e.pow_alpha_minus_one(-kInf), kInf);
  EXPECT_EQ(e.pow_one_minus_alpha(-kInf), 0.0);
}

TEST(NtsmExponent, ElementWiseOnVectors) {
  const auto e = *NtsmExponent::from_ratio(7, 5);
  const Vec<double, 7> x = (Vec<double, 7>() << -2.0, -0.5, 0.0, 0.5, 2.0, -1e-6, 3.0).finished();
  const Vec<double, 7> y = e.pow_one_minus_alpha(x);
  for (int i = 0; i < 7; ++i) {
    EXPECT_EQ(y(i), e.pow_one_minus_alpha(x(i)));
    EXPECT_EQ(e.pow_alpha(x)(i), e.pow_alpha(x(i)));
  }
}

TEST(NtsmExponent, SinglePrecision) {
  const auto e = *NtsmExponent::from_ratio(7, 5);
  EXPECT_NEAR(e.pow_alpha(-0.2f), -std::pow(0.2f, 1.4f), 1e-7f);
  EXPECT_GT(e.pow_alpha_minus_one(-0.2f), 0.0f);
}

}  // namespace test_ntsm_power_local
}  // namespace antsm::math
