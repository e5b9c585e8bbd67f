// Velocity and acceleration from sampled positions, as the thesis does with the Omni
// (§4.2.4, Fig. 4.15): a backward difference, then the low-pass filter G(s) of
// low_pass_filter.hpp; the acceleration is the filtered backward difference of the filtered
// velocity. Continuous-time equivalent: v = s/(tau s+1) x, a = s^2/(tau s+1)^2 x.
#pragma once

#include "firmware/math/low_pass_filter.hpp"

#include <optional>

namespace antsm::math {

template <typename S, int N>
class FilteredDifferentiator {
 public:
  using Vector = Vec<S, N>;

  static std::optional<FilteredDifferentiator> make(S time_constant_s, S period_s) {
    auto v = LowPassFilter<S, N>::make(time_constant_s, period_s);
    auto a = LowPassFilter<S, N>::make(time_constant_s, period_s);
    if (!v || !a) {
      return std::nullopt;
    }
    return FilteredDifferentiator(*v, *a, period_s);
  }

  // Starts at rest at position x0.
  void reset(const Vector& x0) {
    x_prev_ = x0;
    v_prev_ = Vector::Zero();
    velocity_.reset(Vector::Zero());
    acceleration_.reset(Vector::Zero());
    primed_ = true;
  }

  // Feeds one position sample; false (state unchanged) on a non-finite sample.
  bool step(const Vector& x) {
    if (!x.allFinite()) {
      return false;
    }
    if (!primed_) {
      reset(x);
      return true;
    }
    velocity_.step((x - x_prev_) / period_s_);
    acceleration_.step((velocity_.output() - v_prev_) / period_s_);
    x_prev_ = x;
    v_prev_ = velocity_.output();
    return true;
  }

  const Vector& velocity() const { return velocity_.output(); }
  const Vector& acceleration() const { return acceleration_.output(); }

 private:
  FilteredDifferentiator(const LowPassFilter<S, N>& v, const LowPassFilter<S, N>& a, S period)
      : velocity_(v), acceleration_(a), period_s_(period) {}

  LowPassFilter<S, N> velocity_;
  LowPassFilter<S, N> acceleration_;
  S period_s_;
  Vector x_prev_ = Vector::Zero();
  Vector v_prev_ = Vector::Zero();
  bool primed_ = false;
};

}  // namespace antsm::math
