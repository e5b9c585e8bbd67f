// Fixed-size Cholesky factorisation A = L L^T of a symmetric positive definite matrix, with
// solve and inverse. Written out instead of Eigen::LLT/LDLT because those route through
// Eigen's blocked triangular kernels, whose object code references the heap allocator even
// for fixed sizes (the firmware link check rejects that), and because a plain loop has an
// obvious worst-case time. Failure (a non-positive or non-finite pivot) is reported, never
// turned into NaN.
#pragma once

#include "firmware/math/types.hpp"

#include <cmath>

namespace antsm::math {

template <int N>
class Cholesky {
 public:
  using Matrix = Mat<double, N, N>;

  Cholesky() = default;
  explicit Cholesky(const Matrix& a) { compute(a); }

  // Uses the lower triangle of a. Returns false if a is not numerically positive definite.
  bool compute(const Matrix& a) {
    l_.setZero();
    ok_ = true;
    for (int j = 0; j < N; ++j) {
      double d = a(j, j);
      for (int k = 0; k < j; ++k) {
        d -= l_(j, k) * l_(j, k);
      }
      if (!(d > 0.0) || !std::isfinite(d)) {
        ok_ = false;
        return false;
      }
      const double ljj = std::sqrt(d);
      l_(j, j) = ljj;
      for (int i = j + 1; i < N; ++i) {
        double s = a(i, j);
        for (int k = 0; k < j; ++k) {
          s -= l_(i, k) * l_(j, k);
        }
        l_(i, j) = s / ljj;
      }
    }
    return true;
  }

  bool ok() const { return ok_; }
  const Matrix& matrix_l() const { return l_; }

  // x = A^-1 B for any number of right-hand sides (forward then backward substitution).
  template <int M>
  Mat<double, N, M> solve(const Mat<double, N, M>& b) const {
    Mat<double, N, M> x = b;
    for (int c = 0; c < M; ++c) {
      for (int i = 0; i < N; ++i) {
        double s = x(i, c);
        for (int k = 0; k < i; ++k) {
          s -= l_(i, k) * x(k, c);
        }
        x(i, c) = s / l_(i, i);
      }
      for (int i = N - 1; i >= 0; --i) {
        double s = x(i, c);
        for (int k = i + 1; k < N; ++k) {
          s -= l_(k, i) * x(k, c);
        }
        x(i, c) = s / l_(i, i);
      }
    }
    return x;
  }

  Matrix inverse() const { return solve<N>(Matrix::Identity()); }

 private:
  Matrix l_ = Matrix::Zero();
  bool ok_ = false;
};

}  // namespace antsm::math
