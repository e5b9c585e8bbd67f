// Unscented-transform weights of §4.3.1 for a state of dimension L (2L + 1 sigma points):
//   lambda = mu^2 (L + varkappa) - L,   c = sqrt(L + lambda),
//   w0_m = lambda / (L + lambda),  w0_c = lambda / (L + lambda) + (1 - mu^2 + varsigma),
//   wp_m = wp_c = 1 / (2 (L + lambda)),  p = 1..2L,
//   W_mc = (I - [W_m ... W_m]) diag(W_c) (I - [W_m ... W_m])^T.
// The thesis's defaults are varkappa = 0, mu = 1e-3, varsigma = 2. The filter never forms the
// (2L+1)^2 matrix W_mc: X W_mc Y^T equals sum_p wp_c (X_p - X W_m)(Y_p - Y W_m)^T, which is
// what weighted_cross_covariance() computes in O(L^2) per sigma point; w_mc_matrix() is the
// thesis's form, kept for the test that shows the two agree.
#pragma once

#include "firmware/math/types.hpp"

#include <cmath>

namespace antsm::estimation {

struct UnscentedParameters {
  double varkappa = 0.0;  // secondary scaling (kappa of the UKF literature)
  double mu = 1e-3;       // spread of the sigma points (alpha of the literature)
  double varsigma = 2.0;  // prior knowledge of the distribution (beta; 2 is optimal for Gaussians)
};

template <int L>
struct UnscentedWeights {
  static constexpr int kPoints = 2 * L + 1;
  Vec<double, kPoints> mean;        // W^m
  Vec<double, kPoints> covariance;  // W^c
  double lambda = 0.0;
  double spread = 0.0;  // c = sqrt(L + lambda)
  bool valid = false;   // L + lambda > 0 and every weight finite

  static UnscentedWeights make(const UnscentedParameters& p) {
    UnscentedWeights w;
    constexpr auto kL = static_cast<double>(L);
    w.lambda = p.mu * p.mu * (kL + p.varkappa) - kL;
    const double denom = kL + w.lambda;
    w.valid = denom > 0.0 && std::isfinite(denom);
    if (!w.valid) {
      w.mean.setZero();
      w.covariance.setZero();
      return w;
    }
    w.spread = std::sqrt(denom);
    w.mean.setConstant(1.0 / (2.0 * denom));
    w.covariance = w.mean;
    w.mean(0) = w.lambda / denom;
    w.covariance(0) = w.lambda / denom + (1.0 - p.mu * p.mu + p.varsigma);
    w.valid = w.mean.allFinite() && w.covariance.allFinite();
    return w;
  }

  // The thesis's W_mc, (2L+1) x (2L+1).
  Mat<double, kPoints, kPoints> w_mc_matrix() const {
    const Mat<double, kPoints, kPoints> centre =
        Mat<double, kPoints, kPoints>::Identity() - mean.replicate(1, kPoints);
    return centre * covariance.asDiagonal() * centre.transpose();
  }
};

// X W_mc Y^T for sigma-point matrices X (R x P) and Y (C x P), P = 2L + 1.
template <int L, int R, int C>
Mat<double, R, C> weighted_cross_covariance(const UnscentedWeights<L>& w,
                                            const Mat<double, R, 2 * L + 1>& x,
                                            const Mat<double, C, 2 * L + 1>& y) {
  const Vec<double, R> mx = x * w.mean;
  const Vec<double, C> my = y * w.mean;
  Mat<double, R, C> s = Mat<double, R, C>::Zero();
  for (int p = 0; p < 2 * L + 1; ++p) {
    s.noalias() += w.covariance(p) * (x.col(p) - mx) * (y.col(p) - my).transpose();
  }
  return s;
}

}  // namespace antsm::estimation
