// Theta_hat, the adaptive laws' estimate of the uncertainty bound Theta of (3.29). The laws
// (5.17), Theorem 6.1, (6.19), (7.12), (7.31), (7.36) are printed for the error
// Theta_tilde = Theta - Theta_hat, so the estimate only grows; it is integrated by explicit
// Euler over the control period, and an optional ceiling (theta_max, +inf by default as in
// the thesis) bounds it as a real controller should. A non-finite rate or a period that did
// not advance leaves it unchanged.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

namespace antsm::control {

inline constexpr double kUnboundedTheta = std::numeric_limits<double>::infinity();

class AdaptiveEstimate {
 public:
  AdaptiveEstimate(double theta0, double theta_max) : theta_(theta0), theta_max_(theta_max) {}

  void integrate(double rate, double dt) {
    if (std::isfinite(rate) && dt > 0.0) {
      theta_ = std::min(theta_max_, theta_ + rate * dt);
    }
  }
  double value() const { return theta_; }

 private:
  double theta_;
  double theta_max_;
};

}  // namespace antsm::control
