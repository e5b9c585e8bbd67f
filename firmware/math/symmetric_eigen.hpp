// Eigenvalues of a small symmetric matrix by the cyclic Jacobi method. Fixed size, no
// allocation, and a hard bound on the work (kMaxSweeps sweeps of N(N-1)/2 rotations), which
// keeps worst-case timing analysable; for N <= 7 it converges to machine precision in well
// under that bound.
#pragma once

#include "firmware/math/types.hpp"

#include <cmath>

namespace antsm::math {

template <int N>
struct SymmetricEigenvalues {
  Vec<double, N> values;  // ascending
  bool converged = false;
};

namespace detail {

template <int N>
double off_diagonal_sum_of_squares(const Mat<double, N, N>& a) {
  double off = 0.0;
  for (int p = 0; p < N; ++p) {
    for (int q = p + 1; q < N; ++q) {
      off += a(p, q) * a(p, q);
    }
  }
  return off;
}

// Two-sided rotation in the (p, q) plane that zeroes a(p, q) (Golub & Van Loan, §8.5).
template <int N>
void jacobi_rotate(Mat<double, N, N>& a, int p, int q) {
  const double apq = a(p, q);
  if (apq == 0.0) {
    return;
  }
  const double tau = (a(q, q) - a(p, p)) / (2.0 * apq);
  const double t = (tau >= 0.0 ? 1.0 : -1.0) / (std::fabs(tau) + std::sqrt(1.0 + tau * tau));
  const double c = 1.0 / std::sqrt(1.0 + t * t);
  const double s = t * c;
  for (int k = 0; k < N; ++k) {
    const double akp = a(k, p);
    const double akq = a(k, q);
    a(k, p) = c * akp - s * akq;
    a(k, q) = s * akp + c * akq;
  }
  for (int k = 0; k < N; ++k) {
    const double apk = a(p, k);
    const double aqk = a(q, k);
    a(p, k) = c * apk - s * aqk;
    a(q, k) = s * apk + c * aqk;
  }
}

template <int N>
void sort_ascending(Vec<double, N>& v) {
  for (int i = 1; i < N; ++i) {
    const double x = v(i);
    int j = i - 1;
    while (j >= 0 && v(j) > x) {
      v(j + 1) = v(j);
      --j;
    }
    v(j + 1) = x;
  }
}

}  // namespace detail

template <int N>
SymmetricEigenvalues<N> symmetric_eigenvalues(const Mat<double, N, N>& input) {
  constexpr int kMaxSweeps = 30;
  Mat<double, N, N> a = 0.5 * (input + input.transpose());
  SymmetricEigenvalues<N> out;
  const double scale = a.cwiseAbs().maxCoeff();
  for (int sweep = 0; sweep < kMaxSweeps; ++sweep) {
    const double off = detail::off_diagonal_sum_of_squares<N>(a);
    if (!(off > 1e-30 * scale * scale)) {
      out.converged = std::isfinite(off);
      break;
    }
    for (int p = 0; p < N - 1; ++p) {
      for (int q = p + 1; q < N; ++q) {
        detail::jacobi_rotate<N>(a, p, q);
      }
    }
  }
  out.values = a.diagonal();
  detail::sort_ascending<N>(out.values);
  return out;
}

}  // namespace antsm::math
