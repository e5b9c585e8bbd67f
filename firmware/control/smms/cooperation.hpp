// What the cooperating slaves of §7.2.2 share about their task, fixed at set-up: the grasp
// geometry (7.16)-(7.19), each slave's base frame in the world, the object (7.13)-(7.14), the
// allocation coefficients of Lemma 7.1 and the slaves' drive limits. Every SMMS role holds a
// copy (firmware/node/roles/smms_*_role.hpp).
#pragma once

#include "firmware/control/smms/base_frame.hpp"
#include "firmware/control/smms/grasp.hpp"
#include "firmware/control/smms/object_dynamics.hpp"
#include "firmware/control/smms/wrench_allocation.hpp"
#include "firmware/math/quaternion.hpp"

#include <cstddef>

namespace antsm::control::smms {

inline constexpr int kCooperatingSlaves = 2;  // the leader (0) and one follower (1)

struct Cooperation {
  static constexpr int kSlaves = kCooperatingSlaves;
  GraspGeometry<kSlaves> grasp{};
  PerArm<BaseFrame, kSlaves> bases{};
  ObjectParameters object{};
  AllocationConfig<kSlaves> allocation = AllocationConfig<kSlaves>::equal();
  // false: "no torque produced from the object dynamics" (§7.3), (7.15) keeps its force part.
  bool object_torque = false;

  // The share of the object's mass slave i carries as a payload: zeta_i m_O, the force part
  // of its allocated wrench (Lemma 7.1; the lambda coupling term, below 1e-3 N here, is left
  // out).
  double payload(int i) const {
    return allocation.zeta[static_cast<std::size_t>(i)] * object.mass_kg;
  }

  // The slaves placed for the master's pose xi_p (the placement pose): the grasp offsets r_i
  // given in world axes for the object at that pose become r_i = R(xi_p)^T r_i^W in the object
  // frame, and slave i's base sits at r_i^W from the master's, upright and unrotated. With the
  // master's joint angles each slave's end effector is then exactly at its grasp of the object
  // at the master's pose (Remark 7.2: x_O = x_m).
  void place(const Quatd& xi_p, const PerArm<Vec3, kSlaves>& world_offsets) {
    const Mat3 r = math::rotation_matrix<double>(xi_p);
    for (std::size_t i = 0; i < world_offsets.size(); ++i) {
      grasp.offset_m[i] = r.transpose() * world_offsets[i];
      bases[i].origin_m = world_offsets[i];
    }
  }

  // (7.15) at the object's motion x_o, with the §7.3 assumption when object_torque is false.
  Vec6 object_wrench(const TaskMotion& x_o) const {
    Vec6 h = control::smms::object_wrench(object, x_o);
    if (!object_torque) {
      h.tail<3>().setZero();
    }
    return h;
  }
};

}  // namespace antsm::control::smms
