#include "firmware/math/delay_line.hpp"

#include <gtest/gtest.h>

namespace antsm::math {
namespace test_delay_line_local {

constexpr TimeNs kMs = 1'000'000;

TEST(DelayLine, EmptyLookupLeavesValueAlone) {
  DelayLine<double, 4> d;
  double v = 42.0;
  EXPECT_EQ(d.hold(0, v), DelayLookup::kEmpty);
  EXPECT_EQ(v, 42.0);
}

TEST(DelayLine, HoldReturnsNewestSampleNotAfterT) {
  DelayLine<double, 8> d;
  for (int k = 0; k < 5; ++k) {
    ASSERT_EQ(d.push(k * kMs, 10.0 * k), DelayPush::kOk);
  }
  double v = 0.0;
  EXPECT_EQ(d.hold(2 * kMs, v), DelayLookup::kOk);
  EXPECT_EQ(v, 20.0);
  EXPECT_EQ(d.hold(2 * kMs + kMs / 2, v), DelayLookup::kOk);
  EXPECT_EQ(v, 20.0);
  EXPECT_EQ(d.hold(4 * kMs, v), DelayLookup::kOk);
  EXPECT_EQ(v, 40.0);
  EXPECT_EQ(d.hold(9 * kMs, v), DelayLookup::kAfterNewest);
  EXPECT_EQ(v, 40.0);
}

TEST(DelayLine, InterpolatesLinearly) {
  DelayLine<Vec3, 8> d;
  d.push(0, Vec3(0.0, 0.0, 0.0));
  d.push(10 * kMs, Vec3(1.0, -2.0, 4.0));
  Vec3 v;
  EXPECT_EQ(d.interpolate(2500 * 1000, v), DelayLookup::kOk);
  EXPECT_LT((v - Vec3(0.25, -0.5, 1.0)).norm(), 1e-15);
  EXPECT_EQ(d.interpolate(10 * kMs, v), DelayLookup::kOk);
  EXPECT_EQ(v, Vec3(1.0, -2.0, 4.0));
}

TEST(DelayLine, RingDropsOldestAndReportsLookupsBeyondHistory) {
  DelayLine<double, 4> d;
  for (int k = 0; k < 10; ++k) {
    d.push(k * kMs, k);
  }
  EXPECT_EQ(d.size(), 4U);
  EXPECT_EQ(d.oldest().t, 6 * kMs);
  EXPECT_EQ(d.newest().t, 9 * kMs);
  double v = -1.0;
  EXPECT_EQ(d.hold(5 * kMs, v), DelayLookup::kBeforeOldest);
  EXPECT_EQ(v, 6.0);
  EXPECT_EQ(d.interpolate(0, v), DelayLookup::kBeforeOldest);
  EXPECT_EQ(d.history_misses(), 2U);
}

TEST(DelayLine, RejectsNonMonotonicPushes) {
  DelayLine<double, 4> d;
  EXPECT_EQ(d.push(5 * kMs, 1.0), DelayPush::kOk);
  EXPECT_EQ(d.push(5 * kMs, 2.0), DelayPush::kNonMonotonic);
  EXPECT_EQ(d.push(4 * kMs, 2.0), DelayPush::kNonMonotonic);
  EXPECT_EQ(d.rejected_pushes(), 2U);
  EXPECT_EQ(d.size(), 1U);
  double v = 0.0;
  d.hold(5 * kMs, v);
  EXPECT_EQ(v, 1.0);
}

TEST(DelayLine, RequiredCapacityCoversTheDelay) {
  // 0.3 s at 1 kHz (chapter 6) needs 300 periods back plus newest plus one to interpolate.
  constexpr std::size_t n = required_capacity(300 * kMs, kMs);
  static_assert(n == 302);
  DelayLine<double, n> d;
  for (int k = 0; k <= 1000; ++k) {
    d.push(k * kMs, k);
  }
  double v = 0.0;
  EXPECT_EQ(d.interpolate(1000 * kMs - 300 * kMs - kMs / 2, v), DelayLookup::kOk);
  EXPECT_DOUBLE_EQ(v, 699.5);
  EXPECT_EQ(d.history_misses(), 0U);
}

TEST(DelayLine, BinarySearchAgreesWithLinearScan) {
  DelayLine<double, 64> d;
  TimeNs t = 0;
  for (int k = 0; k < 200; ++k) {
    t += (k % 7 + 1) * 100'000;  // irregular sample times
    d.push(t, k);
  }
  for (TimeNs q = d.oldest().t; q <= d.newest().t; q += 33'333) {
    double expected = 0.0;
    for (std::size_t i = 0; i < d.size(); ++i) {
      if (d.at(i).t <= q) {
        expected = d.at(i).value;
      }
    }
    double v = -1.0;
    ASSERT_EQ(d.hold(q, v), DelayLookup::kOk);
    EXPECT_EQ(v, expected) << "q = " << q;
  }
}

}  // namespace test_delay_line_local
}  // namespace antsm::math
