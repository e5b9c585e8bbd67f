// Placement of an arm's base in the world frame (Remark 7.3: each slave controls its end effector
// in its own base frame, while the grasp kinematics (7.16)-(7.23) and the object wrench live in
// the world frame). A base is p_w = o + R(xi_b) p_b, xi_w = xi_b (x) xi_local; twists, twist
// rates and wrenches rotate with R(xi_b) (a fixed base: no transport terms).
#pragma once

#include "firmware/control/smms/task_motion.hpp"
#include "firmware/math/quaternion.hpp"

namespace antsm::control::smms {

struct BaseFrame {
  Vec3 origin_m = Vec3::Zero();                   // o: base origin in the world
  Quatd orientation = Quatd(1.0, 0.0, 0.0, 0.0);  // xi_b: base axes in the world

  Mat3 rotation() const { return math::rotation_matrix<double>(orientation); }

  TaskMotion to_world(const TaskMotion& local) const {
    const Mat3 r = rotation();
    TaskMotion w;
    w.pose << origin_m + r * local.position(),
        math::quat_product<double>(orientation, local.orientation());
    w.twist << r * local.twist.head<3>(), r * local.twist.tail<3>();
    w.accel << r * local.accel.head<3>(), r * local.accel.tail<3>();
    return w;
  }

  TaskMotion to_local(const TaskMotion& world) const {
    const Mat3 rt = rotation().transpose();
    TaskMotion l;
    l.pose << rt * (world.position() - origin_m),
        math::quat_product<double>(math::conjugate<double>(orientation), world.orientation());
    l.twist << rt * world.twist.head<3>(), rt * world.twist.tail<3>();
    l.accel << rt * world.accel.head<3>(), rt * world.accel.tail<3>();
    return l;
  }

  // A wrench [f; t] expressed in world axes, in base axes (same point of application).
  Vec6 wrench_to_local(const Vec6& h_world) const {
    const Mat3 rt = rotation().transpose();
    Vec6 h;
    h << rt * h_world.head<3>(), rt * h_world.tail<3>();
    return h;
  }
};

}  // namespace antsm::control::smms
