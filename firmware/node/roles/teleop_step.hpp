// What a chapter-6 law did in a period, for either side and any scheme: the torque, its
// status and, for the sliding-mode laws, the surface, the gain and Theta_hat. And the input
// of the P-like law [88] on either side: the joint state and the other side's newest joint
// angles from the inbox.
#pragma once

#include "firmware/control/joint_pd.hpp"
#include "firmware/control/teleop/p_like.hpp"
#include "firmware/math/types.hpp"
#include "firmware/node/arm_role.hpp"

namespace antsm::node {

struct TeleopStep {
  Vec3 tau = Vec3::Zero();
  Vec3 s = Vec3::Zero();
  double theta_hat = 0.0;
  double kappa = 0.0;
  control::StepStatus status = control::StepStatus::kOk;
};

template <typename Out>
TeleopStep teleop_step(const Out& out) {
  TeleopStep t;
  t.tau = out.tau;
  t.status = out.status;
  if constexpr (requires { out.s; }) {
    t.s = out.s;
    t.kappa = out.kappa;
  }
  if constexpr (requires { out.theta_hat; }) {
    t.theta_hat = out.theta_hat;
  }
  return t;
}

template <int N, typename Inbox>
control::teleop::PLikeInput<N> p_like_input(const JointSample<N>& s, const Inbox& remote) {
  control::teleop::PLikeInput<N> in;
  in.now = s.now;
  in.q = s.q;
  in.qd = s.qd;
  in.remote_valid = remote.usable(s.now);  // false while silent under kDrop
  if (in.remote_valid) {
    in.q_remote = remote.message().q;
  }
  return in;
}

}  // namespace antsm::node
