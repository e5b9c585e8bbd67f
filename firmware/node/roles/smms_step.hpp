// What a chapter-7 law did in a period, for any of the three roles: the torque, its status,
// the pose error e, Theta_hat and (the slaves) B_sd and whether it still waits for a sender.
#pragma once

#include "firmware/control/joint_pd.hpp"
#include "firmware/control/smms/task_motion.hpp"
#include "firmware/math/types.hpp"

namespace antsm::node {

struct SmmsStep {
  Vec3 tau = Vec3::Zero();
  Vec6 e = Vec6::Zero();
  double theta_hat = 0.0;
  double self_delay_bound = 0.0;
  control::StepStatus status = control::StepStatus::kOk;
  bool waiting = false;
};

template <typename Out>
SmmsStep smms_step(const Out& out) {
  SmmsStep st;
  st.tau = out.tau;
  st.e = out.e;
  st.theta_hat = out.theta_hat;
  st.status = out.status;
  if constexpr (requires { out.bounds; }) {
    st.self_delay_bound = out.bounds.self_delay;
    st.waiting = out.waiting;
  }
  return st;
}

// A motion received over the network (or forwarded) as the laws' sample, weight 1.
inline control::smms::MotionSample motion_sample(const control::smms::TaskMotion& m, TimeNs sent) {
  control::smms::MotionSample s;
  s.weight = 1.0;
  s.motion = m;
  s.sent = sent;
  s.valid = true;
  return s;
}

}  // namespace antsm::node
