// The gains every sliding-mode law of chapters 4-7 is configured with, so each law's config
// names only its own: the exponent alpha = (2h+1)/(2h-1) and beta of the surface
// s = e + beta e_dot^alpha, the switching gain kappa (constant or logistic, logistic_gain.hpp)
// and the switching function (sgn, or the saturation (4.22)); for the adaptive laws also
// Theta_hat(0) and an optional ceiling on the estimate (adaptive_estimate.hpp).
#pragma once

#include "firmware/control/adaptive_estimate.hpp"
#include "firmware/control/logistic_gain.hpp"
#include "firmware/control/switching.hpp"
#include "firmware/math/ntsm_power.hpp"

namespace antsm::control {

struct SlidingGains {
  math::NtsmExponent alpha = math::NtsmExponent::seven_fifths();
  double beta = 1.0;
  SwitchingGain kappa{};
  Switching switching{};
};

struct AdaptiveGains : SlidingGains {
  double theta0 = 0.0;
  double theta_max = kUnboundedTheta;
};

}  // namespace antsm::control
