// The law of a consensus follower as the scenario chooses it at run time ([controller] kind):
// one of the firmware's laws behind the interface the consensus role takes
// (firmware/node/roles/consensus_role.hpp). A target image instantiates the role with its one
// law instead; the SIL's dispatch is a variant, never a virtual call.
#pragma once

#include "firmware/control/adaptive_ntsm.hpp"
#include "firmware/control/consensus_pd.hpp"
#include "firmware/control/joint_pd.hpp"
#include "firmware/control/ntsm.hpp"
#include "firmware/node/roles/law_output.hpp"
#include "sil/common/time.hpp"
#include "sil/kinds/sliding_gains.hpp"
#include "sil/scenario/scenario.hpp"
#include "sil/sim/leader.hpp"

#include <variant>

namespace antsm::sil {

// The joint-space PD baseline tracks the leader's joint trajectory q0(t) itself (a joint
// leader of the same arm): the reference is known to every follower, not sent.
template <model::ArmModel A>
class JointPdLaw {
 public:
  static constexpr int kDof = A::kDof;
  JointPdLaw(control::JointPd<A> pd, const LeaderTrajectory& leader)
      : pd_(std::move(pd)), leader_(&leader) {}

  node::LawOutput<kDof> step(const control::FollowerInput<kDof>& in) {
    Vec3 q_ref;
    Vec3 qd_ref;
    leader_->joints(to_seconds(in.now), q_ref, qd_ref);
    node::LawOutput<kDof> out;
    out.status = pd_.step(in.q, in.qd, typename A::JointVector(q_ref.head<kDof>()),
                          typename A::JointVector(qd_ref.head<kDof>()), out.tau);
    return out;
  }

 private:
  control::JointPd<A> pd_;
  const LeaderTrajectory* leader_;
};

template <model::ArmModel A>
class AnyConsensusLaw {
 public:
  static constexpr int kDof = A::kDof;

  AnyConsensusLaw(const ControllerSpec& c, const LeaderTrajectory& leader)
      : law_(make(c, leader)) {}

  node::LawOutput<kDof> step(const control::FollowerInput<kDof>& in) {
    return std::visit([&](auto& law) { return node::law_output<kDof>(law.step(in)); }, law_);
  }

 private:
  using Variant = std::variant<JointPdLaw<A>, control::ConsensusPd<A>, control::Ntsm<A, 7>,
                               control::Ntsm<A, 3>, control::AdaptiveNtsm<A, 3>>;

  static Variant make(const ControllerSpec& c, const LeaderTrajectory& leader) {
    const A nominal{};
    switch (c.kind) {
      case ControllerKind::kJointPd: {
        typename control::JointPd<A>::Gains g;
        for (int k = 0; k < kDof; ++k) {
          g.kp(k) = c.kp[static_cast<std::size_t>(k)];
          g.kd(k) = c.kd[static_cast<std::size_t>(k)];
        }
        g.gravity_compensation = c.gravity_compensation;
        return Variant(std::in_place_type<JointPdLaw<A>>, control::JointPd<A>(nominal, g), leader);
      }
      case ControllerKind::kConsensusPd: {
        typename control::ConsensusPd<A>::Gains g;
        g.kp = Vec3(c.kp[0], c.kp[1], c.kp[2]);
        g.kd = Vec3(c.kd[0], c.kd[1], c.kd[2]);
        return Variant(std::in_place_type<control::ConsensusPd<A>>, nominal, g);
      }
      case ControllerKind::kNtsm: {
        auto n = sliding_gains<control::NtsmConfig>(c.alpha_h, c.beta, c.gain, c.switching);
        n.feedback = c.feedback;
        n.nominal_delay = to_ns(c.nominal_delay_s);
        n.velocity_error_bound = c.velocity_error_bound;
        if (c.task_dim == 7) {
          return Variant(std::in_place_type<control::Ntsm<A, 7>>, nominal, n);
        }
        return Variant(std::in_place_type<control::Ntsm<A, 3>>, nominal, n);
      }
      case ControllerKind::kAdaptiveNtsm:
        break;
    }
    auto n = sliding_gains<control::AdaptiveNtsmConfig>(c.alpha_h, c.beta, c.gain, c.switching);
    n.nominal_delay = to_ns(c.nominal_delay_s);
    n.theta0 = c.theta0;
    n.theta_max = c.theta_max;
    return Variant(std::in_place_type<control::AdaptiveNtsm<A, 3>>, nominal, n);
  }

  Variant law_;
};

}  // namespace antsm::sil
