// The rational powers of the NTSM laws with alpha = (2h+1)/(2h-1) (§3.5, (4.17), (4.18)).
//
// With p = 2h+1 and q = 2h-1 both odd, the real-valued powers of a negative x are:
//   x^alpha      = sign(x) |x|^alpha        (odd/odd: sign-preserving)
//   x^(2-alpha)  = sign(x) |x|^(2-alpha)    (2-alpha = (2h-3)/(2h-1), odd/odd)
//   x^(alpha-1)  = |x|^(alpha-1) >= 0       (alpha-1 = 2/(2h-1), even numerator)
//   x^(1-alpha)  = |x|^(1-alpha), and 0 at x = 0 (the zero rule under (4.18)).
// Computing these as std::pow(x, a) of a negative x would give NaN; MATLAB's complex result
// is what made the thesis warn against h = 2 (Fig. 4.4(b)). Here every h >= 2 is exact.
//
// Non-finite inputs have defined results: NaN gives NaN (never a silently finite value),
// +-inf gives +-inf for the positive exponents and 0 for x^(1-alpha).
#pragma once

#include "firmware/math/types.hpp"

#include <cmath>
#include <optional>

namespace antsm::math {

class NtsmExponent {
 public:
  static constexpr int kMinH = 2;  // h = 1 gives alpha = 3, outside 1 < alpha < 2.
  static constexpr int kMaxH = 1000;

  // alpha = (2h+1)/(2h-1); nullopt when h is outside [kMinH, kMaxH].
  static constexpr std::optional<NtsmExponent> from_h(int h) {
    if (h < kMinH || h > kMaxH) {
      return std::nullopt;
    }
    return NtsmExponent(h);
  }

  // alpha = numerator/denominator, accepted only in the form (2h+1)/(2h-1), e.g. 7/5.
  static constexpr std::optional<NtsmExponent> from_ratio(int numerator, int denominator) {
    // Range first: denominator + 2 must not overflow (a fuzzed "1/2147483647").
    if (denominator <= 0 || denominator > 2 * kMaxH || numerator != denominator + 2 ||
        denominator % 2 == 0) {
      return std::nullopt;
    }
    return from_h((denominator + 1) / 2);
  }

  // The thesis's alpha = 7/5 (h = 3), valid by construction.
  static constexpr NtsmExponent seven_fifths() { return NtsmExponent(3); }

  constexpr int h() const { return h_; }
  constexpr int numerator() const { return 2 * h_ + 1; }
  constexpr int denominator() const { return 2 * h_ - 1; }

  template <typename S>
  constexpr S alpha() const {
    return S(numerator()) / S(denominator());
  }

  template <typename S>
  S pow_alpha(S x) const {
    return signed_power(x, S(numerator()) / S(denominator()));
  }

  template <typename S>
  S pow_two_minus_alpha(S x) const {
    return signed_power(x, S(denominator() - 2) / S(denominator()));
  }

  template <typename S>
  S pow_alpha_minus_one(S x) const {
    if (std::isnan(x)) {
      return x;
    }
    return std::pow(std::fabs(x), S(2) / S(denominator()));
  }

  template <typename S>
  S pow_one_minus_alpha(S x) const {
    if (std::isnan(x)) {
      return x;
    }
    if (x == S(0)) {
      return S(0);
    }
    return std::pow(std::fabs(x), S(-2) / S(denominator()));
  }

  // Element-wise forms for the sliding variables of (4.17)-(4.18) and (5.15)-(5.17).
  template <typename S, int N>
  Vec<S, N> pow_alpha(const Vec<S, N>& x) const {
    return x.unaryExpr([this](S v) { return pow_alpha(v); });
  }
  template <typename S, int N>
  Vec<S, N> pow_two_minus_alpha(const Vec<S, N>& x) const {
    return x.unaryExpr([this](S v) { return pow_two_minus_alpha(v); });
  }
  template <typename S, int N>
  Vec<S, N> pow_alpha_minus_one(const Vec<S, N>& x) const {
    return x.unaryExpr([this](S v) { return pow_alpha_minus_one(v); });
  }
  template <typename S, int N>
  Vec<S, N> pow_one_minus_alpha(const Vec<S, N>& x) const {
    return x.unaryExpr([this](S v) { return pow_one_minus_alpha(v); });
  }

 private:
  constexpr explicit NtsmExponent(int h) : h_(h) {}

  template <typename S>
  static S signed_power(S x, S exponent) {
    if (std::isnan(x)) {
      return x;
    }
    const S magnitude = std::pow(std::fabs(x), exponent);
    return x < S(0) ? -magnitude : magnitude;
  }

  int h_;
};

}  // namespace antsm::math
