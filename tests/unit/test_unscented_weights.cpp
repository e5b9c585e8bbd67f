#include "firmware/estimation/unscented_weights.hpp"

#include "tests/support/numeric.hpp"

#include <gtest/gtest.h>

namespace antsm::estimation {
namespace test_unscented_weights_local {

TEST(UnscentedWeights, ThesisDefaultsGiveTheClosedForms) {
  // L = 6 (Omni joint state), varkappa = 0, mu = 1e-3, varsigma = 2 (§4.3.5).
  const auto w = UnscentedWeights<6>::make(UnscentedParameters{});
  ASSERT_TRUE(w.valid);
  const double lambda = 1e-6 * 6.0 - 6.0;
  EXPECT_DOUBLE_EQ(w.lambda, lambda);
  EXPECT_DOUBLE_EQ(w.spread, std::sqrt(6.0 + lambda));
  EXPECT_DOUBLE_EQ(w.mean(0), lambda / (6.0 + lambda));
  EXPECT_DOUBLE_EQ(w.covariance(0), lambda / (6.0 + lambda) + (1.0 - 1e-6 + 2.0));
  for (int p = 1; p < 13; ++p) {
    EXPECT_DOUBLE_EQ(w.mean(p), 1.0 / (2.0 * (6.0 + lambda)));
    EXPECT_DOUBLE_EQ(w.covariance(p), w.mean(p));
  }
  // The mean weights sum to one (to the rounding of summing +-1e6 terms).
  EXPECT_NEAR(w.mean.sum(), 1.0, 1e-9);
}

TEST(UnscentedWeights, NonPositiveSpreadIsInvalid) {
  UnscentedParameters p;
  p.mu = 1.0;
  p.varkappa = -6.0;  // L + lambda = 0
  EXPECT_FALSE(UnscentedWeights<6>::make(p).valid);
}

TEST(UnscentedWeights, WeightedSumsEqualTheThesisMatrixForm) {
  test::Sampler rnd(7);
  UnscentedParameters p;
  p.mu = 0.5;  // well-conditioned weights, so the comparison is tight
  const auto w = UnscentedWeights<4>::make(p);
  Mat<double, 4, 9> x;
  Mat<double, 2, 9> y;
  for (int c = 0; c < 9; ++c) {
    x.col(c) = rnd.uniform<4>(-1.0, 1.0);
    y.col(c) = rnd.uniform<2>(-3.0, 3.0);
  }
  const Mat<double, 4, 2> direct = x * w.w_mc_matrix() * y.transpose();
  const Mat<double, 4, 2> sums = weighted_cross_covariance<4, 4, 2>(w, x, y);
  EXPECT_LT((direct - sums).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(UnscentedWeights, SigmaPointsReproduceMeanAndCovariance) {
  // chi = [m, m + c S, m - c S] with S S^T = P: chi W_m = m and chi W_mc chi^T = P, also
  // with the thesis's mu = 1e-3 (weights of -1e6): the rounding stays near 1e-9 relative.
  const auto w = UnscentedWeights<3>::make(UnscentedParameters{});
  Mat3 s;
  s << 0.3, 0, 0, 0.1, 0.2, 0, -0.05, 0.02, 0.1;
  const Vec3 m(1.0, -2.0, 0.5);
  Mat<double, 3, 7> chi;
  chi.col(0) = m;
  for (int j = 0; j < 3; ++j) {
    chi.col(1 + j) = m + w.spread * s.col(j);
    chi.col(4 + j) = m - w.spread * s.col(j);
  }
  EXPECT_LT((chi * w.mean - m).norm(), 1e-8);
  const Mat3 p = weighted_cross_covariance<3, 3, 3>(w, chi, chi);
  EXPECT_LT((p - s * s.transpose()).norm(), 1e-8);
}

}  // namespace test_unscented_weights_local
}  // namespace antsm::estimation
