// A follower of a consensus run (chapters 4-5): one simulated arm (sil/sim/sim_arm.hpp) whose
// arm controller runs the firmware's consensus role (firmware/node/roles/consensus_role.hpp)
// with the scenario's law, estimator, energy index and neighbour selection. Its incoming links
// are the role's inboxes, in the graph's order (the leader first, then the neighbours j in
// index order).
#pragma once

#include "firmware/node/roles/consensus_role.hpp"
#include "sil/common/time.hpp"
#include "sil/kinds/consensus/any_law.hpp"
#include "sil/sim/sim_arm.hpp"

#include <algorithm>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace antsm::sil {

// A link into a follower: from the leader (-1) or follower j, with its weight.
struct InLink {
  int from = -1;
  double weight = 0.0;
};

// What the run needs of a follower, whatever its arm model.
class ConsensusAgentBase {
 public:
  explicit ConsensusAgentBase(std::vector<InLink> links) : links_(std::move(links)) {}
  ConsensusAgentBase(const ConsensusAgentBase&) = delete;
  ConsensusAgentBase& operator=(const ConsensusAgentBase&) = delete;
  ConsensusAgentBase(ConsensusAgentBase&&) = delete;
  ConsensusAgentBase& operator=(ConsensusAgentBase&&) = delete;
  virtual ~ConsensusAgentBase() = default;

  virtual int dof() const = 0;
  virtual void control(TimeNs now) = 0;
  virtual bool advance(double t_s, double dt_s) = 0;
  virtual protocol::AgentInbox<protocol::StateMessage>& inbox(std::size_t link) = 0;
  virtual const protocol::AgentInbox<protocol::StateMessage>& inbox(std::size_t link) const = 0;
  virtual const control::AgentState& published() const = 0;
  virtual Vec3 true_position() const = 0;
  virtual Quatd true_orientation() const = 0;
  // The first dof() entries are valid.
  virtual Vec3 joint_angles() const = 0;
  virtual Vec3 applied_torque() const = 0;
  virtual const node::LawOutput<3>& law() const = 0;
  virtual const node::ConsensusDiagnostics<3>& diagnostics() const = 0;
  // With an estimator: its measurement-noise and angle process-noise estimates, and
  // q_dot_hat - q_dot (true), per joint.
  virtual Vec3 measurement_variance() const = 0;
  virtual Vec3 position_intensity() const = 0;
  virtual Vec3 velocity_error() const = 0;
  virtual std::uint32_t covariance_repairs() const = 0;
  virtual std::uint32_t covariance_resets() const = 0;
  virtual std::optional<NodeBusStats> bus_stats() const = 0;

  const std::vector<InLink>& links() const { return links_; }

 private:
  std::vector<InLink> links_;
};

template <model::ArmModel A>
class ConsensusAgent final : public ConsensusAgentBase {
 public:
  static constexpr int kDof = A::kDof;
  using JointVector = typename A::JointVector;
  using Role = node::ConsensusRole<A, AnyConsensusLaw<A>>;

  ConsensusAgent(const Scenario& sc, const ArmSpec& arm, std::uint64_t seed,
                 std::vector<InLink> links, const LeaderTrajectory& leader, BusTap tap)
      : ConsensusAgentBase(std::move(links)),
        arm_(sc, arm, seed, plant_config<A>(sc, arm), std::move(tap)),
        role_(A{}, AnyConsensusLaw<A>(spec_of<ConsensusSpec>(sc).controller, leader),
              role_config(sc, arm, this->links())),
        human_force_(arm.human_force),
        control_period_s_(sc.control_period_s) {}

  int dof() const override { return kDof; }

  void control(TimeNs now) override {
    role_.set_true_state(arm_.q(), arm_.qd());
    arm_.control(now, role_);
    pad_outputs();
  }

  bool advance(double t_s, double dt_s) override {
    if (human_force_.size() == 3) {
      arm_.set_external_wrench(
          Vec3(human_force_[0](t_s), human_force_[1](t_s), human_force_[2](t_s)), Vec3::Zero());
    }
    return arm_.advance(t_s, dt_s);
  }

  protocol::AgentInbox<protocol::StateMessage>& inbox(std::size_t link) override {
    return role_.inbox(static_cast<int>(link));
  }
  const protocol::AgentInbox<protocol::StateMessage>& inbox(std::size_t link) const override {
    return role_.inbox(static_cast<int>(link));
  }
  const control::AgentState& published() const override { return role_.published(); }
  Vec3 true_position() const override {
    return arm_.plant().true_model().forward_kinematics(arm_.q()).p;
  }
  Quatd true_orientation() const override {
    return arm_.plant().true_model().forward_kinematics(arm_.q()).xi;
  }
  Vec3 joint_angles() const override { return pad(arm_.q()); }
  Vec3 applied_torque() const override { return pad(arm_.applied_torque()); }
  const node::LawOutput<3>& law() const override { return law_; }
  const node::ConsensusDiagnostics<3>& diagnostics() const override { return diag_; }
  Vec3 measurement_variance() const override {
    return estimator() ? pad(estimator()->measurement_variance()) : Vec3::Zero();
  }
  Vec3 position_intensity() const override {
    return estimator() ? pad(JointVector(estimator()->process_intensity().template head<kDof>()))
                       : Vec3::Zero();
  }
  Vec3 velocity_error() const override { return velocity_error_; }
  std::uint32_t covariance_repairs() const override {
    return estimator() ? estimator()->filter().counters().covariance_repairs : 0U;
  }
  std::uint32_t covariance_resets() const override {
    return estimator() ? estimator()->filter().counters().covariance_resets : 0U;
  }
  std::optional<NodeBusStats> bus_stats() const override { return arm_.bus_stats(); }

 private:
  const typename Role::Estimator* estimator() const { return role_.estimator(); }

  static Vec3 pad(const JointVector& v) {
    Vec3 out = Vec3::Zero();
    out.head<kDof>() = v;
    return out;
  }

  // The role's outputs in the run's three-joint view, once per period.
  void pad_outputs() {
    const auto& d = role_.diagnostics();
    const node::LawOutput<kDof>& l = d.law;
    law_.tau = pad(l.tau);
    law_.status = l.status;
    law_.s_norm = l.s_norm;
    law_.kappa = l.kappa;
    law_.theta_hat = l.theta_hat;
    law_.bounds = l.bounds;
    law_.history_short = l.history_short;
    law_.singular = l.singular;
    diag_.energy_index = d.energy_index;
    diag_.stored_energy = d.stored_energy;
    diag_.measured_q = pad(d.measured_q);
    diag_.estimated_q = pad(d.estimated_q);
    diag_.omega = d.omega;
    diag_.neighbour_links = d.neighbour_links;
    if (estimator()) {
      velocity_error_ = pad(JointVector(estimator()->velocity() - arm_.qd()));
    }
  }

  static node::ConsensusRoleConfig<kDof> role_config(const Scenario& sc, const ArmSpec& arm,
                                                     const std::vector<InLink>& links) {
    const ControllerSpec& c = spec_of<ConsensusSpec>(sc).controller;
    node::ConsensusRoleConfig<kDof> r;
    r.period_s = sc.control_period_s;
    for (const InLink& l : links) {
      // Sender 0 is the leader, follower j is j + 1 (the agent packet's sender field).
      r.links[static_cast<std::size_t>(r.link_count++)] =
          node::ConsensusLink{static_cast<std::uint8_t>(l.from + 1), l.weight, l.from < 0};
    }
    if (c.estimator.enabled) {
      r.estimator = estimator_config(sc, c.estimator);
      r.estimate_in_loop = c.estimator.in_loop;
    }
    if (!c.energy.damping.empty()) {
      estimation::EnergyIndexConfig<kDof> ei;
      ei.window = to_ns(c.energy.window_s);
      for (int k = 0; k < kDof; ++k) {
        ei.damping(k) = c.energy.damping[static_cast<std::size_t>(k)];
      }
      ei.energy_min = c.energy.energy_min_j;
      ei.energy_max = c.energy.energy_max_j;
      r.energy = ei;
    }
    const auto& who = c.selection.agents;
    if (c.selection.enabled &&
        (who.empty() || std::find(who.begin(), who.end(), arm.name) != who.end())) {
      control::SelectionConfig sel;
      sel.desired_index = c.selection.desired_index;
      sel.period = to_ns(c.energy.window_s);
      sel.full_weight_at_threshold = c.selection.full_weight_at_threshold;
      r.selection = sel;
    }
    return r;
  }

  static estimation::JointEstimatorConfig<kDof> estimator_config(const Scenario& sc,
                                                                 const EstimatorSpec& e) {
    estimation::JointEstimatorConfig<kDof> ec;
    ec.unscented = {e.varkappa, e.mu, e.varsigma};
    ec.period_s = sc.control_period_s;
    ec.substeps = e.substeps;
    for (int k = 0; k < kDof; ++k) {
      ec.measurement_variance(k) = e.measurement_variance[static_cast<std::size_t>(k)];
    }
    for (int k = 0; k < 2 * kDof; ++k) {
      ec.process_intensity(k) = e.process_intensity[static_cast<std::size_t>(k)];
      ec.initial_variance(k) = e.initial_variance[static_cast<std::size_t>(k)];
    }
    ec.adapt_measurement_noise = e.adapt_measurement_noise;
    ec.adapt_process_noise = e.adapt_process_noise;
    ec.prior_shape = e.prior_shape;
    ec.wishart_p = e.wishart_p;
    return ec;
  }

  SimArm<A> arm_;
  Role role_;
  std::vector<Expression> human_force_;
  double control_period_s_;
  node::LawOutput<3> law_{};
  node::ConsensusDiagnostics<3> diag_{};
  Vec3 velocity_error_ = Vec3::Zero();
};

}  // namespace antsm::sil
