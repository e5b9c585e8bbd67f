// A cooperating follower slave of chapter 7 as an arm role (arm_role.hpp): (7.32)-(7.36) on
// the leader's motion mapped to its own grasp (7.22)-(7.23) (a_10 = 1) and the grasp target
// and share h_1 the leader forwards (b_1 = 1), all from the newest SmmsForwardMessage its
// inbox holds. Until the leader is heard from it holds gravity (and its share).
#pragma once

#include "firmware/control/smms/cooperation.hpp"
#include "firmware/control/smms/cooperative_ntsm.hpp"
#include "firmware/node/arm_role.hpp"
#include "firmware/node/roles/smms_step.hpp"
#include "firmware/protocol/agent_inbox.hpp"
#include "firmware/protocol/agent_messages.hpp"

#include <cstdint>
#include <utility>

namespace antsm::node {

template <model::ArmModel A>
class SmmsFollowerRole {
 public:
  static constexpr int kDof = A::kDof;
  static constexpr int kSlaves = control::smms::Cooperation::kSlaves;
  using JointVector = typename A::JointVector;
  using Inbox = protocol::AgentInbox<protocol::SmmsForwardMessage>;

  // leader: the leader's agent index; the follower is slave 1 of the cooperation.
  SmmsFollowerRole(control::smms::Cooperation cooperation, control::smms::CooperativeNtsm<A> law,
                   std::uint8_t leader)
      : cooperation_(std::move(cooperation)), law_(std::move(law)), inbox_(leader) {}
  // The law built in place from law_args (its pose history is too large for a target's
  // stack).
  template <typename... LawArgs>
  SmmsFollowerRole(control::smms::Cooperation cooperation, std::uint8_t leader,
                   std::in_place_t /*tag*/, LawArgs&&... law_args)
      : cooperation_(std::move(cooperation)),
        law_(std::forward<LawArgs>(law_args)...),
        inbox_(leader) {}

  Inbox& inbox() { return inbox_; }
  const Inbox& inbox() const { return inbox_; }

  JointVector step(const JointSample<kDof>& s) {
    namespace cs = control::smms;
    const cs::BaseFrame& base = cooperation_.bases[1];
    cs::CooperativeNtsmInput<kDof> in;
    in.now = s.now;
    in.q = s.q;
    in.qd = s.qd;
    if (inbox_.usable(s.now)) {  // the leader silent under kDrop: as before the first packet
      const protocol::SmmsForwardMessage& p = inbox_.message();
      const TimeNs sent = inbox_.latest().sent;
      const cs::TaskMotion mapped =
          cs::neighbour_motion<kSlaves>(cooperation_.grasp, 1, 0, p.leader);  // (7.22)-(7.23)
      in.neighbours[0] = motion_sample(base.to_local(mapped), sent);
      in.neighbour_count = 1;
      has_target_ = p.target_valid;
      if (p.target_valid) {
        target_ = p.target;
        in.target = motion_sample(base.to_local(p.target), sent);
        in.wrench = base.wrench_to_local(p.wrench);
      }
    }
    last_ = smms_step(law_.step(in));  // (7.32)-(7.36)
    return last_.tau;
  }

  const SmmsStep& last() const { return last_; }
  bool has_target() const { return has_target_; }
  const control::smms::TaskMotion& target() const { return target_; }  // x_1^d as received

 private:
  control::smms::Cooperation cooperation_;
  control::smms::CooperativeNtsm<A> law_;
  Inbox inbox_;
  control::smms::TaskMotion target_{};
  SmmsStep last_{};
  bool has_target_ = false;
};

}  // namespace antsm::node
