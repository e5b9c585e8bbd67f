#include "firmware/estimation/inverse_wishart.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <random>

namespace antsm::estimation {
namespace test_inverse_wishart_local {

TEST(InverseWishart, StartsAtThePriorGuess) {
  const Vec3 omega0(0.1, 0.2, 0.3);
  const InverseWishartEstimator<3> e(omega0, 10.0, 1.0);
  EXPECT_LT((e.estimate() - omega0).norm(), 1e-15);
  EXPECT_DOUBLE_EQ(e.shape(), 10.0);
}

TEST(InverseWishart, PosteriorRecursion) {
  // (4.29)-(4.30) by hand for two samples, then (4.33).
  InverseWishartEstimator<2> e(Vec<double, 2>(1.0, 2.0), 0.0, 1.0);  // Phi0 = 2 diag(1, 2)
  e.add(Vec<double, 2>(1.0, -1.0));
  e.add(Vec<double, 2>(2.0, 0.5));
  EXPECT_DOUBLE_EQ(e.shape(), 2.0);
  EXPECT_DOUBLE_EQ(e.scale()(0, 0), 2.0 + 1.0 + 4.0);
  EXPECT_DOUBLE_EQ(e.scale()(1, 1), 4.0 + 1.0 + 0.25);
  EXPECT_DOUBLE_EQ(e.scale()(0, 1), -1.0 + 1.0);
  EXPECT_DOUBLE_EQ(e.estimate()(0), 7.0 / 4.0);
  EXPECT_DOUBLE_EQ(e.estimate()(1), 5.25 / 4.0);
}

TEST(InverseWishart, ConvergesToTheTrueVarianceOfSyntheticNoise) {
  // Zero-mean Gaussian samples with the thesis's measurement variances R = [0.1257 0.2
  // 0.32] (§4.3.5), from a prior guess ten times too small. After N samples the estimate is
  // a sample variance with relative standard deviation sqrt(2/N) (1% at N = 20000); 4% is
  // four of those, and the prior's weight (12 pseudo-samples) is negligible by then.
  const Vec3 r(0.1257, 0.2, 0.32);
  InverseWishartEstimator<3> e(r / 10.0, 10.0, 1.0);
  std::mt19937 rng(42);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int k = 0; k < 20000; ++k) {
    e.add(Vec3(std::sqrt(r(0)) * n(rng), std::sqrt(r(1)) * n(rng), std::sqrt(r(2)) * n(rng)));
  }
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(e.estimate()(i) / r(i), 1.0, 0.04) << "joint " << i;
  }
  // The off-diagonal of Phi / N approaches the zero correlation of independent noises.
  EXPECT_LT(std::abs(e.scale()(0, 1)) / 20000.0, 0.01);
}

TEST(InverseWishart, RejectsNonFiniteSamples) {
  InverseWishartEstimator<2> e(Vec<double, 2>(1.0, 1.0), 5.0, 1.0);
  EXPECT_FALSE(e.add(Vec<double, 2>(std::numeric_limits<double>::quiet_NaN(), 0.0)));
  EXPECT_FALSE(e.add(Vec<double, 2>(0.0, std::numeric_limits<double>::infinity())));
  EXPECT_EQ(e.rejected(), 2U);
  EXPECT_EQ(e.samples(), 0U);
  EXPECT_DOUBLE_EQ(e.estimate()(0), 1.0);
}

}  // namespace test_inverse_wishart_local
}  // namespace antsm::estimation
