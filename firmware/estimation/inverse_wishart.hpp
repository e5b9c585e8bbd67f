// Online noise-covariance estimation of §4.3.2 [99] with an inverse-Wishart posterior of
// shape epsilon and scale (the thesis's "rate") Phi, for noise samples Delta_S in R^N:
//   epsilon_k+1 = epsilon_k + 1                         (4.29)
//   Phi_k+1     = Phi_k + Delta_S Delta_S^T              (4.30)
//   omega_k+1   = Diag(Phi_k+1) / (epsilon_k+1 + 1 + p)  (4.33)
// The sample is the state residual (4.31) X+(t_k+1) - F_m(X+(t_k)) for the process noise
// or the measurement innovation (4.32) Y_k+1 - Y_hat_k+1 for the measurement noise. The
// prior is chosen so that the first estimate equals a given initial guess omega_0 with a
// given confidence (epsilon_0 pseudo-samples): Phi_0 = (epsilon_0 + 1 + p) diag(omega_0).
// (4.33) returns the diagonal only, as the thesis does; the full Phi is kept.
#pragma once

#include "firmware/math/types.hpp"

#include <cstdint>

namespace antsm::estimation {

template <int N>
class InverseWishartEstimator {
 public:
  using Vector = Vec<double, N>;

  InverseWishartEstimator() = default;
  // omega0: initial variances (>= 0); shape0: prior pseudo-sample count epsilon_0 (>= 0);
  // p: the positive constant of (4.33) (the thesis uses p = 1).
  InverseWishartEstimator(const Vector& omega0, double shape0, double p)
      : shape_(shape0), p_(p), scale_(Vector((shape0 + 1.0 + p) * omega0).asDiagonal()) {}

  // Adds one noise sample; a non-finite sample is rejected and counted.
  bool add(const Vector& sample) {
    if (!sample.allFinite()) {
      ++rejected_;
      return false;
    }
    shape_ += 1.0;                                    // (4.29)
    scale_.noalias() += sample * sample.transpose();  // (4.30)
    ++samples_;
    return true;
  }

  Vector estimate() const { return scale_.diagonal() / (shape_ + 1.0 + p_); }  // (4.33)
  Mat<double, N, N> estimate_matrix() const { return estimate().asDiagonal(); }

  double shape() const { return shape_; }
  const Mat<double, N, N>& scale() const { return scale_; }
  std::uint32_t samples() const { return samples_; }
  std::uint32_t rejected() const { return rejected_; }

 private:
  double shape_ = 0.0;
  double p_ = 1.0;
  Mat<double, N, N> scale_ = Mat<double, N, N>::Zero();
  std::uint32_t samples_ = 0;
  std::uint32_t rejected_ = 0;
};

}  // namespace antsm::estimation
