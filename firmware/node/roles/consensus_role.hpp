// The consensus follower of chapters 4-5 as an arm role (arm_role.hpp): agent i of the
// directed graph, synchronising its end effector with its neighbours j (weights a_ij) and,
// where b_i > 0, the leader. Each period it
//   1. takes the joint state its boards reported (or, with [estimator], the CD-UKF's
//      estimate of it, (4.26)-(4.33), §4.3.1-4.3.2);
//   2. reads the newest state held by each link's inbox (agent_inbox.hpp: x_j(t - T_ij) with
//      its sender time stamp) and, with [selection], scales the neighbour weights by the
//      Omega_j of Theorem 4.2 from their energy indexes;
//   3. runs its law (the NTSM (4.17)-(4.18), the adaptive NTSM (5.15)-(5.17) or a PD
//      baseline) and publishes its state (5.8) with its own energy index (4.34)-(4.35).
// Law is any type with step(const control::FollowerInput<N>&) whose output law_output()
// understands (law_output.hpp). Statically sized; no heap; no virtual call.
#pragma once

#include "firmware/control/agent_state.hpp"
#include "firmware/control/neighbour_selection.hpp"
#include "firmware/control/published_state.hpp"
#include "firmware/control/task_space_law.hpp"
#include "firmware/estimation/energy_index.hpp"
#include "firmware/estimation/joint_state_estimator.hpp"
#include "firmware/node/arm_role.hpp"
#include "firmware/node/roles/law_output.hpp"
#include "firmware/protocol/agent_inbox.hpp"
#include "firmware/protocol/agent_messages.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <utility>

namespace antsm::node {

// One incoming link: the sender's agent index (the packet's sender field, 0 for the leader)
// and its weight a_ij or b_i.
struct ConsensusLink {
  std::uint8_t sender = 0;
  double weight = 0.0;
  bool leader = false;
};

inline constexpr int kMaxConsensusLinks = control::kMaxNeighbours + 1;

template <int N>
struct ConsensusRoleConfig {
  std::array<ConsensusLink, static_cast<std::size_t>(kMaxConsensusLinks)> links{};
  int link_count = 0;
  double period_s = 1e-3;
  std::optional<estimation::JointEstimatorConfig<N>> estimator;
  bool estimate_in_loop = true;  // false: the filter only observes (§4.3.5 Case 1)
  std::optional<estimation::EnergyIndexConfig<N>> energy;
  std::optional<control::SelectionConfig> selection;
};

// What the role did in its last step, beyond the torque.
template <int N>
struct ConsensusDiagnostics {
  LawOutput<N> law{};
  double energy_index = 1.0;
  double stored_energy = 0.0;                           // ||E|| of the last window (4.34)
  Vec<double, N> measured_q = Vec<double, N>::Zero();   // what the boards reported
  Vec<double, N> estimated_q = Vec<double, N>::Zero();  // q_hat (with an estimator)
  Vec<double, N> law_qd = Vec<double, N>::Zero();       // the velocity the law used
  control::SelectionIndexes omega = filled_omega();     // Omega_j per neighbour link
  int neighbour_links = 0;

  static control::SelectionIndexes filled_omega() {
    control::SelectionIndexes o{};
    o.fill(1.0);
    return o;
  }
};

template <model::ArmModel A, typename Law>
class ConsensusRole {
 public:
  static constexpr int kDof = A::kDof;
  using JointVector = typename A::JointVector;
  using Inbox = protocol::AgentInbox<protocol::StateMessage>;
  using Config = ConsensusRoleConfig<kDof>;
  using Estimator = estimation::JointStateEstimator<A>;

  ConsensusRole(A model, Law law, const Config& c)
      : model_(std::move(model)), law_(std::move(law)), config_(c) {
    set_up(c);
  }
  // The law built in place from law_args: a law with a pose history is too large for a
  // target's stack, so an image never holds one as a temporary.
  template <typename... LawArgs>
  ConsensusRole(A model, const Config& c, std::in_place_t /*tag*/, LawArgs&&... law_args)
      : model_(std::move(model)), law_(std::forward<LawArgs>(law_args)...), config_(c) {
    set_up(c);
  }

  // The inbox of link k, in the order of the configuration's links.
  Inbox& inbox(int k) { return inboxes_[static_cast<std::size_t>(k)]; }
  const Inbox& inbox(int k) const { return inboxes_[static_cast<std::size_t>(k)]; }
  int link_count() const { return config_.link_count; }

  // Simulation only: the true joint state, which the law uses instead of the estimate when
  // the filter only observes (estimate_in_loop = false, the "true state" of §4.3.5 Case 1).
  void set_true_state(const JointVector& q, const JointVector& qd) {
    true_q_ = q;
    true_qd_ = qd;
  }

  JointVector step(const JointSample<kDof>& s) {
    JointVector q = s.q;
    JointVector qd = s.qd;
    diag_.measured_q = q;
    if (estimator_) {
      estimator_->step(q, tau_);
      diag_.estimated_q = estimator_->position();
      if (config_.estimate_in_loop) {
        q = estimator_->position();
        qd = estimator_->velocity();
      } else {
        q = true_q_;
        qd = true_qd_;
      }
    }
    const control::FollowerInput<kDof> in = input(s.now, q, qd);
    diag_.law = law_output<kDof>(law_.step(in));
    tau_ = diag_.law.tau;
    state_ = diag_.law.has_published ? diag_.law.published : model_state(q, qd);
    diag_.law_qd = qd;
    if (energy_) {
      if (energy_->accumulate(s.now, qd, tau_, config_.period_s)) {
        diag_.stored_energy = energy_->last_energy().norm();
      }
      diag_.energy_index = energy_->index();
      state_.energy_index = energy_->index();
    }
    return tau_;
  }

  protocol::StateMessage message() const { return protocol::StateMessage{state_}; }
  const control::AgentState& published() const { return state_; }
  const ConsensusDiagnostics<kDof>& diagnostics() const { return diag_; }
  const Estimator* estimator() const { return estimator_ ? &*estimator_ : nullptr; }
  Law& law() { return law_; }

 private:
  control::FollowerInput<kDof> input(TimeNs now, const JointVector& q, const JointVector& qd) {
    control::FollowerInput<kDof> in;
    in.now = now;
    in.q = q;
    in.qd = qd;
    for (int k = 0; k < config_.link_count && k < kMaxConsensusLinks; ++k) {
      const auto uk = static_cast<std::size_t>(k);
      const Inbox& box = inboxes_[uk];
      control::NeighbourSample n;
      n.weight = config_.links[uk].weight;
      n.valid = box.usable(now);  // a silent neighbour under kDrop: its term drops out
      if (n.valid) {
        n.state = box.message().state;
        n.sent = box.latest().sent;
      }
      if (config_.links[uk].leader) {
        in.leader = n;
      } else if (in.neighbour_count < control::kMaxNeighbours) {
        in.neighbours[static_cast<std::size_t>(in.neighbour_count++)] = n;
      }
    }
    if (selector_) {
      selector_->apply(in);
      diag_.omega = selector_->indexes();
    }
    return in;
  }

  // The published state of a law that has none of its own: pose, rate and (5.8).
  control::AgentState model_state(const JointVector& q, const JointVector& qd) const {
    const auto tj = control::task_jacobian<A, 7>(model_, q, qd);
    return control::published_state<A>(model_.dynamics(q, qd), tj.pose, tj.pose_rate, tj.analytic,
                                       tj.analytic_dot, qd, tau_);
  }

  void set_up(const Config& c) {
    for (int k = 0; k < c.link_count && k < kMaxConsensusLinks; ++k) {
      inboxes_[static_cast<std::size_t>(k)] = Inbox(c.links[static_cast<std::size_t>(k)].sender);
      diag_.neighbour_links += c.links[static_cast<std::size_t>(k)].leader ? 0 : 1;
    }
    if (c.estimator) {
      estimator_.emplace(model_, *c.estimator);
    }
    if (c.energy) {
      energy_.emplace(*c.energy);
    }
    if (c.selection) {
      selector_.emplace(*c.selection);
    }
  }

  A model_;
  Law law_;
  Config config_;
  std::array<Inbox, static_cast<std::size_t>(kMaxConsensusLinks)> inboxes_{};
  std::optional<Estimator> estimator_;
  std::optional<estimation::EnergyIndex<kDof>> energy_;
  std::optional<control::NeighbourSelector> selector_;
  ConsensusDiagnostics<kDof> diag_{};
  control::AgentState state_{};
  JointVector tau_ = JointVector::Zero();
  JointVector true_q_ = JointVector::Zero();
  JointVector true_qd_ = JointVector::Zero();
};

}  // namespace antsm::node
