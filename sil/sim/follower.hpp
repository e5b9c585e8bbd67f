// A follower agent of the SIL: the simulated arm (plant, sensor, disturbance) and the
// firmware control law, fed each period with the latest neighbour states its receivers hold.
// With [controller.estimator] the arm controller's CD-UKF turns the noisy angles into the
// state the law uses (§4.3.1), the energy index rides on the published state and, with
// [controller.selection], Theorem 4.2 gates the neighbour weights. With scenario.wiring =
// "nodes" (the default) the law runs inside the arm-controller node and the joint state and
// torques cross the arm's CAN bus (node_bus.hpp); "direct" calls the law with the sensor
// reading and applies its torque at once, the reference the node results are checked against.
#pragma once

#include "firmware/control/adaptive_ntsm.hpp"
#include "firmware/control/agent_state.hpp"
#include "firmware/control/consensus_pd.hpp"
#include "firmware/control/joint_pd.hpp"
#include "firmware/control/neighbour_selection.hpp"
#include "firmware/control/ntsm.hpp"
#include "firmware/control/published_state.hpp"
#include "firmware/control/task_space_law.hpp"
#include "firmware/estimation/energy_index.hpp"
#include "firmware/estimation/joint_state_estimator.hpp"
#include "firmware/math/filtered_differentiator.hpp"
#include "firmware/model/analytic_jacobian.hpp"
#include "sil/common/random.hpp"
#include "sil/net/channel.hpp"
#include "sil/plant/arm_plant.hpp"
#include "sil/plant/disturbance.hpp"
#include "sil/plant/joint_sensor.hpp"
#include "sil/scenario/scenario.hpp"
#include "sil/sim/arm_setup.hpp"
#include "sil/sim/leader.hpp"
#include "sil/sim/node_bus.hpp"

#include <algorithm>
#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace antsm::sil {

using Receiver = HoldLastReceiver<control::AgentState>;

struct InLink {
  int from = -1;  // follower index, -1 for the leader
  double weight = 0.0;
  Receiver receiver;
};

// Internal signals of the sliding-mode laws, for the time series (zero for the PD laws).
struct LawDiagnostics {
  double s_norm = 0.0;  // ||s||
  double kappa = 0.0;
  double theta_hat = 0.0;
  double b_sd = 0.0;
  double b_ae = 0.0;
  double b_tv = 0.0;
  bool history_short = false;
  bool singular = false;
  // §4.3 (zero unless the controller estimates / selects):
  double energy_index = 1.0;
  double stored_energy = 0.0;                           // ||E|| of the last window (4.34)
  Vec3 measurement_variance = Vec3::Zero();             // R estimates (4.33), per joint
  Vec3 position_process_intensity = Vec3::Zero();       // V estimates of the angle states
  Vec3 velocity_error = Vec3::Zero();                   // q_dot_hat - q_dot (true)
  Vec3 measured_angles = Vec3::Zero();                  // the noisy encoder reading
  Vec3 estimated_angles = Vec3::Zero();                 // q_hat
  std::array<double, control::kMaxNeighbours> omega{};  // Omega_j per neighbour link, in order
  std::uint32_t covariance_repairs = 0;
  std::uint32_t covariance_resets = 0;
};

// What the simulation needs of an agent, independent of the arm model.
class FollowerBase {
 public:
  FollowerBase() = default;
  FollowerBase(const FollowerBase&) = delete;
  FollowerBase& operator=(const FollowerBase&) = delete;
  FollowerBase(FollowerBase&&) = delete;
  FollowerBase& operator=(FollowerBase&&) = delete;
  virtual ~FollowerBase() = default;

  virtual int dof() const = 0;
  // Measures, runs the control law with the receivers' contents and holds the torque.
  virtual void control(TimeNs now, const LeaderTrajectory& leader) = 0;
  virtual bool advance(double t_s, double dt_s) = 0;
  // The state this agent publishes (as measured, i.e. what its neighbours can know).
  virtual const control::AgentState& published() const = 0;
  // The true end-effector pose, for the tracking metrics.
  virtual Vec3 true_position() const = 0;
  virtual Quatd true_orientation() const = 0;
  virtual const LawDiagnostics& diagnostics() const = 0;
  // Joint angles, commanded and applied torques (first dof() entries valid).
  virtual Vec3 joint_angles() const = 0;
  virtual Vec3 commanded_torque() const = 0;
  virtual Vec3 applied_torque() const = 0;
  virtual bool saturated() const = 0;
  virtual bool rejected() const = 0;
  // The arm's CAN bus (node wiring only).
  virtual std::optional<NodeBusStats> bus_stats() const = 0;

  std::vector<InLink>& links() { return links_; }
  const std::vector<InLink>& links() const { return links_; }

 private:
  std::vector<InLink> links_;
};

template <model::ArmModel A>
class Follower final : public FollowerBase {
 public:
  static constexpr int kDof = A::kDof;
  using JointVector = typename A::JointVector;

  Follower(const Scenario& sc, const ArmSpec& arm, std::uint64_t seed, BusTap tap = {})
      : plant_(plant_config<A>(sc, arm)),
        sensor_(sensor_spec<kDof>(arm), stream_seed(seed, 1)),
        fast_sensor_(sensor_spec<kDof>(arm), stream_seed(seed, 4)),
        disturbance_(disturbance_spec<kDof>(arm), stream_seed(seed, 2), sc.control_period_s),
        human_force_(arm.human_force),
        diffusion_rng_(stream_seed(seed, 3)),
        control_period_s_(sc.control_period_s),
        plant_step_s_(sc.physics_step_s) {
    make_law(sc.controller);
    make_estimation(sc, arm);
    diag_.omega.fill(1.0);
    if (arm.differentiate_velocity) {
      differentiator_ = math::FilteredDifferentiator<double, kDof>::make(arm.velocity_filter_tau_s,
                                                                         sc.control_period_s);
    }
    publish(plant_.q(), plant_.qd());
    if (sc.wiring == Wiring::kNodes) {
      make_bus(sc, arm, std::move(tap));
    }
  }
  Follower(const Follower&) = delete;
  Follower& operator=(const Follower&) = delete;
  Follower(Follower&&) = delete;
  Follower& operator=(Follower&&) = delete;
  ~Follower() override = default;

  int dof() const override { return kDof; }

  void control(TimeNs now, const LeaderTrajectory& leader) override {
    if (bus_) {  // the boards' fast loops sampled the sensor at now (advance)
      const auto p = bus_->period(now, [&](const control::FollowerInput<kDof>& in) {
        compute(now, leader, in.q, in.qd);
        return tau_;
      });
      tau_ = p.commanded;
      applied_before_ = p.before;
      applied_ = p.after;
      switch_after_s_ = to_seconds(p.switch_after);
    } else {
      compute(now, leader, sensor_.measure(plant_.q(), to_seconds(now)), plant_.qd());
      applied_ = tau_;
    }
    if (energy_) {
      if (energy_->accumulate(now, qd_used_, tau_, control_period_s_)) {
        diag_.stored_energy = energy_->last_energy().norm();
      }
      diag_.energy_index = energy_->index();
      state_.energy_index = energy_->index();
    }
  }

  bool advance(double t_s, double dt_s) override {
    plant_.set_disturbance(disturbance_.sample(t_s));
    if (human_force_.size() == 3) {
      plant_.set_external_force(
          Vec3(human_force_[0](t_s), human_force_[1](t_s), human_force_[2](t_s)));
    }
    bool ok = true;
    if (bus_) {
      // Step by step: the torque changes when the boards receive the command, and each
      // board's fast loop samples the sensor after every physics step.
      const double h = plant_step_s_;
      const auto steps = std::lround(dt_s / h);
      for (long k = 0; k < steps; ++k) {
        const double t0 = static_cast<double>(k) * h;
        ok = plant_.advance(t0 + 0.5 * h < switch_after_s_ ? applied_before_ : applied_, h) && ok;
        if (k + 1 < steps) {  // the sample at the period's end follows the process noise below
          sample(fast_sensor_, t_s + static_cast<double>(k + 1) * h);
        }
      }
    } else {
      ok = plant_.advance(applied_, dt_s);
    }
    if (diffusion_) {
      JointVector dq;
      for (int k = 0; k < kDof; ++k) {
        dq(k) = std::sqrt((*diffusion_)(k)*dt_s) * diffusion_rng_.normal();
      }
      plant_.perturb_position(dq);
    }
    if (bus_) {
      sample(sensor_, t_s + dt_s);
    }
    return ok;
  }

  const control::AgentState& published() const override { return state_; }
  Vec3 true_position() const override {
    return plant_.true_model().forward_kinematics(plant_.q()).p;
  }
  Quatd true_orientation() const override {
    return plant_.true_model().forward_kinematics(plant_.q()).xi;
  }
  const LawDiagnostics& diagnostics() const override { return diag_; }
  Vec3 joint_angles() const override { return pad(plant_.q()); }
  Vec3 commanded_torque() const override { return pad(tau_); }
  Vec3 applied_torque() const override { return pad(plant_.applied_torque()); }
  bool saturated() const override { return saturated_; }
  bool rejected() const override { return rejected_; }
  std::optional<NodeBusStats> bus_stats() const override {
    return bus_ ? std::optional<NodeBusStats>(bus_->stats()) : std::nullopt;
  }

 private:
  // The arm's joint state (q, qd as measured or as the bus carries it) through the
  // differentiator and the estimator to the law; leaves the torque in tau_.
  void compute(TimeNs now, const LeaderTrajectory& leader, JointVector q, JointVector qd) {
    if (differentiator_) {
      differentiator_->step(q);
      qd = differentiator_->velocity();
    }
    if (estimator_) {
      estimate(q, qd);
    }
    saturated_ = false;
    rejected_ = false;
    std::visit([&](auto& law) { run_law(law, now, leader, q, qd); }, law_);
    qd_used_ = qd;
  }

  // A fast-loop sample of the boards. The samples at the control instants draw their noise
  // from the same stream as the direct wiring's measurements (so both wirings see the same
  // noise where the law reads it); the samples between SYNCs have a stream of their own.
  void sample(JointSensor<kDof>& sensor, double t_s) {
    const JointVector qd = plant_.qd();
    bus_->sample(static_cast<TimeNs>(std::llround(t_s * 1e9)), sensor.measure(plant_.q(), t_s),
                 velocity_sensor_ ? &qd : nullptr);
  }

  void make_bus(const Scenario& sc, const ArmSpec& arm, BusTap tap) {
    NodeBusConfig<kDof> c;
    for (std::size_t k = 0; k < static_cast<std::size_t>(kDof); ++k) {
      c.rated_torque_nm[k] = arm.rated_torque_nm[k];
    }
    c.max_torque_permille = static_cast<std::uint16_t>(arm.max_torque_permille);
    c.counts_per_rev =
        arm.encoder_counts_per_rev > 0.0 ? arm.encoder_counts_per_rev : kIdealCountsPerRev;
    c.period = static_cast<TimeNs>(std::llround(sc.control_period_s * 1e9));
    c.bitrate_bps = sc.bus_bitrate_bps;
    bus_ = std::make_unique<NodeBus<kDof>>(c);
    if (tap) {
      bus_->set_tap(std::move(tap));
    }
    // sensor.velocity = "measured": each joint has a velocity sensor the board reports.
    velocity_sensor_ = !arm.differentiate_velocity;
    const JointVector qd = plant_.qd();
    bus_->boot(sensor_.measure(plant_.q(), 0.0), velocity_sensor_ ? &qd : nullptr);
  }

  static Vec3 pad(const JointVector& v) {
    Vec3 out = Vec3::Zero();
    out.head<kDof>() = v;
    return out;
  }

  void note(control::StepStatus st) {
    saturated_ = st == control::StepStatus::kSaturated;
    rejected_ = st == control::StepStatus::kRejectedNonFinite;
  }

  // The published state of a PD law: pose, rate and the model-based acceleration (5.8).
  void publish(const JointVector& q, const JointVector& qd) {
    const A arm{};
    const auto tj = control::task_jacobian<A, 7>(arm, q, qd);
    state_ = control::published_state<A>(arm.dynamics(q, qd), tj.pose, tj.pose_rate, tj.analytic,
                                         tj.analytic_dot, qd, tau_);
  }

  void make_law(const ControllerSpec& c) {
    const A nominal{};
    switch (c.kind) {
      case ControllerKind::kJointPd: {
        typename control::JointPd<A>::Gains g;
        for (int k = 0; k < kDof; ++k) {
          g.kp(k) = c.kp[static_cast<std::size_t>(k)];
          g.kd(k) = c.kd[static_cast<std::size_t>(k)];
        }
        g.gravity_compensation = c.gravity_compensation;
        law_.template emplace<control::JointPd<A>>(nominal, g);
        return;
      }
      case ControllerKind::kConsensusPd: {
        typename control::ConsensusPd<A>::Gains g;
        g.kp = Vec3(c.kp[0], c.kp[1], c.kp[2]);
        g.kd = Vec3(c.kd[0], c.kd[1], c.kd[2]);
        law_.template emplace<control::ConsensusPd<A>>(nominal, g);
        return;
      }
      case ControllerKind::kNtsm: {
        control::NtsmConfig n;
        n.feedback = c.feedback;
        n.alpha = *math::NtsmExponent::from_h(c.alpha_h);
        n.beta = c.beta;
        n.kappa = c.gain;
        n.switching = c.switching;
        n.nominal_delay = static_cast<TimeNs>(std::llround(c.nominal_delay_s * 1e9));
        n.velocity_error_bound = c.velocity_error_bound;
        if (c.task_dim == 7) {
          law_.template emplace<control::Ntsm<A, 7>>(nominal, n);
        } else {
          law_.template emplace<control::Ntsm<A, 3>>(nominal, n);
        }
        return;
      }
      case ControllerKind::kAdaptiveNtsm: {
        control::AdaptiveNtsmConfig n;
        n.alpha = *math::NtsmExponent::from_h(c.alpha_h);
        n.beta = c.beta;
        n.kappa = c.gain;
        n.switching = c.switching;
        n.nominal_delay = static_cast<TimeNs>(std::llround(c.nominal_delay_s * 1e9));
        n.theta0 = c.theta0;
        n.theta_max = c.theta_max;
        law_.template emplace<control::AdaptiveNtsm<A, 3>>(nominal, n);
        return;
      }
    }
  }

  void make_estimation(const Scenario& sc, const ArmSpec& arm) {
    const ControllerSpec& c = sc.controller;
    if (!arm.position_diffusion.empty()) {
      diffusion_ = JointVector::Zero();
      for (int k = 0; k < kDof; ++k) {
        (*diffusion_)(k) = arm.position_diffusion[static_cast<std::size_t>(k)];
      }
    }
    if (c.estimator.enabled) {
      const EstimatorSpec& e = c.estimator;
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
      estimator_.emplace(A{}, ec);
      estimate_in_loop_ = e.in_loop;
    }
    if (!c.energy.damping.empty()) {
      estimation::EnergyIndexConfig<kDof> ei;
      ei.window = static_cast<TimeNs>(std::llround(c.energy.window_s * 1e9));
      for (int k = 0; k < kDof; ++k) {
        ei.damping(k) = c.energy.damping[static_cast<std::size_t>(k)];
      }
      ei.energy_min = c.energy.energy_min_j;
      ei.energy_max = c.energy.energy_max_j;
      energy_.emplace(ei);
    }
    const auto& who = c.selection.agents;
    if (c.selection.enabled &&
        (who.empty() || std::find(who.begin(), who.end(), arm.name) != who.end())) {
      control::SelectionConfig sel;
      sel.desired_index = c.selection.desired_index;
      sel.period = static_cast<TimeNs>(std::llround(c.energy.window_s * 1e9));
      sel.full_weight_at_threshold = c.selection.full_weight_at_threshold;
      selector_.emplace(sel);
    }
  }

  // The CD-UKF step on the measured angles with the torque held over the last period; in
  // the loop, (q, qd) become the estimates, otherwise the law sees the true state (Case 1).
  void estimate(JointVector& q, JointVector& qd) {
    auto& e = *estimator_;
    diag_.measured_angles = pad(q);
    e.step(q, tau_);
    diag_.estimated_angles = pad(e.position());
    if (estimate_in_loop_) {
      q = e.position();
      qd = e.velocity();
    } else {
      q = plant_.q();
      qd = plant_.qd();
    }
    diag_.measurement_variance = pad(e.measurement_variance());
    diag_.position_process_intensity =
        pad(JointVector(e.process_intensity().template head<kDof>()));
    diag_.velocity_error = pad(JointVector(e.velocity() - plant_.qd()));
    diag_.covariance_repairs = e.filter().counters().covariance_repairs;
    diag_.covariance_resets = e.filter().counters().covariance_resets;
  }

  void run_law(std::monostate& /*none*/, TimeNs /*now*/, const LeaderTrajectory& /*leader*/,
               const JointVector& /*q*/, const JointVector& /*qd*/) {}

  void run_law(control::JointPd<A>& pd, TimeNs now, const LeaderTrajectory& leader,
               const JointVector& q, const JointVector& qd) {
    Vec3 q_ref;
    Vec3 qd_ref;
    leader.joints(to_seconds(now), q_ref, qd_ref);
    note(pd.step(q, qd, JointVector(q_ref.head<kDof>()), JointVector(qd_ref.head<kDof>()), tau_));
    publish(q, qd);
  }

  void run_law(control::ConsensusPd<A>& cpd, TimeNs now, const LeaderTrajectory& /*leader*/,
               const JointVector& q, const JointVector& qd) {
    const auto out = cpd.step(input(now, q, qd));
    tau_ = out.tau;
    note(out.status);
    publish(q, qd);
  }

  template <typename Law>
  void run_law(Law& law, TimeNs now, const LeaderTrajectory& /*leader*/, const JointVector& q,
               const JointVector& qd) {
    const auto out = law.step(input(now, q, qd));
    tau_ = out.tau;
    note(out.status);
    state_ = out.published;
    diag_.s_norm = out.s.norm();
    diag_.kappa = out.kappa;
    diag_.history_short = out.history_short;
    diag_.singular = out.singular;
    if constexpr (requires { out.theta_hat; }) {
      diag_.theta_hat = out.theta_hat;
      diag_.b_sd = out.bounds.self_delay;
      diag_.b_ae = out.bounds.acceleration_error;
      diag_.b_tv = out.bounds.time_varying;
    }
  }

  control::FollowerInput<kDof> input(TimeNs now, const JointVector& q, const JointVector& qd) {
    control::FollowerInput<kDof> in;
    in.now = now;
    in.q = q;
    in.qd = qd;
    for (const InLink& l : links()) {
      control::NeighbourSample s;
      s.weight = l.weight;
      s.valid = l.receiver.has_value();
      if (s.valid) {
        s.state = l.receiver.latest().payload;
        s.sent = l.receiver.latest().sent;
      }
      if (l.from < 0) {
        in.leader = s;
      } else if (in.neighbour_count < control::kMaxNeighbours) {
        in.neighbours[static_cast<std::size_t>(in.neighbour_count++)] = s;
      }
    }
    if (selector_) {
      selector_->apply(in);
      diag_.omega = selector_->indexes();
    }
    return in;
  }

  ArmPlant<A> plant_;
  JointSensor<kDof> sensor_;
  JointSensor<kDof> fast_sensor_;  // node wiring: the fast-loop samples between SYNCs
  Disturbance<kDof> disturbance_;
  std::vector<Expression> human_force_;
  std::optional<math::FilteredDifferentiator<double, kDof>> differentiator_;
  std::variant<std::monostate, control::JointPd<A>, control::ConsensusPd<A>, control::Ntsm<A, 7>,
               control::Ntsm<A, 3>, control::AdaptiveNtsm<A, 3>>
      law_;
  std::optional<estimation::JointStateEstimator<A>> estimator_;
  std::optional<estimation::EnergyIndex<kDof>> energy_;
  std::optional<control::NeighbourSelector> selector_;
  std::optional<JointVector> diffusion_;  // rad^2/s per joint
  Random diffusion_rng_;
  double control_period_s_ = 1e-3;
  bool estimate_in_loop_ = true;
  LawDiagnostics diag_{};
  control::AgentState state_{};
  JointVector tau_ = JointVector::Zero();             // the law's command
  JointVector applied_ = JointVector::Zero();         // what the plant gets over the period
  JointVector qd_used_ = JointVector::Zero();         // the velocity the law used
  JointVector applied_before_ = JointVector::Zero();  // node wiring: up to switch_after_s_
  double switch_after_s_ = 0.0;
  double plant_step_s_ = 1e-4;
  bool velocity_sensor_ = false;
  std::unique_ptr<NodeBus<kDof>> bus_;
  bool saturated_ = false;
  bool rejected_ = false;
};

}  // namespace antsm::sil
