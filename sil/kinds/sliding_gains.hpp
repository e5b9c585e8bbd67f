// The gains every sliding-mode law takes from its scenario table ([controller], [teleop],
// [smms]): alpha = (2h + 1)/(2h - 1) (the table's alpha or alpha_h), beta, kappa (constant or
// logistic) and the switching function, into any law's configuration.
#pragma once

#include "firmware/control/logistic_gain.hpp"
#include "firmware/control/switching.hpp"
#include "firmware/math/ntsm_power.hpp"

namespace antsm::sil {

template <typename Config>
Config sliding_gains(int alpha_h, double beta, const control::SwitchingGain& kappa,
                     const control::Switching& switching) {
  Config c;
  c.alpha = math::NtsmExponent::from_h(alpha_h).value();  // the loader checked its range
  c.beta = beta;
  c.kappa = kappa;
  c.switching = switching;
  return c;
}

// The same from a table that names them alpha_h, beta, kappa and switching ([teleop], [smms]).
template <typename Config, typename Spec>
Config sliding_gains(const Spec& s) {
  return sliding_gains<Config>(s.alpha_h, s.beta, s.kappa, s.switching);
}

}  // namespace antsm::sil
