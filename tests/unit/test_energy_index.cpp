#include "firmware/estimation/energy_index.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace antsm::estimation {
namespace test_energy_index_local {

constexpr TimeNs kMs = 1'000'000;

EnergyIndexConfig<2> config() {
  EnergyIndexConfig<2> c;
  c.window = 100 * kMs;
  c.damping = Vec<double, 2>(0.2, 0.2);
  c.energy_min = 0.0;
  c.energy_max = 0.01;
  return c;
}

TEST(EnergyIndex, StoredEnergyOverOneWindow) {
  // q_dot = [0.5, -0.2] rad/s, tau = [0.1, 0.05] N m for 0.1 s:
  // E = 0.1 * ([0.05, -0.01] - 0.2 * [0.25, 0.04]) = [0.0, -0.0018] J  (4.34).
  EnergyIndex<2> e(config());
  const Vec<double, 2> qd(0.5, -0.2);
  const Vec<double, 2> tau(0.1, 0.05);
  bool closed = false;
  for (int k = 0; k <= 100; ++k) {
    closed = e.accumulate(k * kMs, qd, tau, k == 0 ? 0.0 : 1e-3);
    if (k < 100) {
      EXPECT_FALSE(closed) << k;
    }
  }
  EXPECT_TRUE(closed);
  EXPECT_NEAR(e.last_energy()(0), 0.0, 1e-15);
  EXPECT_NEAR(e.last_energy()(1), -0.0018, 1e-15);
  // (4.35): (E_M - ||E||) / (E_M - E_m) = (0.01 - 0.0018) / 0.01.
  EXPECT_NEAR(e.index(), 0.82, 1e-12);
}

TEST(EnergyIndex, NormalisationIsSaturatedAndHighEnergyMeansLowIndex) {
  const EnergyIndex<2> e(config());
  EXPECT_DOUBLE_EQ(e.normalise(0.0), 1.0);   // nothing stored: best
  EXPECT_DOUBLE_EQ(e.normalise(0.01), 0.0);  // at E_M: worst
  EXPECT_DOUBLE_EQ(e.normalise(5.0), 0.0);   // clipped
  EXPECT_DOUBLE_EQ(e.normalise(-1.0), 1.0);  // below E_m clipped
  EXPECT_DOUBLE_EQ(e.normalise(0.0025), 0.75);
  EXPECT_DOUBLE_EQ(e.index(), 1.0);  // before the first window closes
}

TEST(EnergyIndex, HoldsBetweenWindowsAndRejectsNonFinite) {
  EnergyIndex<2> e(config());
  const Vec<double, 2> big(3.0, 3.0);
  for (int k = 0; k <= 100; ++k) {
    e.accumulate(k * kMs, big, big, 1e-3);
  }
  EXPECT_DOUBLE_EQ(e.index(), 0.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int k = 101; k < 150; ++k) {
    e.accumulate(k * kMs, Vec<double, 2>(nan, 0.0), big, 1e-3);
    EXPECT_DOUBLE_EQ(e.index(), 0.0);  // held
  }
  EXPECT_EQ(e.rejected(), 49U);
  for (int k = 150; k <= 200; ++k) {
    e.accumulate(k * kMs, Vec<double, 2>::Zero(), Vec<double, 2>::Zero(), 1e-3);
  }
  EXPECT_DOUBLE_EQ(e.index(), 1.0);  // a quiet window: nothing stored
}

}  // namespace test_energy_index_local
}  // namespace antsm::estimation
