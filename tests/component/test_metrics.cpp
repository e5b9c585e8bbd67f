#include "sil/report/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace antsm::sil {
namespace {

TEST(Metrics, MatlabPercentilesByHand) {
  // MATLAB: prctile([1 2 3 4], [25 50 75]) = [1.5 2.5 3.5]; prctile(1:5, 25) = 1.75.
  const std::vector<double> a{4, 1, 3, 2};
  const BoxStats b = box_stats(a);
  EXPECT_DOUBLE_EQ(b.q1, 1.5);
  EXPECT_DOUBLE_EQ(b.median, 2.5);
  EXPECT_DOUBLE_EQ(b.q3, 3.5);
  EXPECT_DOUBLE_EQ(b.iqr, 2.0);
  const std::vector<double> c{1, 2, 3, 4, 5};
  EXPECT_DOUBLE_EQ(percentile_sorted(c, 25.0), 1.75);
  EXPECT_DOUBLE_EQ(percentile_sorted(c, 0.0), 1.0);    // clamped
  EXPECT_DOUBLE_EQ(percentile_sorted(c, 100.0), 5.0);  // clamped
  EXPECT_DOUBLE_EQ(percentile_sorted(c, 5.0), 1.0);    // below the first rank
}

TEST(Metrics, OutliersByTheOneAndAHalfIqrRule) {
  // 1..10 plus 30: q1 = 3.25 (rank 2.75 of 11), q3 = 8.75, IQR = 5.5, fence 17: one outlier.
  std::vector<double> v{1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 30};
  const BoxStats b = box_stats(v);
  EXPECT_DOUBLE_EQ(b.q1, 3.25);
  EXPECT_DOUBLE_EQ(b.q3, 8.75);
  EXPECT_EQ(b.outliers, 1U);
  EXPECT_DOUBLE_EQ(b.mean, 85.0 / 11.0);
  EXPECT_DOUBLE_EQ(b.max, 30.0);
  // -7 lies below q1 - 1.5 IQR as well.
  v.push_back(-7);
  EXPECT_EQ(box_stats(v).outliers, 2U);
}

TEST(Metrics, EmptyAndSingle) {
  EXPECT_EQ(box_stats(std::vector<double>{}).n, 0U);
  const BoxStats one = box_stats(std::vector<double>{2.0});
  EXPECT_EQ(one.median, 2.0);
  EXPECT_EQ(one.stddev, 0.0);
  EXPECT_EQ(one.outliers, 0U);
}

// A sampled second-order step response from 0 to 1 with damping zeta.
void step_response(double zeta, double wn, std::vector<double>& t, std::vector<double>& y) {
  const double wd = wn * std::sqrt(1 - zeta * zeta);
  const double phi = std::acos(zeta);
  for (int k = 0; k <= 20000; ++k) {
    const double tk = k * 1e-4;
    t.push_back(tk);
    y.push_back(1 -
                std::exp(-zeta * wn * tk) * std::sin(wd * tk + phi) / std::sqrt(1 - zeta * zeta));
  }
}

TEST(Metrics, TransitionOfAnUnderdampedStep) {
  // Overshoot of a second-order system: exp(-pi zeta / sqrt(1 - zeta^2)) = 16.3 % for 0.5.
  std::vector<double> t;
  std::vector<double> y;
  step_response(0.5, 20.0, t, y);
  const TransitionMetrics m = transition_metrics(t, y, 0.0, 1.0, 0.05);
  ASSERT_TRUE(m.valid);
  const double os = 100 * std::exp(-std::numbers::pi * 0.5 / std::sqrt(0.75));
  EXPECT_NEAR(m.overshoot_post_pct, os, 0.05);
  // After the peak the response swings back below 1 by exp(-2 pi zeta / sqrt(1 - zeta^2)).
  EXPECT_NEAR(m.undershoot_post_pct, 100 * std::exp(-2 * std::numbers::pi * 0.5 / std::sqrt(0.75)),
              0.05);
  // Without a split everything is "post".
  EXPECT_EQ(m.overshoot_pre_pct, 0.0);
  EXPECT_EQ(m.undershoot_pre_pct, 0.0);
  // 10-90 % rise time of zeta = 0.5: about 1.64 / wn.
  EXPECT_NEAR(m.transition_s, 1.64 / 20.0, 0.003);
  // 5 % settling: about 3 / (zeta wn) for zeta = 0.5 (envelope), within a period.
  ASSERT_TRUE(m.settled);
  EXPECT_NEAR(m.settling_s, 0.27, 0.05);
}

TEST(Metrics, CompoundWaveformRegionsSplitAtTheGainSwitch) {
  std::vector<double> t;
  std::vector<double> y;
  step_response(0.5, 20.0, t, y);
  // Split before the first crossing of the final level (t = 0.121 s): the pre region never
  // reaches it, the post region holds the overshoot.
  const TransitionMetrics early = transition_metrics(t, y, 0.0, 1.0, 0.05, 0.10);
  EXPECT_EQ(early.overshoot_pre_pct, 0.0);
  EXPECT_NEAR(early.overshoot_post_pct, 16.3, 0.05);
  // Split long after: the pre region holds the overshoot and the swing back, the settled
  // post region overshoots by almost nothing.
  const TransitionMetrics late = transition_metrics(t, y, 0.0, 1.0, 0.05, 1.0);
  EXPECT_NEAR(late.overshoot_pre_pct, 16.3, 0.05);
  EXPECT_NEAR(late.undershoot_pre_pct, 2.66, 0.05);
  EXPECT_LT(std::fabs(late.overshoot_post_pct), 0.01);
}

TEST(Metrics, NegativeGoingTransitionIsNormalised) {
  // An error decaying from 40 mm to 0 with a 10 % undershoot through zero counts as overshoot
  // beyond the final level in the direction of travel.
  std::vector<double> t;
  std::vector<double> y;
  step_response(0.6, 15.0, t, y);
  for (double& v : y) {
    v = 0.04 * (1.0 - v);
  }
  const TransitionMetrics m = transition_metrics(t, y, 0.04, 0.0, 0.05);
  ASSERT_TRUE(m.valid);
  EXPECT_NEAR(m.overshoot_post_pct, 100 * std::exp(-std::numbers::pi * 0.6 / 0.8), 0.05);
  EXPECT_NEAR(m.amplitude, 0.04, 1e-15);
}

TEST(Metrics, WaveformThatNeverCrossesIsInvalid) {
  const std::vector<double> t{0, 1, 2};
  const std::vector<double> y{0, 0.1, 0.2};
  EXPECT_FALSE(transition_metrics(t, y, 0.0, 1.0).valid);
}

}  // namespace
}  // namespace antsm::sil
