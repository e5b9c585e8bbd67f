// One simulated arm of the SIL, whatever its part in a run (a consensus follower, the
// teleoperation master or slave, the SMMS master, leader or follower): the plant (joint
// dynamics, friction, stiction, environment contact, payload, external wrench, hard stops),
// its joint sensors, the disturbance and the position process noise, and the velocity the
// arm controller differentiates from the angles where the joints have no velocity sensor.
// With scenario.wiring = "nodes" (the default) the arm sits behind its joint boards' HAL
// joint I/O on the arm's CAN bus (node_bus.hpp) and the role runs inside the arm-controller
// node; "direct" calls the role with the sensor reading and applies its torque at once, the
// reference the node results are checked against.
// The role is any arm role of firmware/node (arm_role.hpp); control(now, role) runs it once.
#pragma once

#include "firmware/math/filtered_differentiator.hpp"
#include "firmware/node/arm_role.hpp"
#include "sil/common/random.hpp"
#include "sil/common/time.hpp"
#include "sil/plant/arm_plant.hpp"
#include "sil/plant/disturbance.hpp"
#include "sil/plant/joint_sensor.hpp"
#include "sil/scenario/scenario.hpp"
#include "sil/sim/arm_setup.hpp"
#include "sil/sim/node_bus.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>

namespace antsm::sil {

// A joint speed beyond any the bundled arms reach (the Omni's joints stay below 20 rad/s):
// an angle step faster than this between two SYNCs is a sensor fault, not motion.
inline constexpr double kPlausibleSpeed = 100.0;  // rad/s

template <model::ArmModel A>
class SimArm {
 public:
  static constexpr int kDof = A::kDof;
  using JointVector = typename A::JointVector;
  using Plant = ArmPlant<A>;

  // plant: the plant's configuration (plant_config() of the [[arm]] table, with what the run
  // kind changes); rated_torque_nm: the boards' 0x6076 when the drives are rated otherwise
  // than the [[arm]] table says (empty: the table's).
  SimArm(const Scenario& sc, const ArmSpec& arm, std::uint64_t seed,
         const typename Plant::Config& plant, BusTap tap = {},
         const std::vector<double>& rated_torque_nm = {})
      : plant_(plant),
        sensor_(sensor_spec<kDof>(arm), stream_seed(seed, 1)),
        fast_sensor_(sensor_spec<kDof>(arm), stream_seed(seed, 4)),
        disturbance_(disturbance_spec<kDof>(arm), stream_seed(seed, 2), sc.control_period_s),
        diffusion_rng_(stream_seed(seed, 3)),
        plant_step_s_(sc.physics_step_s) {
    if (arm.differentiate_velocity) {
      differentiator_ = math::FilteredDifferentiator<double, kDof>::make(arm.velocity_filter_tau_s,
                                                                         sc.control_period_s);
    }
    if (!arm.position_diffusion.empty()) {
      diffusion_ = JointVector::Zero();
      for (int k = 0; k < kDof; ++k) {
        (*diffusion_)(k) = arm.position_diffusion[static_cast<std::size_t>(k)];
      }
    }
    if (sc.wiring == Wiring::kNodes) {
      make_bus(sc, arm, std::move(tap),
               rated_torque_nm.empty() ? arm.rated_torque_nm : rated_torque_nm);
    }
  }

  // One control period at sim time now: the joint state as the arm controller sees it goes to
  // role.step(); its torque is held over the period (from the command's reception on the
  // bus, at once when direct). The boards' fast loops sampled the sensor at now (advance).
  template <typename Role>
  requires node::ArmRole<Role, kDof>
  void control(TimeNs now, Role& role) {
    if (bus_) {
      const auto p = bus_->period(
          now, [&](const node::JointSample<kDof>& in) { return role.step(differentiated(in)); });
      commanded_ = p.commanded;
      before_ = p.before;
      after_ = p.after;
      switch_after_s_ = to_seconds(p.switch_after);
    } else {
      const node::JointSample<kDof> s{now, sensor_.measure(plant_.q(), to_seconds(now)),
                                      plant_.qd()};
      commanded_ = role.step(differentiated(s));
      after_ = commanded_;
    }
  }

  // Held inputs for the next advance(), base axes: a force and a torque on the end effector
  // from outside (the operator on a master, an object's load on a slave).
  void set_external_wrench(const Vec3& force, const Vec3& torque) {
    plant_.set_external_force(force);
    plant_.set_external_torque(torque);
  }
  void set_payload(double mass_kg, const Vec3& gravity_mps2) {
    plant_.set_payload(mass_kg, gravity_mps2);
  }

  // Integrates over [t, t + dt]; false if the plant state became non-finite.
  bool advance(double t_s, double dt_s) {
    plant_.set_disturbance(disturbance_.sample(t_s));
    bool ok = true;
    if (bus_) {
      // Step by step: the torque changes when the boards receive the command, and each
      // board's fast loop samples the sensor after every physics step.
      const double h = plant_step_s_;
      const auto steps = std::lround(dt_s / h);
      for (long k = 0; k < steps; ++k) {
        const double t0 = static_cast<double>(k) * h;
        ok = plant_.advance(t0 + 0.5 * h < switch_after_s_ ? before_ : after_, h) && ok;
        if (k + 1 < steps) {  // the sample at the period's end follows the process noise below
          sample(fast_sensor_, t_s + static_cast<double>(k + 1) * h);
        }
      }
    } else {
      ok = plant_.advance(after_, dt_s);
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

  const Plant& plant() const { return plant_; }
  JointVector q() const { return plant_.q(); }
  JointVector qd() const { return plant_.qd(); }
  const JointVector& commanded_torque() const { return commanded_; }  // what the role sent
  const JointVector& applied_torque() const { return plant_.applied_torque(); }
  bool diverged() const { return plant_.diverged(); }
  std::optional<NodeBusStats> bus_stats() const {
    return bus_ ? std::optional<NodeBusStats>(bus_->stats()) : std::nullopt;
  }

 private:
  node::JointSample<kDof> differentiated(node::JointSample<kDof> s) {
    if (differentiator_) {
      differentiator_->step(s.q);
      s.qd = differentiator_->velocity();
    }
    return s;
  }

  // A fast-loop sample of the boards. The samples at the control instants draw their noise
  // from the same stream as the direct wiring's measurements (so both wirings see the same
  // noise where the law reads it); the samples between SYNCs have a stream of their own.
  void sample(JointSensor<kDof>& sensor, double t_s) {
    const JointVector qd = plant_.qd();
    bus_->sample(to_ns(t_s), sensor.measure(plant_.q(), t_s), velocity_sensor_ ? &qd : nullptr);
  }

  // The arm controller's checks for this plant: its travel where its hard stops act (with
  // their spring's give at twice the torque limit, and 0.1 rad for the bounce), a speed no
  // Omni or 2-link joint reaches (kPlausibleSpeed), a frozen encoder under 80 % of the
  // torque limit for 200 ms; the position checks widened by the scenario's sensor noise.
  static node::ArmSupervisionConfig<kDof> supervision_of(const Plant& p,
                                                         const JointSensor<kDof>& sensor) {
    node::ArmSupervisionConfig<kDof> s;
    for (std::size_t k = 0; k < static_cast<std::size_t>(kDof); ++k) {
      s.noise_rad[k] = sensor.largest_noise_std(static_cast<int>(k));
    }
    if (p.hard_stops().enabled && p.hard_stops().stiffness > 0.0) {
      double give = 0.0;
      for (std::size_t k = 0; k < static_cast<std::size_t>(kDof); ++k) {
        const int i = static_cast<int>(k);
        s.position_min_rad[k] = p.limits().position_min(i);
        s.position_max_rad[k] = p.limits().position_max(i);
        give = std::max(give, 2.0 * p.limits().torque_max(i) / p.hard_stops().stiffness);
      }
      s.position_margin_rad = give + 0.1;
    }
    s.max_speed_rad_s = kPlausibleSpeed;
    s.frozen_time = 200'000'000;
    s.frozen_torque_fraction = 0.8;
    return s;
  }

  void make_bus(const Scenario& sc, const ArmSpec& arm, BusTap tap,
                const std::vector<double>& rated_torque_nm) {
    NodeBusConfig<kDof> c;
    for (std::size_t k = 0; k < static_cast<std::size_t>(kDof); ++k) {
      c.rated_torque_nm[k] = rated_torque_nm[k];
    }
    c.max_torque_permille = static_cast<std::uint16_t>(arm.max_torque_permille);
    c.counts_per_rev =
        arm.encoder_counts_per_rev > 0.0 ? arm.encoder_counts_per_rev : kIdealCountsPerRev;
    c.period = to_ns(sc.control_period_s);
    c.bitrate_bps = sc.bus_bitrate_bps;
    c.supervision = supervision_of(plant_, sensor_);
    bus_ = std::make_unique<NodeBus<kDof>>(c);
    if (tap) {
      bus_->set_tap(std::move(tap));
    }
    // sensor.velocity = "measured": each joint has a velocity sensor the board reports.
    velocity_sensor_ = !arm.differentiate_velocity;
    const JointVector qd = plant_.qd();
    bus_->boot(sensor_.measure(plant_.q(), 0.0), velocity_sensor_ ? &qd : nullptr);
  }

  Plant plant_;
  JointSensor<kDof> sensor_;
  JointSensor<kDof> fast_sensor_;  // node wiring: the fast-loop samples between SYNCs
  Disturbance<kDof> disturbance_;
  std::optional<math::FilteredDifferentiator<double, kDof>> differentiator_;
  std::optional<JointVector> diffusion_;  // rad^2/s per joint
  Random diffusion_rng_;
  double plant_step_s_ = 1e-4;
  JointVector commanded_ = JointVector::Zero();
  JointVector before_ = JointVector::Zero();  // node wiring: up to switch_after_s_
  JointVector after_ = JointVector::Zero();   // what the plant gets over the period
  double switch_after_s_ = 0.0;
  bool velocity_sensor_ = false;
  std::unique_ptr<NodeBus<kDof>> bus_;
};

}  // namespace antsm::sil
