// The slave of chapter 6's bilateral teleoperation as an arm role (arm_role.hpp). Each period
// it follows the newest master state its inbox holds, x_m(t - T1(t)): (6.13)-(6.19) ours, the
// NTSM of [108] without self-delay, or the joint-space P-like law of [88] on the master's
// joint angles. It measures the environment force f_e (its force sensor, given by the
// composition) and, ours, estimates the environment's parameters (6.5)-(6.6), which it sends
// instead of the force; the NTSM baseline sends the measured force itself ("direct
// transmission"), P-like only its joint angles (TeleopSlaveMessage).
// Law is control::teleop::SlaveAdaptiveNtsm, NtsmNoSelfDelay or PLike.
#pragma once

#include "firmware/control/teleop/force_estimator.hpp"
#include "firmware/control/teleop/ntsm_no_self_delay.hpp"
#include "firmware/control/teleop/p_like.hpp"
#include "firmware/control/teleop/slave_adaptive_ntsm.hpp"
#include "firmware/node/arm_role.hpp"
#include "firmware/node/roles/teleop_step.hpp"
#include "firmware/protocol/agent_inbox.hpp"
#include "firmware/protocol/agent_messages.hpp"

#include <cstdint>
#include <optional>
#include <type_traits>
#include <utility>

namespace antsm::node {

template <model::ArmModel A, typename Law>
class TeleopSlaveRole {
 public:
  static constexpr int kDof = A::kDof;
  using JointVector = typename A::JointVector;
  using Inbox = protocol::AgentInbox<protocol::TeleopMasterMessage>;
  static constexpr bool kPLike = std::is_same_v<Law, control::teleop::PLike<A>>;

  // estimator: (6.5)-(6.6) for ours (none otherwise); transmit_force: send the measured f_e
  // (the NTSM baseline); master: the master's agent index.
  TeleopSlaveRole(A model, Law law, std::optional<control::teleop::ForceEstimator<3>> estimator,
                  bool transmit_force, std::uint8_t master)
      : model_(std::move(model)),
        law_(std::move(law)),
        estimator_(std::move(estimator)),
        transmit_force_(transmit_force),
        inbox_(master) {}
  // The law built in place from law_args (a law with a pose history is too large for a
  // target's stack).
  template <typename... LawArgs>
  TeleopSlaveRole(A model, std::optional<control::teleop::ForceEstimator<3>> estimator,
                  bool transmit_force, std::uint8_t master, std::in_place_t /*tag*/,
                  LawArgs&&... law_args)
      : model_(std::move(model)),
        law_(std::forward<LawArgs>(law_args)...),
        estimator_(std::move(estimator)),
        transmit_force_(transmit_force),
        inbox_(master) {}

  Inbox& inbox() { return inbox_; }
  const Inbox& inbox() const { return inbox_; }
  // The environment force the slave's sensor measures this period, N (§6.1: f_e measurable).
  void set_environment_force(const Vec3& f_e) { f_e_ = f_e; }

  JointVector step(const JointSample<kDof>& s) {
    message_.q = s.q;
    message_.f_e = transmit_force_ ? f_e_ : Vec3::Zero();
    last_ = TeleopStep{};
    if constexpr (kPLike) {
      last_ = teleop_step(law_.step(p_like_input(s, inbox_)));
    } else {
      control::teleop::SlaveInput<kDof> in;
      in.now = s.now;
      in.q = s.q;
      in.qd = s.qd;
      in.f_e = f_e_;
      in.master.weight = 1.0;
      in.master.valid = inbox_.usable(s.now);  // silent under kDrop: as before the first
      if (in.master.valid) {
        in.master.state = inbox_.message().state;
        in.master.sent = inbox_.latest().sent;
      }
      const auto out = law_.step(in);
      last_ = teleop_step(out);
      if constexpr (requires { out.bounds; }) {
        bounds_ = out.bounds;
      }
      estimate(s.now, out.published);
    }
    return last_.tau;
  }

  const protocol::TeleopSlaveMessage& message() const { return message_; }
  const TeleopStep& last() const { return last_; }
  const control::teleop::SlaveBounds& bounds() const { return bounds_; }
  const Vec3& measured_force() const { return f_e_; }

 private:
  // x_s, x_s_dot of the law's step: (6.5)-(6.6) on them and the measured force (ours).
  void estimate(TimeNs now, const control::AgentState& self) {
    if (!estimator_) {
      return;
    }
    const Vec3 x = self.position();
    const Vec3 xd = self.velocity();
    const control::teleop::ForceEstimate<3> e = estimator_->step(now, x, xd, f_e_);
    message_.environment.theta = e.theta;  // (6.5)-(6.6)
    message_.environment.position = x;
    message_.environment.velocity = xd;
    message_.environment.sent = now;
    message_.environment.valid = true;
  }

  A model_;
  Law law_;
  std::optional<control::teleop::ForceEstimator<3>> estimator_;
  bool transmit_force_;
  Inbox inbox_;
  protocol::TeleopSlaveMessage message_{};
  TeleopStep last_{};
  control::teleop::SlaveBounds bounds_{};
  Vec3 f_e_ = Vec3::Zero();
};

}  // namespace antsm::node
