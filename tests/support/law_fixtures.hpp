// Inputs that several law unit tests share: the 1 kHz control period of chapters 6 and 7, the
// half-model uncertainty of §6.3 and a peer state that moves in translation only.
#pragma once

#include "firmware/control/agent_state.hpp"
#include "firmware/math/types.hpp"
#include "firmware/model/model_uncertainty.hpp"
#include "firmware/model/phantom_omni.hpp"

namespace antsm::test {

inline constexpr TimeNs kControlPeriod = 1'000'000;  // 1 kHz

// ΔM = M/2 (§6.3): the controller knows half of the true dynamics.
inline model::ScaledArm<model::PhantomOmni> half_omni_model() {
  return {model::PhantomOmni(), {0.5, 0.5, 0.5}};
}

// A peer's state with position x, velocity v and acceleration a, orientation at rest.
inline control::AgentState translation_state(const Vec3& x, const Vec3& v, const Vec3& a) {
  control::AgentState s;
  s.pose.head<3>() = x;
  s.pose_rate.head<3>() = v;
  s.pose_accel.head<3>() = a;
  return s;
}

}  // namespace antsm::test
