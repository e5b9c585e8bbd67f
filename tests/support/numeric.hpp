// Independent numerical references for the unit tests: central differences and seeded
// random samples. Nothing here is used by the firmware.
#pragma once

#include "firmware/math/types.hpp"

#include <cmath>
#include <cstdint>
#include <random>

namespace antsm::test {

// Central difference of a vector function f: R^N -> R^K at x, column by column.
template <int K, int N, typename F>
Mat<double, K, N> numeric_jacobian(F&& f, const Vec<double, N>& x, double h = 1e-6) {
  Mat<double, K, N> j;
  for (int i = 0; i < N; ++i) {
    Vec<double, N> xp = x;
    Vec<double, N> xm = x;
    xp(i) += h;
    xm(i) -= h;
    j.col(i) = (f(xp) - f(xm)) / (2.0 * h);
  }
  return j;
}

// Central difference of a scalar function: the gradient as a column vector.
template <int N, typename F>
Vec<double, N> numeric_gradient(F&& f, const Vec<double, N>& x, double h = 1e-6) {
  Vec<double, N> g;
  for (int i = 0; i < N; ++i) {
    Vec<double, N> xp = x;
    Vec<double, N> xm = x;
    xp(i) += h;
    xm(i) -= h;
    g(i) = (f(xp) - f(xm)) / (2.0 * h);
  }
  return g;
}

class Sampler {
 public:
  explicit Sampler(std::uint32_t seed) : rng_(seed) {}

  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng_);
  }

  template <int N>
  Vec<double, N> uniform(const Vec<double, N>& lo, const Vec<double, N>& hi) {
    Vec<double, N> v;
    for (int i = 0; i < N; ++i) {
      v(i) = uniform(lo(i), hi(i));
    }
    return v;
  }

  template <int N>
  Vec<double, N> uniform(double lo, double hi) {
    return uniform<N>(Vec<double, N>::Constant(lo), Vec<double, N>::Constant(hi));
  }

  Quatd unit_quaternion() {
    Quatd q;
    std::normal_distribution<double> n(0.0, 1.0);
    for (int i = 0; i < 4; ++i) {
      q(i) = n(rng_);
    }
    return q.normalized();
  }

 private:
  std::mt19937 rng_;
};

// sign(x) |x|^a, the thesis's sig^a(x), written independently of firmware/math/ntsm_power.hpp
// for the laws' reference computations.
inline double signed_pow(double x, double a) {
  return (x < 0.0 ? -1.0 : 1.0) * std::pow(std::abs(x), a);
}

}  // namespace antsm::test
