// The switching term of the sliding-mode laws: the sign function (3.38), the thesis's vector
// saturation (4.22) with boundary layer Delta (used in its experiments, Delta = 0.08), or an
// element-wise boundary layer.
#pragma once

#include "firmware/math/sign.hpp"

#include <cstdint>

namespace antsm::control {

enum class SwitchingKind : std::uint8_t { kSign, kSaturation, kBoundaryLayer };

struct Switching {
  SwitchingKind kind = SwitchingKind::kSign;
  double delta = 0.08;

  template <int K>
  Vec<double, K> operator()(const Vec<double, K>& s) const {
    switch (kind) {
      case SwitchingKind::kSaturation:
        return math::saturation<double, K>(s, delta);
      case SwitchingKind::kBoundaryLayer:
        return math::boundary_layer<double, K>(s, delta);
      case SwitchingKind::kSign:
        break;
    }
    return math::sgn<double, K>(s);
  }
};

}  // namespace antsm::control
