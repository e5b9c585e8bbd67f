#include "firmware/math/filtered_differentiator.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace antsm::math {
namespace test_filtered_differentiator_local {

using Diff1 = FilteredDifferentiator<double, 1>;
using V1 = Vec<double, 1>;

TEST(FilteredDifferentiator, RampGivesItsSlopeAndZeroAcceleration) {
  auto d = *Diff1::make(0.09, 1e-3);
  for (int n = 0; n < 3000; ++n) {
    d.step(V1(0.5 * n * 1e-3));
  }
  EXPECT_NEAR(d.velocity()(0), 0.5, 1e-9);
  EXPECT_NEAR(d.acceleration()(0), 0.0, 1e-7);
}

TEST(FilteredDifferentiator, ParabolaGivesItsCurvature) {
  // x = t^2: after the filters settle, a -> 2 and v -> 2 (t - tau).
  const double tau = 0.09;
  const double period = 1e-3;
  auto d = *Diff1::make(tau, period);
  double t = 0.0;
  for (int n = 0; n < 4000; ++n) {
    t = n * period;
    d.step(V1(t * t));
  }
  EXPECT_NEAR(d.acceleration()(0), 2.0, 1e-6);
  // v_raw[n] = (x[n] - x[n-1]) / T = 2 t - T, a ramp of slope 2. The filter
  // y[n] = a y[n-1] + (1 - a) u[n] lags a ramp by T a / (1 - a) = tau - T/2 + O(T^2/tau),
  // so v -> 2 t - T - 2 (tau - T/2) = 2 (t - tau), to 2 T^2 / (12 tau) = 2e-6.
  EXPECT_NEAR(d.velocity()(0), 2.0 * (t - tau), 1e-5);
}

TEST(FilteredDifferentiator, SinusoidVelocityAmplitudeMatchesTransferFunction) {
  // |s / (tau s + 1)| at w: w / sqrt(1 + (w tau)^2).
  const double tau = 0.09;
  const double period = 1e-3;
  const double w = 2.0;
  auto d = *Diff1::make(tau, period);
  double peak = 0.0;
  for (int n = 0; n < 40000; ++n) {
    d.step(V1(std::sin(w * n * period)));
    if (n > 20000) {
      peak = std::max(peak, d.velocity()(0));
    }
  }
  EXPECT_NEAR(peak, w / std::sqrt(1.0 + w * w * tau * tau), 2e-3);
}

TEST(FilteredDifferentiator, NonFiniteSampleRejected) {
  auto d = *FilteredDifferentiator<double, 3>::make(0.09, 1e-3);
  d.step(Vec3(0.0, 0.0, 0.0));
  d.step(Vec3(1e-3, 0.0, 0.0));
  const Vec3 v = d.velocity();
  EXPECT_FALSE(d.step(Vec3(std::nan(""), 0.0, 0.0)));
  EXPECT_EQ(d.velocity(), v);
}

TEST(FilteredDifferentiator, InvalidParametersRejected) {
  EXPECT_FALSE(Diff1::make(0.09, -1.0).has_value());
}

}  // namespace test_filtered_differentiator_local
}  // namespace antsm::math
