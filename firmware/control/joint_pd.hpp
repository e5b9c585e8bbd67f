// Joint-space PD law with gravity compensation, the baseline of the first demo:
//   tau = Kp (q_ref - q) + Kd (qd_ref - qd) + G_nominal(q),
// clipped to the arm's torque limits. A non-finite input commands zero torque (safe state)
// and is reported, never passed through.
#pragma once

#include "firmware/control/torque_limit.hpp"
#include "firmware/model/arm_model.hpp"

#include <cstdint>
#include <utility>

namespace antsm::control {

enum class StepStatus : std::uint8_t { kOk, kSaturated, kRejectedNonFinite };

template <model::ArmModel A>
class JointPd {
 public:
  using JointVector = typename A::JointVector;

  struct Gains {
    JointVector kp = JointVector::Zero();
    JointVector kd = JointVector::Zero();
    bool gravity_compensation = true;
  };

  JointPd(A nominal, Gains gains) : model_(std::move(nominal)), gains_(std::move(gains)) {}

  StepStatus step(const JointVector& q, const JointVector& qd, const JointVector& q_ref,
                  const JointVector& qd_ref, JointVector& tau) const {
    if (!q.allFinite() || !qd.allFinite() || !q_ref.allFinite() || !qd_ref.allFinite()) {
      tau.setZero();
      return StepStatus::kRejectedNonFinite;
    }
    tau = gains_.kp.cwiseProduct(q_ref - q) + gains_.kd.cwiseProduct(qd_ref - qd);
    if (gains_.gravity_compensation) {
      tau += model_.gravity(q);
    }
    return clip_torque<A::kDof>(tau, model_.limits().torque_max) ? StepStatus::kSaturated
                                                                 : StepStatus::kOk;
  }

  const Gains& gains() const { return gains_; }

 private:
  A model_;
  Gains gains_;
};

}  // namespace antsm::control
