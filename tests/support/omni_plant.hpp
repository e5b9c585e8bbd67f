// The true Phantom Omni (Table 3.3) for the law tests of chapters 6 and 7, independent of the
// laws' models: joint torques and an end-effector wrench h = [f; t] (N, N m) acting through
// the geometric Jacobian, with the task-space friction (3.27) of §6.3 when asked,
//   M qdd + C qd + G + tau_f = tau + J^T h,
// two RK4 steps per call; and the full-pose motion of a joint trajectory.
#pragma once

#include "firmware/control/smms/task_motion.hpp"
#include "firmware/math/rk4.hpp"
#include "firmware/model/friction.hpp"
#include "firmware/model/joint_dynamics.hpp"
#include "firmware/model/phantom_omni.hpp"

#include <cmath>

namespace antsm::test {

using control::smms::TaskMotion;

struct OmniPlant {
  model::PhantomOmni arm{};
  bool friction = false;  // the thesis's task-space friction of §6.3
  Vec3 q = Vec3::Zero();
  Vec3 qd = Vec3::Zero();

  void advance(const Vec3& tau, const Vec6& h, double dt) {
    using State = Vec<double, 6>;
    State x;
    x << q, qd;
    const auto rhs = [&](double /*t*/, const State& s) {
      const Vec3 qs = s.head<3>();
      const Vec3 qds = s.tail<3>();
      const Mat<double, 6, 3> j = arm.geometric_jacobian(qs);
      Vec3 net = tau + j.transpose() * h;
      if (friction) {
        net -= model::thesis_friction_torque<3>(model::kThesisFriction, j.topRows<3>(), qds);
      }
      State d;
      d << qds, model::forward_dynamics(arm, qs, qds, net);
      return d;
    };
    for (int k = 0; k < 2; ++k) {
      x = math::rk4_step(rhs, 0.0, x, dt / 2);
    }
    q = x.head<3>();
    qd = x.tail<3>();
  }
  // A force alone on the end effector (N).
  void advance_force(const Vec3& tau, const Vec3& f, double dt) {
    Vec6 h;
    h << f, Vec3::Zero();
    advance(tau, h, dt);
  }
  Vec3 position() const { return arm.forward_kinematics(q).p; }
};

// The motion of the Omni's end effector along q(t): pose, twist J qd, rate J qdd + J_dot qd.
inline TaskMotion omni_motion(const Vec3& q, const Vec3& qd, const Vec3& qdd) {
  const model::PhantomOmni arm;
  TaskMotion m;
  m.pose = arm.forward_kinematics(q).stacked();
  const Mat<double, 6, 3> j = arm.geometric_jacobian(q);
  m.twist = j * qd;
  m.accel = j * qdd + arm.geometric_jacobian_derivative(q, qd) * qd;
  return m;
}

// A smooth reachable joint trajectory about q0 (amplitudes about 0.1 rad, periods of seconds).
struct JointTrajectory {
  Vec3 q0 = Vec3(0.0, 0.6, -1.2);
  Vec3 amplitude = Vec3(0.1, 0.08, -0.1);
  Vec3 rate = Vec3(0.8, 1.1, 0.6);  // rad/s

  TaskMotion at(double t) const {
    Vec3 q;
    Vec3 qd;
    Vec3 qdd;
    for (int k = 0; k < 3; ++k) {
      const double w = rate(k);
      q(k) = q0(k) + amplitude(k) * std::sin(w * t);
      qd(k) = amplitude(k) * w * std::cos(w * t);
      qdd(k) = -amplitude(k) * w * w * std::sin(w * t);
    }
    return omni_motion(q, qd, qdd);
  }
};

}  // namespace antsm::test
