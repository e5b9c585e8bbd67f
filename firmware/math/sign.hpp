// Sign function (3.38) and the switching-term smoothers: the thesis's vector saturation
// (4.22) and an element-wise boundary layer.
#pragma once

#include "firmware/math/types.hpp"

#include <cmath>

namespace antsm::math {

// sgn of (3.38): 1, 0 or -1. NaN maps to 0, so a corrupted sliding variable never produces
// a full switching torque (the controller flags the NaN separately).
template <typename S>
constexpr S sgn(S x) {
  if (x > S(0)) {
    return S(1);
  }
  if (x < S(0)) {
    return S(-1);
  }
  return S(0);
}

template <typename S, int N>
Vec<S, N> sgn(const Vec<S, N>& x) {
  return x.unaryExpr([](S v) { return sgn(v); });
}

// Vector saturation of (4.22) with boundary-layer width delta:
//   sat(s) = ||s / delta||_1 sgn(s)  if ||s||_1 < delta,   sgn(s) otherwise.
// Inside the layer every component keeps its sign and is scaled by the same factor
// ||s||_1 / delta in [0, 1). A non-positive or non-finite delta degenerates to sgn(s).
template <typename S, int N>
Vec<S, N> saturation(const Vec<S, N>& s, S delta) {
  Vec<S, N> sign = sgn(s);
  if (!(delta > S(0)) || !std::isfinite(delta)) {
    return sign;
  }
  const S l1 = s.template lpNorm<1>();
  if (l1 < delta) {
    return (l1 / delta) * sign;
  }
  return sign;
}

// Element-wise boundary layer: clamp(s_k / delta, -1, 1) per component. Unlike (4.22), a
// small component is not pulled up by a large one. Degenerates to sgn(s) like saturation().
template <typename S, int N>
Vec<S, N> boundary_layer(const Vec<S, N>& s, S delta) {
  if (!(delta > S(0)) || !std::isfinite(delta)) {
    return sgn(s);
  }
  return s.unaryExpr([delta](S v) {
    if (std::isnan(v)) {
      return S(0);
    }
    const S r = v / delta;
    return r > S(1) ? S(1) : (r < S(-1) ? S(-1) : r);
  });
}

}  // namespace antsm::math
