// First-order low-pass filter G(s) = 1 / (tau s + 1) discretised at the control period.
// The thesis uses tau = 0.09 s (§4.2.4, §5.4.2) on differentiated Omni signals.
//
// Discretisation: exact for a sample-and-hold input (zero-order hold),
//   y[k+1] = a y[k] + (1 - a) u[k],   a = exp(-T / tau),
// so after n steps of a unit step from rest y = 1 - exp(-n T / tau) to rounding.
#pragma once

#include "firmware/math/types.hpp"

#include <cmath>
#include <optional>

namespace antsm::math {

inline constexpr double kThesisFilterTimeConstant_s = 0.09;

template <typename S, int N>
class LowPassFilter {
 public:
  using Vector = Vec<S, N>;

  // nullopt unless tau > 0 and period > 0 are finite.
  static std::optional<LowPassFilter> make(S time_constant_s, S period_s) {
    if (!(time_constant_s > S(0)) || !(period_s > S(0)) || !std::isfinite(time_constant_s) ||
        !std::isfinite(period_s)) {
      return std::nullopt;
    }
    return LowPassFilter(std::exp(-period_s / time_constant_s));
  }

  void reset(const Vector& y0) {
    y_ = y0;
    primed_ = true;
  }

  // Feeds one input sample and returns the new output. The first sample after construction
  // primes the state (y = u), so a filter started on a non-zero signal has no start-up
  // transient. A non-finite input is rejected: the state is kept and false is returned.
  bool step(const Vector& u) {
    if (!u.allFinite()) {
      return false;
    }
    if (!primed_) {
      y_ = u;
      primed_ = true;
      return true;
    }
    y_ = a_ * y_ + (S(1) - a_) * u;
    return true;
  }

  const Vector& output() const { return y_; }
  S pole() const { return a_; }

 private:
  explicit LowPassFilter(S a) : a_(a) {}

  S a_;
  Vector y_ = Vector::Zero();
  bool primed_ = false;
};

}  // namespace antsm::math
