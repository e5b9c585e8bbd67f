#include "firmware/math/low_pass_filter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace antsm::math {
namespace test_low_pass_filter_local {

using Filter1 = LowPassFilter<double, 1>;
using V1 = Vec<double, 1>;

TEST(LowPassFilter, RejectsInvalidParameters) {
  EXPECT_FALSE(Filter1::make(0.0, 1e-3).has_value());
  EXPECT_FALSE(Filter1::make(0.09, 0.0).has_value());
  EXPECT_FALSE(Filter1::make(-0.09, 1e-3).has_value());
  EXPECT_FALSE(Filter1::make(std::nan(""), 1e-3).has_value());
  EXPECT_TRUE(Filter1::make(kThesisFilterTimeConstant_s, 1e-3).has_value());
}

TEST(LowPassFilter, StepResponseIsExactAtSampleInstants) {
  const double tau = kThesisFilterTimeConstant_s;
  const double period = 1e-3;
  auto f = *Filter1::make(tau, period);
  f.reset(V1(0.0));
  for (int n = 1; n <= 500; ++n) {
    f.step(V1(1.0));
    EXPECT_NEAR(f.output()(0), 1.0 - std::exp(-n * period / tau), 1e-13) << "n = " << n;
  }
}

TEST(LowPassFilter, SinusoidAmplitudeMatchesTheContinuousFilter) {
  // |G(jw)| = 1 / sqrt(1 + (w tau)^2); at 1 kHz sampling the ZOH discretisation is within
  // 0.5% of it for w tau = 1 (f = 1.77 Hz).
  const double tau = kThesisFilterTimeConstant_s;
  const double period = 1e-3;
  const double w = 1.0 / tau;
  auto f = *Filter1::make(tau, period);
  f.reset(V1(0.0));
  double peak = 0.0;
  for (int n = 0; n < 20000; ++n) {
    f.step(V1(std::sin(w * n * period)));
    if (n > 10000) {
      peak = std::max(peak, f.output()(0));
    }
  }
  EXPECT_NEAR(peak, 1.0 / std::sqrt(2.0), 0.005);
}

TEST(LowPassFilter, FirstSamplePrimesTheState) {
  auto f = *LowPassFilter<double, 3>::make(0.09, 1e-3);
  f.step(Vec3(1.0, 2.0, 3.0));
  EXPECT_EQ(f.output(), Vec3(1.0, 2.0, 3.0));
}

TEST(LowPassFilter, NonFiniteInputIsRejectedAndStateKept) {
  auto f = *LowPassFilter<double, 3>::make(0.09, 1e-3);
  f.reset(Vec3(1.0, 1.0, 1.0));
  EXPECT_FALSE(f.step(Vec3(std::nan(""), 0.0, 0.0)));
  EXPECT_FALSE(f.step(Vec3(0.0, std::numeric_limits<double>::infinity(), 0.0)));
  EXPECT_EQ(f.output(), Vec3(1.0, 1.0, 1.0));
}

TEST(LowPassFilter, SinglePrecisionTracksDouble) {
  auto fd = *LowPassFilter<double, 1>::make(0.09, 1e-3);
  auto ff = *LowPassFilter<float, 1>::make(0.09f, 1e-3f);
  fd.reset(V1(0.0));
  ff.reset(Vec<float, 1>(0.0f));
  for (int n = 0; n < 1000; ++n) {
    const double u = std::sin(0.01 * n);
    fd.step(V1(u));
    ff.step(Vec<float, 1>(static_cast<float>(u)));
  }
  EXPECT_NEAR(static_cast<double>(ff.output()(0)), fd.output()(0), 1e-5);
}

}  // namespace test_low_pass_filter_local
}  // namespace antsm::math
