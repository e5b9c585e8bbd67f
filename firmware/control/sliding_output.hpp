// What every sliding-mode step reports, filled by the law core (sliding_law_core.hpp): the
// joint torque commanded, kappa(t), the status (saturated, or rejected with zero torque), the
// damped-Jacobian flag and the state published to the neighbours (AgentState for chapters 4-6,
// the TaskMotion of chapter 7); for the adaptive laws also Theta_hat, Phi of (3.29) and
// M_bar^M+. Each law's output adds its own errors, surface and bounds.
#pragma once

#include "firmware/control/joint_pd.hpp"
#include "firmware/math/types.hpp"

namespace antsm::control {

template <int N, typename Published>
struct SlidingStepOutput {
  Vec<double, N> tau = Vec<double, N>::Zero();
  double kappa = 0.0;
  StepStatus status = StepStatus::kOk;
  bool singular = false;
  Published published{};
};

template <int N, typename Published>
struct AdaptiveStepOutput : SlidingStepOutput<N, Published> {
  double theta_hat = 0.0;
  double regressor = 0.0;          // Phi of (3.29)
  double inertia_pinv_norm = 0.0;  // M_bar^M+
};

}  // namespace antsm::control
