// The master of chapter 6's bilateral teleoperation as an arm role (arm_role.hpp). Each period
// the operator's force f_h (the handle's force sensor, given by the composition) moves the
// impedance reference (6.9), which the master law tracks: (6.10)-(6.12) ours, the same law
// frozen at Theta_hat = 0 for the NTSM baseline of [108]. The environment force fed to (6.9)
// is the prediction (6.8) from the slave's parameters (ours) or the slave's delayed measured
// force ("direct transmission", [108]); the P-like law of [88] has no reference and couples
// the joint angles only. Law is control::teleop::MasterAdaptiveNtsm or PLike.
// The master publishes its task-space state (5.8) and its joint angles (TeleopMasterMessage)
// and reads the slave's TeleopSlaveMessage from its inbox.
#pragma once

#include "firmware/control/task_space_law.hpp"
#include "firmware/control/teleop/force_predictor.hpp"
#include "firmware/control/teleop/impedance_reference.hpp"
#include "firmware/control/teleop/master_adaptive_ntsm.hpp"
#include "firmware/control/teleop/p_like.hpp"
#include "firmware/node/arm_role.hpp"
#include "firmware/node/roles/teleop_step.hpp"
#include "firmware/protocol/agent_inbox.hpp"
#include "firmware/protocol/agent_messages.hpp"

#include <cstdint>
#include <optional>
#include <type_traits>
#include <utility>

namespace antsm::node {

// The environment force the master feeds its reference (6.9).
enum class ForceFeedback : std::uint8_t {
  kNone,       // P-like: no force channel
  kPredicted,  // (6.8) from the slave's Theta_hat_e (ours)
  kDirect,     // the slave's measured force, delayed by T2 ([108])
};

template <model::ArmModel A, typename Law>
class TeleopMasterRole {
 public:
  static constexpr int kDof = A::kDof;
  using JointVector = typename A::JointVector;
  using Inbox = protocol::AgentInbox<protocol::TeleopSlaveMessage>;
  static constexpr bool kPLike = std::is_same_v<Law, control::teleop::PLike<A>>;

  // impedance: the reference generator (6.9) of a sliding-mode master (none for P-like);
  // slave: the slave's agent index (its packets' sender field).
  TeleopMasterRole(A model, Law law,
                   std::optional<control::teleop::ImpedanceReference<3>> impedance,
                   ForceFeedback feedback, std::uint8_t slave)
      : model_(std::move(model)),
        law_(std::move(law)),
        impedance_(std::move(impedance)),
        feedback_(kPLike ? ForceFeedback::kNone : feedback),
        inbox_(slave) {}

  Inbox& inbox() { return inbox_; }
  const Inbox& inbox() const { return inbox_; }
  // The operator's force on the handle this period, N (end effector, base axes).
  void set_operator_force(const Vec3& f_h) { f_h_ = f_h; }

  JointVector step(const JointSample<kDof>& s) {
    message_.q = s.q;
    last_ = TeleopStep{};
    if constexpr (kPLike) {
      last_ = teleop_step(law_.step(p_like_input(s, inbox_)));
      const auto tj = control::task_jacobian<A, 7>(model_, s.q, s.qd);
      message_.state.pose = tj.pose;
      message_.state.pose_rate = tj.pose_rate;
    } else if (!impedance_.has_value()) {
      // A sliding-mode master built without its reference generator (6.9) has nothing to
      // track: it commands no torque (last_ as reset above) and publishes nothing new.
    } else {
      auto& impedance = *impedance_;
      const Vec3 x = model_.forward_kinematics(s.q).p;
      const Vec3 xd = model_.geometric_jacobian(s.q).template topRows<3>() * s.qd;
      force_feedback(s.now, x, xd);
      reference_ = impedance.step(s.now, f_h_, force_used_).reference;  // (6.9)
      control::teleop::MasterInput<kDof> in;
      in.now = s.now;
      in.q = s.q;
      in.qd = s.qd;
      in.f_h = f_h_;
      in.reference = reference_;
      const auto out = law_.step(in);
      last_ = teleop_step(out);
      message_.state = out.published;
    }
    return last_.tau;
  }

  const protocol::TeleopMasterMessage& message() const { return message_; }
  const TeleopStep& last() const { return last_; }
  bool has_reference() const { return impedance_.has_value(); }
  const control::teleop::TaskReference<3>& reference() const { return reference_; }
  // The environment force this side fed (6.9) last period: predicted (ours), measured (NTSM).
  const Vec3& force_used() const { return force_used_; }
  bool force_valid() const { return force_valid_; }

 private:
  void force_feedback(TimeNs now, const Vec3& x, const Vec3& xd) {
    force_valid_ = false;
    force_used_.setZero();
    if (!inbox_.usable(now)) {  // silent under kDrop: no force fed back, as before the first
      return;
    }
    const protocol::TeleopSlaveMessage& p = inbox_.message();
    if (feedback_ == ForceFeedback::kPredicted) {
      predictor_.receive(p.environment);
      const control::teleop::ForcePrediction<3> f = predictor_.step(now, x, xd);  // (6.8)
      force_valid_ = f.valid;
      force_used_ = f.predicted;
    } else if (feedback_ == ForceFeedback::kDirect) {
      force_valid_ = true;
      force_used_ = p.f_e;
    }
  }

  A model_;
  Law law_;
  std::optional<control::teleop::ImpedanceReference<3>> impedance_;
  ForceFeedback feedback_;
  Inbox inbox_;
  control::teleop::ForcePredictor<3> predictor_{};
  control::teleop::TaskReference<3> reference_{};
  protocol::TeleopMasterMessage message_{};
  TeleopStep last_{};
  Vec3 f_h_ = Vec3::Zero();
  Vec3 force_used_ = Vec3::Zero();
  bool force_valid_ = false;
};

}  // namespace antsm::node
