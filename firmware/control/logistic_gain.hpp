// The switching gain kappa_i of the (adaptive) NTSM laws: a constant, or the time-varying
// logistic gains of §5.2.4, with t the time since the controller engaged.
//   logistic (5.18):        f(t) = a + L / (1 + e^(-p (t - t_sm)))
//   full logistic (5.19):   kappa(t) = kappa0 + L1 / (1 + e^(-p (t - t_sm)))      0 <= t <= 2 t_sm
//                           kappa(t) = L2 / (1 + e^(-p (t - 1.8 t_sm)))             t > 2 t_sm
//   half logistic (5.20):   kappa(t) = kappa0 + L1 / (1 + e^(-p (t - t_sm)))      0 <= t <= t_sm
//                           kappa(t) = kappa0 + L1 / 2                              t > t_sm
// The thesis treats the base e as a tuning parameter (§5.3.2 uses e = 1.1), so it is one here
// (default Euler's number). The jump of (5.19) at 2 t_sm is intended: the impulse that breaks
// the static friction.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>

namespace antsm::control {

// (5.18) with base b: a + L / (1 + b^(-p (t - t_mid))), overflow-safe.
inline double logistic(double a, double l, double base, double p, double t, double t_mid) {
  const double x = -p * (t - t_mid) * std::log(base);
  if (x > 700.0) {
    return a;
  }
  return a + l / (1.0 + std::exp(x));
}

enum class GainKind : std::uint8_t { kConstant, kFullLogistic, kHalfLogistic };

struct SwitchingGain {
  GainKind kind = GainKind::kConstant;
  double kappa0 = 1.0;  // the constant gain, or kappa(0) of the logistic forms
  double l1 = 0.0;
  double l2 = 0.0;
  double p = 1000.0;
  double t_sm = 0.13;
  double base = std::numbers::e;

  double at(double t) const {
    switch (kind) {
      case GainKind::kFullLogistic:
        return t <= 2.0 * t_sm ? logistic(kappa0, l1, base, p, t, t_sm)
                               : logistic(0.0, l2, base, p, t, 1.8 * t_sm);
      case GainKind::kHalfLogistic:
        return t <= t_sm ? logistic(kappa0, l1, base, p, t, t_sm) : kappa0 + 0.5 * l1;
      case GainKind::kConstant:
        break;
    }
    return kappa0;
  }
};

}  // namespace antsm::control
