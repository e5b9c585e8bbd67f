// Leader-following consensus PD in task space, a baseline for the networked scenarios:
// feedback without self-delay (4.3) on the translational position and velocity,
//   e_p = sum_j a_ij (p_i - p_j(t - T_ij)) + b_i (p_i - p_0(t - T_i0))
//   e_v = sum_j a_ij (p_i_dot - p_j_dot(t - T_ij)) + b_i (p_i_dot - p_0_dot(t - T_i0)),
//   u = -(Kp e_p + Kd e_v) / (sum_j a_ij + b_i),   tau = J_p^T u + G_nominal(q),
// clipped to the torque limits. Neighbours whose first packet has not arrived are left out.
// Non-finite inputs command zero torque and are reported.
#pragma once

#include "firmware/control/agent_state.hpp"
#include "firmware/control/joint_pd.hpp"
#include "firmware/control/torque_limit.hpp"
#include "firmware/model/arm_model.hpp"

#include <utility>

namespace antsm::control {

template <model::ArmModel A>
class ConsensusPd {
 public:
  static constexpr int kDof = A::kDof;
  using JointVector = typename A::JointVector;

  struct Gains {
    Vec3 kp = Vec3::Zero();  // N/m
    Vec3 kd = Vec3::Zero();  // N s/m
  };

  struct Output {
    JointVector tau = JointVector::Zero();
    Vec3 e_p = Vec3::Zero();
    Vec3 e_v = Vec3::Zero();
    StepStatus status = StepStatus::kOk;
  };

  ConsensusPd(A nominal, Gains gains) : model_(std::move(nominal)), gains_(std::move(gains)) {}

  Output step(const FollowerInput<kDof>& in) const {
    Output out;
    if (!in.q.allFinite() || !in.qd.allFinite()) {
      out.status = StepStatus::kRejectedNonFinite;
      return out;
    }
    const Mat<double, 3, kDof> jp = model_.geometric_jacobian(in.q).template topRows<3>();
    const Vec3 p = model_.forward_kinematics(in.q).p;
    const Vec3 v = jp * in.qd;
    double w = 0.0;
    const auto add = [&](const NeighbourSample& n) {
      if (!n.valid || !(n.weight > 0.0)) {
        return;
      }
      out.e_p += n.weight * (p - n.state.position());
      out.e_v += n.weight * (v - n.state.velocity());
      w += n.weight;
    };
    for (int k = 0; k < in.neighbour_count && k < kMaxNeighbours; ++k) {
      add(in.neighbours[static_cast<std::size_t>(k)]);
    }
    add(in.leader);
    if (!out.e_p.allFinite() || !out.e_v.allFinite()) {
      out = Output{};
      out.status = StepStatus::kRejectedNonFinite;
      return out;
    }
    Vec3 u = Vec3::Zero();
    if (w > 0.0) {
      u = -(gains_.kp.cwiseProduct(out.e_p) + gains_.kd.cwiseProduct(out.e_v)) / w;
    }
    out.tau = jp.transpose() * u + model_.gravity(in.q);
    if (clip_torque<kDof>(out.tau, model_.limits().torque_max)) {
      out.status = StepStatus::kSaturated;
    }
    return out;
  }

 private:
  A model_;
  Gains gains_;
};

}  // namespace antsm::control
