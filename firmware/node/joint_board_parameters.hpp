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

#include <algorithm>
#include <cstdint>
#include <numbers>

namespace antsm::node {

struct JointBoardParameters {
  std::uint32_t rpdo_cob_id = 0;          // 0x1400:1
  bool event_driven = false;              // 0x1400:2 >= 254: a target acts on reception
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
  float counts_to_rad = 0.0F;             // 2 pi / 0x608F:1
  std::int32_t position_min = 0;          // 0x607D:1
  std::int32_t position_max = 0;          // 0x607D:2
  float velocity_filter_s = 0.0F;         // 0x2111 (0: no filter)
  std::uint8_t command_slot = 0;          // 0x2124
  bool complete = false;  // every object was there with its type (part of the self-test)
};

inline JointBoardParameters read_joint_board_parameters(const JointBoardDictionary& d) {
  JointBoardParameters p;
  bool complete = true;
  const auto get = [&]<protocol::OdValue T>(protocol::OdKey<T> key) {
    complete = complete && d.holds(key);
    return d.get(key);
  };
  p.rpdo_cob_id = get(entry::kRpdo1CobId);
  p.event_driven = get(entry::kRpdo1Transmission) >= 254;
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
  p.counts_to_rad =
      2.0F * std::numbers::pi_v<float> / static_cast<float>(get(entry::kEncoderIncrements));
  p.position_min = get(entry::kPositionMin);
  p.position_max = get(entry::kPositionMax);
  p.velocity_filter_s = static_cast<float>(get(entry::kVelocityFilter)) * 1e-6F;
  p.command_slot = get(entry::kCommandSlot);
  p.complete = complete;
  return p;
}

}  // namespace antsm::node
