// The leader slave of chapter 7 as an arm role (arm_role.hpp). Each period it takes the newest
// master motion its inbox holds, x_m(t - T_m0), as the object's desired motion (Remark 7.2;
// until the master is heard from it holds the object where it is, at rest), allocates the
// object wrench (7.15) by Lemma 7.1, tracks its grasp of the object (7.16)-(7.18) with
// (7.27)-(7.31) and its share h_0, and estimates the wrench its wrist sensor measures
// (7.4)-(7.6; the measurement is given by the composition). It sends the follower the
// follower's grasp target and share h_1 with its own motion (SmmsForwardMessage), and the
// master its estimator's parameters (SmmsWrenchMessage).
#pragma once

#include "firmware/control/smms/cooperation.hpp"
#include "firmware/control/smms/leader_ntsm.hpp"
#include "firmware/control/smms/wrench_allocation.hpp"
#include "firmware/control/smms/wrench_estimation.hpp"
#include "firmware/node/arm_role.hpp"
#include "firmware/node/roles/smms_step.hpp"
#include "firmware/protocol/agent_inbox.hpp"
#include "firmware/protocol/agent_messages.hpp"

#include <cstdint>
#include <utility>

namespace antsm::node {

template <model::ArmModel A>
class SmmsLeaderRole {
 public:
  static constexpr int kDof = A::kDof;
  static constexpr int kSlaves = control::smms::Cooperation::kSlaves;
  using JointVector = typename A::JointVector;
  using Inbox = protocol::AgentInbox<protocol::SmmsMotionMessage>;

  // master: the master's agent index.
  SmmsLeaderRole(A model, control::smms::Cooperation cooperation, control::smms::LeaderNtsm<A> law,
                 control::smms::WrenchAllocation<kSlaves> allocator,
                 control::smms::WrenchEstimator estimator, std::uint8_t master)
      : model_(std::move(model)),
        cooperation_(std::move(cooperation)),
        law_(std::move(law)),
        allocator_(allocator),
        estimator_(std::move(estimator)),
        inbox_(master) {}
  // The law built in place from law_args (its pose history is too large for a target's
  // stack).
  template <typename... LawArgs>
  SmmsLeaderRole(A model, control::smms::Cooperation cooperation,
                 control::smms::WrenchAllocation<kSlaves> allocator,
                 control::smms::WrenchEstimator estimator, std::uint8_t master,
                 std::in_place_t /*tag*/, LawArgs&&... law_args)
      : model_(std::move(model)),
        cooperation_(std::move(cooperation)),
        law_(std::forward<LawArgs>(law_args)...),
        allocator_(allocator),
        estimator_(std::move(estimator)),
        inbox_(master) {}

  Inbox& inbox() { return inbox_; }
  const Inbox& inbox() const { return inbox_; }
  // The wrench the leader applies to the object this period (its wrist sensor), world axes.
  void set_measured_wrench(const Vec6& h) { measured_ = h; }

  JointVector step(const JointSample<kDof>& s) {
    namespace cs = control::smms;
    const cs::Cooperation& c = cooperation_;
    TimeNs sent = s.now;
    if (inbox_.usable(s.now)) {
      object_target_ = inbox_.message().motion;  // Remark 7.2: x_O = x_m(t - T_m0)
      sent = inbox_.latest().sent;
    } else if (has_target_) {
      // The master silent under kDrop: hold the object where it was last commanded, at rest.
      object_target_.twist.setZero();
      object_target_.accel.setZero();
    } else {
      object_target_ = cs::object_motion_from_arm<kSlaves>(c.grasp, 0, world_motion(s.q, s.qd));
      object_target_.twist.setZero();
      object_target_.accel.setZero();
    }
    has_target_ = true;
    object_wrench_ = c.object_wrench(object_target_);  // (7.15)
    allocation_ =
        allocator_.allocate(cs::world_offsets<kSlaves>(c.grasp, object_target_.orientation()),
                            object_wrench_);  // Lemma 7.1
    cs::LeaderNtsmInput<kDof> in;
    in.now = s.now;
    in.q = s.q;
    in.qd = s.qd;
    in.target =
        motion_sample(base().to_local(cs::grasp_motion<kSlaves>(c.grasp, 0, object_target_)), sent);
    in.wrench = base().wrench_to_local(allocation_.wrench[0]);
    forward_.target = cs::grasp_motion<kSlaves>(c.grasp, 1, object_target_);
    forward_.wrench = allocation_.wrench[1];
    forward_.target_valid = true;
    const auto out = law_.step(in);  // (7.27)-(7.31)
    last_ = smms_step(out);
    // The law's own pose and twist of this arm (its twist rate is not sent: zero).
    cs::TaskMotion local;
    local.pose = out.published.pose;
    local.twist = out.published.twist;
    const cs::TaskMotion self = base().to_world(local);
    forward_.leader = self;
    cs::estimate_wrench(estimator_, s.now, self, measured_);  // (7.4)-(7.6)
    wrench_.wrench = cs::wrench_packet(estimator_, s.now, self);
    return last_.tau;
  }

  const protocol::SmmsForwardMessage& forward() const { return forward_; }
  const protocol::SmmsWrenchMessage& wrench_message() const { return wrench_; }
  const SmmsStep& last() const { return last_; }
  bool has_target() const { return has_target_; }
  const control::smms::TaskMotion& object_target() const { return object_target_; }  // x_O^d
  const control::smms::AllocationOutput<kSlaves>& allocation() const { return allocation_; }
  const Vec6& object_wrench() const { return object_wrench_; }  // h_O of (7.15)

 private:
  const control::smms::BaseFrame& base() const { return cooperation_.bases[0]; }

  // This arm's pose and twist in the world (its twist rate zero).
  control::smms::TaskMotion world_motion(const JointVector& q, const JointVector& qd) const {
    control::smms::TaskMotion local;
    local.pose = model_.forward_kinematics(q).stacked();
    local.twist = model_.geometric_jacobian(q) * qd;
    return base().to_world(local);
  }

  A model_;
  control::smms::Cooperation cooperation_;
  control::smms::LeaderNtsm<A> law_;
  control::smms::WrenchAllocation<kSlaves> allocator_;
  control::smms::WrenchEstimator estimator_;
  Inbox inbox_;
  control::smms::TaskMotion object_target_{};
  control::smms::AllocationOutput<kSlaves> allocation_{};
  Vec6 object_wrench_ = Vec6::Zero();
  Vec6 measured_ = Vec6::Zero();
  protocol::SmmsForwardMessage forward_{};
  protocol::SmmsWrenchMessage wrench_{};
  SmmsStep last_{};
  bool has_target_ = false;
};

}  // namespace antsm::node
