// The master of chapter 7's single-master-multiple-slave system as an arm role
// (arm_role.hpp). Each period the operator's wrench h_h and the desired joint motion q_d(t)
// (the handle and the operator's plan, given by the composition) and the prediction (7.7) of
// the leader's wrench from its estimator parameters (the inbox) move the joint-space impedance
// reference (7.3), which the full-pose law (7.11)-(7.12) tracks. The master publishes its
// motion with the twist rate filtered from its twist (SmmsMotionMessage): the object's
// desired motion at the leader (Remark 7.2).
#pragma once

#include "firmware/control/smms/joint_impedance.hpp"
#include "firmware/control/smms/master_ntsm.hpp"
#include "firmware/control/smms/wrench_estimation.hpp"
#include "firmware/math/filtered_differentiator.hpp"
#include "firmware/node/arm_role.hpp"
#include "firmware/node/roles/smms_step.hpp"
#include "firmware/protocol/agent_inbox.hpp"
#include "firmware/protocol/agent_messages.hpp"

#include <cstdint>
#include <utility>

namespace antsm::node {

template <model::ArmModel A>
class SmmsMasterRole {
 public:
  static constexpr int kDof = A::kDof;
  using JointVector = typename A::JointVector;
  using Inbox = protocol::AgentInbox<protocol::SmmsWrenchMessage>;

  // accel: the filter of the published twist rate; leader: the leader's agent index.
  SmmsMasterRole(A model, control::smms::JointImpedance<A> impedance,
                 control::smms::MasterNtsm<A> law, math::FilteredDifferentiator<double, 6> accel,
                 std::uint8_t leader)
      : model_(std::move(model)),
        impedance_(std::move(impedance)),
        law_(std::move(law)),
        accel_(std::move(accel)),
        inbox_(leader) {}

  Inbox& inbox() { return inbox_; }
  const Inbox& inbox() const { return inbox_; }
  // This period's operator: the wrench on the handle (base axes) and q_d, q_d_dot, q_d_ddot.
  void set_operator(const Vec6& h_h, const JointVector& q_d, const JointVector& qd_d,
                    const JointVector& qdd_d) {
    h_h_ = h_h;
    q_d_ = q_d;
    qd_d_ = qd_d;
    qdd_d_ = qdd_d;
  }

  JointVector step(const JointSample<kDof>& s) {
    control::smms::TaskMotion self;
    self.pose = model_.forward_kinematics(s.q).stacked();
    self.twist = model_.geometric_jacobian(s.q) * s.qd;
    const bool usable = inbox_.usable(s.now);  // the leader silent under kDrop: no prediction
    if (usable) {
      predictor_.receive(inbox_.message().wrench);
    }
    const control::smms::WrenchPrediction p =
        control::smms::predict_wrench(predictor_, s.now, self);  // (7.7)
    prediction_valid_ = p.valid && usable;
    prediction_ = p.valid ? p.predicted : Vec6::Zero();
    control::smms::JointImpedanceInput<kDof> ii;
    ii.now = s.now;
    ii.q_d = q_d_;
    ii.qd_d = qd_d_;
    ii.qdd_d = qdd_d_;
    ii.h_h = h_h_;
    ii.h_hat = prediction_;
    reference_ = impedance_.step(ii).reference;  // (7.3)
    control::smms::MasterNtsmInput<kDof> in;
    in.now = s.now;
    in.q = s.q;
    in.qd = s.qd;
    in.h_h = h_h_;
    in.reference = reference_;
    last_ = smms_step(law_.step(in));  // (7.11)-(7.12)
    accel_.step(self.twist);
    message_.motion = self;
    message_.motion.accel = accel_.velocity();
    return last_.tau;
  }

  const protocol::SmmsMotionMessage& message() const { return message_; }
  const SmmsStep& last() const { return last_; }
  const control::smms::TaskMotion& reference() const { return reference_; }
  const Vec6& prediction() const { return prediction_; }
  bool prediction_valid() const { return prediction_valid_; }

 private:
  A model_;
  control::smms::JointImpedance<A> impedance_;
  control::smms::MasterNtsm<A> law_;
  math::FilteredDifferentiator<double, 6> accel_;
  Inbox inbox_;
  control::smms::WrenchPredictor predictor_{};
  control::smms::TaskMotion reference_{};
  protocol::SmmsMotionMessage message_{};
  SmmsStep last_{};
  Vec6 h_h_ = Vec6::Zero();
  JointVector q_d_ = JointVector::Zero();
  JointVector qd_d_ = JointVector::Zero();
  JointVector qdd_d_ = JointVector::Zero();
  Vec6 prediction_ = Vec6::Zero();
  bool prediction_valid_ = false;
};

}  // namespace antsm::node
