// The joint board's parameters as its fast paths use them: typed, in the units of the
// control loop and combined where a path needs the product (the torque limits in N m), so
// neither the 1 kHz SYNC nor the 10 kHz fast loop searches the dictionary or converts a
// value at each use. The board reads them again, before the next use, whenever the
// dictionary's revision moved (an SDO download, or any write through the dictionary other
// than the board's own process data): a write still takes effect at the next use.
// Each value is computed exactly as the board computed it at each use before, so the float
// results are bit for bit the same.
#pragma once

#include "firmware/math/types.hpp"
#include "firmware/node/joint_board_dictionary.hpp"
#include "firmware/protocol/cia402_power.hpp"
#include "firmware/protocol/joint_pdo.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

namespace antsm::node {

struct JointBoardParameters {
  std::uint32_t rpdo_cob_id = 0;          // 0x1400:1, the CAN-ID
  bool rpdo_active = false;               // 0x1400:1 valid and 0x1600 the command layout
  bool event_driven = false;              // 0x1400:2 >= 254: a target acts on reception
  std::uint32_t sync_cob_id = 0;          // 0x1005, the CAN-ID
  std::uint32_t emcy_cob_id = 0;          // 0x1014, the CAN-ID
  bool emcy_valid = false;                // 0x1014 bit 31 clear
  std::uint32_t tpdo_cob_id = 0;          // 0x1800:1, the CAN-ID
  bool tpdo_active = false;               // 0x1800:1 valid and 0x1A00 the feedback layout
  std::uint8_t tpdo_every = 1;            // 0x1800:2: sent on every n-th SYNC
  std::uint8_t communication_error = 1;   // 0x1029:1
  TimeNs cycle_ns = 0;                    // 0x1006
  float cycle_s = 0.0F;                   // 0x1006, for the difference over one SYNC period
  std::uint8_t watchdog_periods = 0;      // 0x2120
  TimeNs watchdog_ns = 0;                 // (0x2120 + 1) x 0x1006: the time-based watchdog
  std::uint16_t heartbeat_ms = 0;         // 0x1017
  std::uint16_t max_torque_permille = 0;  // 0x6072: commands beyond it are rejected
  float rated_nm = 0.0F;                  // 0x6076
  float max_nm = 0.0F;                    // 0x6072 x 0x6076
  bool brake = false;                     // 0x2121 = 1: viscous brake on a watchdog fault
  float brake_gain = 0.0F;                // -0x2122, N m s / rad
  float brake_cap_nm = 0.0F;              // min(0x2123, 0x6072) x 0x6076
  float counts_to_rad = 0.0F;             // 2 pi 0x608F:2 / 0x608F:1
  std::int32_t position_min = 0;          // 0x607D:1
  std::int32_t position_max = 0;          // 0x607D:2
  float velocity_filter_s = 0.0F;         // 0x2111 (0: no filter)
  std::uint8_t command_slot = 0;          // 0x2124
  std::uint8_t reject_limit = 1;          // 0x2125
  std::uint8_t alive_step = 0;            // 0x2127 (0: no check)
  TimeNs sync_window_ns = 0;              // 0x1007 (0: no window)
  bool complete = false;  // every object was there with its type (part of the self-test)
};

inline JointBoardParameters read_joint_board_parameters(const JointBoardDictionary& d) {
  JointBoardParameters p;
  bool complete = true;
  const auto get = [&]<protocol::OdValue T>(protocol::OdKey<T> key) {
    complete = complete && d.holds(key);
    return d.get(key);
  };
  const std::uint32_t rpdo_cob = get(entry::kRpdo1CobId);
  p.rpdo_cob_id = rpdo_cob & od::kCobCanIdMask;
  p.rpdo_active =
      (rpdo_cob & od::kCobInvalid) == 0 && get(entry::kRpdo1MappedCount) == kRpdo1MappedObjects;
  p.event_driven = get(entry::kRpdo1Transmission) >= 254;
  p.sync_cob_id = get(entry::kSyncCobId) & od::kCobCanIdMask;
  const std::uint32_t emcy_cob = get(entry::kEmcyCobId);
  p.emcy_cob_id = emcy_cob & od::kCobCanIdMask;
  p.emcy_valid = (emcy_cob & od::kCobInvalid) == 0;
  const std::uint32_t tpdo_cob = get(entry::kTpdo1CobId);
  p.tpdo_cob_id = tpdo_cob & od::kCobCanIdMask;
  p.tpdo_active =
      (tpdo_cob & od::kCobInvalid) == 0 && get(entry::kTpdo1MappedCount) == kTpdo1MappedObjects;
  p.tpdo_every = get(entry::kTpdo1Transmission);
  p.communication_error = get(entry::kCommunicationError);
  const std::uint32_t cycle_us = get(entry::kCyclePeriod);
  p.cycle_ns = static_cast<TimeNs>(cycle_us) * 1000;
  p.cycle_s = static_cast<float>(p.cycle_ns) * 1e-9F;
  p.watchdog_periods = get(entry::kWatchdogPeriods);
  p.watchdog_ns = (static_cast<TimeNs>(p.watchdog_periods) + 1) * p.cycle_ns;
  p.heartbeat_ms = get(entry::kProducerHeartbeat);
  p.max_torque_permille = get(entry::kMaxTorque);
  p.rated_nm = static_cast<float>(get(entry::kRatedTorque)) * 1e-3F;
  p.max_nm = p.rated_nm * static_cast<float>(p.max_torque_permille) * 1e-3F;
  p.brake = get(entry::kWatchdogReaction) == 1;
  p.brake_gain = -static_cast<float>(get(entry::kBrakeDamping)) * 1e-3F;
  const std::uint16_t cap_permille = std::min(get(entry::kBrakeTorqueCap), p.max_torque_permille);
  p.brake_cap_nm = p.rated_nm * static_cast<float>(cap_permille) * 1e-3F;
  // 2 pi x 0x608F:2 / 0x608F:1 (with one revolution, the same float as 2 pi / 0x608F:1).
  p.counts_to_rad = 2.0F * std::numbers::pi_v<float> *
                    static_cast<float>(get(entry::kMotorRevolutions)) /
                    static_cast<float>(get(entry::kEncoderIncrements));
  p.position_min = get(entry::kPositionMin);
  p.position_max = get(entry::kPositionMax);
  p.velocity_filter_s = static_cast<float>(get(entry::kVelocityFilter)) * 1e-6F;
  p.command_slot = get(entry::kCommandSlot);
  p.reject_limit = get(entry::kRejectLimit);
  p.alive_step = get(entry::kAliveStep);
  p.sync_window_ns = static_cast<TimeNs>(get(entry::kSyncWindow)) * 1000;
  p.complete = complete;
  return p;
}

// The torque the drive applies before its position guard: in operation enabled the target
// 0x6071 clipped to 0x6072; in fault with the brake reaction 0x2121 = 1 the viscous brake,
// capped; zero otherwise.
inline float drive_torque(const JointBoardParameters& p, const protocol::PowerStateMachine& power,
                          std::int16_t target_permille, float velocity_rad_s) {
  if (power.torque_enabled()) {
    const float tau = protocol::from_permille(target_permille, p.rated_nm);
    return std::clamp(tau, -p.max_nm, p.max_nm);
  }
  if (power.state() == protocol::PowerState::kFault && p.brake) {
    return std::clamp(p.brake_gain * velocity_rad_s, -p.brake_cap_nm, p.brake_cap_nm);
  }
  return 0.0F;
}

// The position guard 0x607D: no torque that drives the joint further past a limit.
inline float guard_position(const JointBoardParameters& p, std::int32_t counts, float tau) {
  const bool below = counts < p.position_min;
  const bool above = counts > p.position_max;
  return (below && tau < 0.0F) || (above && tau > 0.0F) ? 0.0F : tau;
}

// 0x606C: a velocity in increments per second, saturated to INT32 (a non-finite estimate
// reads 0).
inline std::int32_t increments_per_s(float rad_s, float counts_to_rad) {
  const float v = rad_s / counts_to_rad;
  if (!std::isfinite(v)) {
    return 0;
  }
  constexpr float kMax = 2.147483520e9F;  // the largest float below 2^31
  return static_cast<std::int32_t>(std::lround(v > kMax ? kMax : (v < -kMax ? -kMax : v)));
}

}  // namespace antsm::node
