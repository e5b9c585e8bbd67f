// What a simulated arm is made of, from its [[arm]] table: the plant's configuration, the joint
// sensor and the disturbance; the run kinds adjust the plant's (sim_arm.hpp).
#pragma once

#include "sil/plant/arm_plant.hpp"
#include "sil/plant/disturbance.hpp"
#include "sil/plant/joint_sensor.hpp"
#include "sil/scenario/scenario.hpp"

#include <cstddef>

namespace antsm::sil {

template <model::ArmModel A>
typename ArmPlant<A>::Config plant_config(const Scenario& sc, const ArmSpec& a) {
  constexpr int kDof = A::kDof;
  typename ArmPlant<A>::Config c;
  c.true_scale = a.true_scale;
  c.friction = a.friction;
  c.friction_mapping = a.friction_mapping;
  for (std::size_t k = 0; k < a.stiction.size() && k < static_cast<std::size_t>(kDof); ++k) {
    c.stiction[k] = a.stiction[k];
  }
  c.hard_stops = a.hard_stops;
  c.environment = a.environment;
  c.physics_step_s = sc.physics_step_s;
  for (int k = 0; k < kDof; ++k) {
    c.q0(k) = a.q0[static_cast<std::size_t>(k)];
    c.qd0(k) = a.qd0[static_cast<std::size_t>(k)];
  }
  return c;
}

template <int N>
SensorSpec<N> sensor_spec(const ArmSpec& a) {
  SensorSpec<N> s;
  s.counts_per_rev = a.encoder_counts_per_rev;
  for (int k = 0; k < N; ++k) {
    s.noise_std(k) = a.noise_std[static_cast<std::size_t>(k)];
  }
  s.burst_factor = a.noise_burst_factor;
  s.burst_from_s = a.noise_burst_from_s;
  s.burst_to_s = a.noise_burst_to_s;
  return s;
}

template <int N>
DisturbanceSpec<N> disturbance_spec(const ArmSpec& a) {
  DisturbanceSpec<N> d;
  d.kind = a.disturbance;
  for (int k = 0; k < N; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    d.amplitude(k) = uk < a.disturbance_amplitude.size() ? a.disturbance_amplitude[uk] : 0.0;
    d.phase(k) = uk < a.disturbance_phase.size() ? a.disturbance_phase[uk] : 0.0;
  }
  d.frequency_hz = a.disturbance_frequency_hz;
  d.bandwidth_hz = a.disturbance_bandwidth_hz;
  d.from_s = a.disturbance_from_s;
  d.to_s = a.disturbance_to_s;
  return d;
}

}  // namespace antsm::sil
