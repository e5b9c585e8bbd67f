// Skew-symmetric matrix S(.) of §3.2.4: S(a) b = a x b.
#pragma once

#include "firmware/math/types.hpp"

namespace antsm::math {

template <typename S>
Mat<S, 3, 3> skew(const Vec<S, 3>& e) {
  Mat<S, 3, 3> m;
  m << S(0), -e(2), e(1),  //
      e(2), S(0), -e(0),   //
      -e(1), e(0), S(0);
  return m;
}

// Inverse of skew() for a skew-symmetric argument: vee(S(a)) = a.
template <typename S>
Vec<S, 3> vee(const Mat<S, 3, 3>& m) {
  return Vec<S, 3>(m(2, 1), m(0, 2), m(1, 0));
}

}  // namespace antsm::math
