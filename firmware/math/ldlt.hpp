// Fixed-size LDL^T factorisation of a symmetric positive definite matrix, without square
// roots: A = L D L^T with unit lower-triangular L. Used where a small SPD system is solved
// at every physics or control step (M(q) qdd = rhs); cholesky.hpp is the LL^T form for the
// filters, which need the factor itself. Failure (a pivot <= 0 or non-finite) is reported.
#pragma once

#include "firmware/math/types.hpp"

#include <cmath>

namespace antsm::math {

template <int N>
class Ldlt {
 public:
  using Matrix = Mat<double, N, N>;
  using Vector = Vec<double, N>;

  explicit Ldlt(const Matrix& a) { compute(a); }

  // Factorises a in place (an object kept between calls is reused). Every entry a use reads
  // (the strictly lower triangle of L, D, 1/D) is written before it is read.
  void compute(const Matrix& a) {
    for (int j = 0; j < N; ++j) {
      double d = a(j, j);
      for (int k = 0; k < j; ++k) {
        d -= l_(j, k) * l_(j, k) * d_(k);
      }
      if (!(d > 0.0) || !std::isfinite(d)) {
        ok_ = false;
        return;
      }
      d_(j) = d;
      inv_d_(j) = 1.0 / d;
      for (int i = j + 1; i < N; ++i) {
        double s = a(i, j);
        for (int k = 0; k < j; ++k) {
          s -= l_(i, k) * l_(j, k) * d_(k);
        }
        l_(i, j) = s * inv_d_(j);
      }
    }
    ok_ = true;
  }

  bool ok() const { return ok_; }

  Vector solve(const Vector& b) const {
    Vector y = b;
    for (int i = 0; i < N; ++i) {
      for (int k = 0; k < i; ++k) {
        y(i) -= l_(i, k) * y(k);
      }
    }
    for (int i = 0; i < N; ++i) {
      y(i) *= inv_d_(i);
    }
    for (int i = N - 1; i >= 0; --i) {
      for (int k = i + 1; k < N; ++k) {
        y(i) -= l_(k, i) * y(k);
      }
    }
    return y;
  }

 private:
  Matrix l_ = Matrix::Identity();
  Vector d_ = Vector::Zero();
  Vector inv_d_ = Vector::Zero();
  bool ok_ = false;
};

}  // namespace antsm::math
