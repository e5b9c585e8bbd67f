// What an arm controller checks of its joints and its bus beyond missing feedback, each a
// fault with its reason (ArmFault) and the same reaction: zero torque and the quick stop.
//  - implausible position: an angle outside the joint's travel (plus a margin), or a step
//    between two periods' feedback faster than the joint can move (max_speed_rad_s times
//    the time between them, plus one increment), both widened by the sensor's noise:
//    kImplausiblePosition, in the period of the feedback;
//  - implausible velocity: a reported velocity beyond max_speed_rad_s: kImplausibleVelocity,
//    in the period of the feedback;
//  - frozen encoder: the same increment count for frozen_time while every command of that
//    joint stayed above frozen_torque_fraction of its torque limit with one sign: a motor
//    pushing that hard moves its joint unless the encoder is stuck (or the joint stalls
//    against an obstacle, which is a fault too): kFrozenEncoder, frozen_time after the
//    condition began plus one period;
//  - the bus: the controller's bus-off (kBusOff) or, if error_passive_stops, error passive
//    (kBusErrorPassive), at the next tick;
//  - a babbling node: a period whose SYNC could not be queued or whose feedback did not all
//    arrive, with at least babbling_frames frames on identifiers this arm does not use:
//    kBabblingNode (the most frequent identifier in the EMCY), at that period's step.
// Every bound off by default (infinite travel and speed, frozen_time 0) except the bus's; a
// composition states its joints' (the SIL from the arm model, sil/sim/sim_arm.hpp).
#pragma once

#include "firmware/math/types.hpp"
#include "firmware/node/arm_fault.hpp"
#include "hal/can_bus.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>

namespace antsm::node {

template <int N>
struct ArmSupervisionConfig {
  static constexpr auto kJoints = static_cast<std::size_t>(N);
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  std::array<double, kJoints> position_min_rad = filled(-kInf);
  std::array<double, kJoints> position_max_rad = filled(kInf);
  double position_margin_rad = 0.0;
  // The sensor's noise standard deviation per joint, rad: the position checks allow
  // kNoiseSigmas of it (a step between two samples sqrt(2) times that), so a noisy sensor
  // widens them instead of tripping them.
  std::array<double, kJoints> noise_rad{};
  static constexpr double kNoiseSigmas = 8.0;
  double max_speed_rad_s = kInf;
  TimeNs frozen_time = 0;  // 0: no frozen-encoder check
  double frozen_torque_fraction = 0.8;
  bool error_passive_stops = true;
  std::uint16_t babbling_frames = 4;

  static constexpr std::array<double, kJoints> filled(double v) {
    std::array<double, kJoints> a{};
    a.fill(v);
    return a;
  }
};

struct SupervisionFinding {
  ArmFault fault = ArmFault::kNone;
  std::uint8_t joint = 0;    // 1-based joint, 0: none
  std::uint16_t detail = 0;  // the babbling identifier
};

template <int N>
class ArmSupervisor {
 public:
  static constexpr auto kJoints = static_cast<std::size_t>(N);

  // `limit_nm`: each joint's torque limit (0x6072 x 0x6076); `rad_per_count` its increment.
  ArmSupervisor(const ArmSupervisionConfig<N>& c, const std::array<double, kJoints>& limit_nm,
                const std::array<double, kJoints>& rad_per_count)
      : c_(c), limit_nm_(limit_nm), rad_per_count_(rad_per_count) {}

  void reset() {
    previous_valid_ = false;
    frozen_since_.fill(-1);
    foreign_.fill({});
  }

  // A period's complete feedback, sampled at `now`.
  SupervisionFinding on_feedback(const Vec<double, N>& q, const Vec<double, N>& qd,
                                 const std::array<std::int32_t, kJoints>& counts, TimeNs now) {
    SupervisionFinding f;
    for (std::size_t k = 0; k < kJoints && f.fault == ArmFault::kNone; ++k) {
      const int i = static_cast<int>(k);
      const auto joint = static_cast<std::uint8_t>(k + 1);
      const double dt = static_cast<double>(now - previous_ns_) * 1e-9;
      const double noise = ArmSupervisionConfig<N>::kNoiseSigmas * c_.noise_rad[k];
      const double margin = c_.position_margin_rad + noise;
      const double step_bound =
          c_.max_speed_rad_s * dt + rad_per_count_[k] + std::numbers::sqrt2 * noise;
      if (q(i) < c_.position_min_rad[k] - margin || q(i) > c_.position_max_rad[k] + margin ||
          (previous_valid_ && std::abs(q(i) - previous_q_(i)) > step_bound)) {
        f = {ArmFault::kImplausiblePosition, joint, 0};
      } else if (std::abs(qd(i)) > c_.max_speed_rad_s) {
        f = {ArmFault::kImplausibleVelocity, joint, 0};
      } else if (frozen(k, counts[k], now)) {
        f = {ArmFault::kFrozenEncoder, joint, 0};
      }
    }
    previous_q_ = q;
    previous_counts_ = counts;
    previous_ns_ = now;
    previous_valid_ = true;
    return f;
  }

  // The torques commanded after the feedback (the frozen check's condition).
  void on_command(const Vec<double, N>& tau) { tau_ = tau; }

  SupervisionFinding on_bus(const hal::BusStatus& s) const {
    if (s.state == hal::BusState::kBusOff) {
      return {ArmFault::kBusOff, 0, 0};
    }
    if (s.state == hal::BusState::kErrorPassive && c_.error_passive_stops) {
      return {ArmFault::kBusErrorPassive, 0, 0};
    }
    return {};
  }

  // A frame on an identifier this arm does not use.
  void on_foreign_frame(std::uint32_t id) {
    for (auto& s : foreign_) {
      if (s.count == 0 || s.id == id) {
        s.id = id;
        ++s.count;
        ++foreign_total_;
        return;
      }
    }
    ++foreign_total_;  // more identifiers than slots: counted, not named
  }
  // The end of a period (its control step): `starved` if its SYNC was refused or its
  // feedback incomplete. The foreign frames are counted per period.
  SupervisionFinding on_period(bool starved) {
    SupervisionFinding f;
    if (starved && foreign_total_ >= c_.babbling_frames) {
      ForeignId top = foreign_[0];
      for (const auto& s : foreign_) {
        top = s.count > top.count ? s : top;
      }
      f = {ArmFault::kBabblingNode, 0, static_cast<std::uint16_t>(top.id & 0x7FFU)};
    }
    foreign_.fill({});
    foreign_total_ = 0;
    return f;
  }

 private:
  // The torque commanded over the interval up to `now` is tau_ (the last command).
  bool frozen(std::size_t k, std::int32_t counts, TimeNs now) {
    const double tau = tau_(static_cast<int>(k));
    const bool pushing = c_.frozen_time > 0 && limit_nm_[k] > 0.0 &&
                         std::abs(tau) >= c_.frozen_torque_fraction * limit_nm_[k];
    if (!pushing) {
      frozen_since_[k] = -1;
      return false;
    }
    const int sign = tau > 0.0 ? 1 : -1;
    if (frozen_since_[k] < 0 || !previous_valid_ || counts != previous_counts_[k] ||
        sign != frozen_sign_[k]) {
      frozen_since_[k] = previous_valid_ && counts == previous_counts_[k] ? previous_ns_ : now;
      frozen_sign_[k] = sign;
      return false;
    }
    return now - frozen_since_[k] >= c_.frozen_time;
  }

  struct ForeignId {
    std::uint32_t id = 0;
    std::uint16_t count = 0;
  };

  ArmSupervisionConfig<N> c_;
  std::array<double, kJoints> limit_nm_;
  std::array<double, kJoints> rad_per_count_;
  Vec<double, N> previous_q_ = Vec<double, N>::Zero();
  std::array<std::int32_t, kJoints> previous_counts_{};
  TimeNs previous_ns_ = 0;
  bool previous_valid_ = false;
  Vec<double, N> tau_ = Vec<double, N>::Zero();
  std::array<TimeNs, kJoints> frozen_since_ = fill_time(-1);
  std::array<int, kJoints> frozen_sign_{};
  std::array<ForeignId, 4> foreign_{};
  std::uint32_t foreign_total_ = 0;

  static constexpr std::array<TimeNs, kJoints> fill_time(TimeNs v) {
    std::array<TimeNs, kJoints> a{};
    a.fill(v);
    return a;
  }
};

}  // namespace antsm::node
