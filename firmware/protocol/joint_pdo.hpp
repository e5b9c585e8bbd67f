// The synchronous process data of one arm's bus (CiA 301 PDOs, CiA 402 objects, cyclic
// synchronous torque mode 0x6060 = 10), sized so three joints at 1 kHz fit classic CAN at
// 1 Mbit/s with room to spare (see bus_load.hpp):
//
//  Feedback TPDO1 of each joint board, COB-ID 0x180 + node-ID, 8 bytes, sent on SYNC:
//    0-3  position actual value 0x6064, INT32, encoder increments
//    4-5  velocity actual value, 16-bit, object 0x2110 (INT16, 1 mrad/s; the 32-bit 0x606C
//         would not leave room for the statusword in one frame)
//    6-7  statusword 0x6041
//  Command RPDO1, one frame shared by every joint board of the arm (each maps its own slot
//  to target torque 0x6071 and the others to the INT16 dummy object 0x0003), COB-ID
//  configurable in 0x1400:01, default 0x200 + the arm controller's node-ID, 8 bytes:
//    0-1, 2-3, 4-5  target torque 0x6071 of slots 0, 1, 2: INT16 per mille of the motor
//                   rated torque 0x6076
//    6-7  controlword 0x6040, shared
//
// Decoders never trust a frame: the DLC must be 8 and every torque must lie within the
// max torque 0x6072 (per mille); anything else is rejected (the caller counts it).
#pragma once

#include "firmware/protocol/can_frame.hpp"
#include "firmware/protocol/cob_id.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <optional>

namespace antsm::protocol {

inline constexpr std::uint8_t kModeCyclicSynchronousTorque = 10;  // 0x6060
inline constexpr int kSlotsPerCommandPdo = 3;
inline constexpr double kVelocityUnitRadS = 1e-3;  // 0x2110

struct JointFeedback {
  std::int32_t position_counts = 0;
  std::int16_t velocity_mrad_s = 0;
  std::uint16_t statusword = 0;
};

constexpr CanFrame feedback_frame(std::uint8_t node, const JointFeedback& fb) {
  CanFrame f;
  f.id = kCobTpdo1 + node;
  f.dlc = 8;
  put_i32(f.data, 0, fb.position_counts);
  put_i16(f.data, 4, fb.velocity_mrad_s);
  put_le(f.data, 6, 2, fb.statusword);
  return f;
}

// The feedback of the given node, or nothing (other COB-ID or DLC != 8).
constexpr std::optional<JointFeedback> decode_feedback(const CanFrame& f, std::uint8_t node) {
  if (f.extended || f.remote || f.id != kCobTpdo1 + node || f.dlc != 8) {
    return std::nullopt;
  }
  return JointFeedback{get_i32(f.data, 0), get_i16(f.data, 4),
                       static_cast<std::uint16_t>(get_le(f.data, 6, 2))};
}

struct TorqueCommand {
  std::array<std::int16_t, kSlotsPerCommandPdo> torque_permille{};
  std::uint16_t controlword = 0;
};

constexpr CanFrame command_frame(std::uint32_t cob_id, const TorqueCommand& c) {
  CanFrame f;
  f.id = cob_id;
  f.dlc = 8;
  for (std::size_t k = 0; k < kSlotsPerCommandPdo; ++k) {
    put_i16(f.data, 2 * k, c.torque_permille[k]);
  }
  put_le(f.data, 6, 2, c.controlword);
  return f;
}

enum class PdoError : std::uint8_t { kNone, kNotThisPdo, kLength, kRange };

struct DecodedCommand {
  PdoError error = PdoError::kNone;
  TorqueCommand command{};
};

// max_permille: 0x6072 of the receiving board; every slot is checked (a corrupted slot of
// another joint means the frame is corrupted).
constexpr DecodedCommand decode_command(const CanFrame& f, std::uint32_t cob_id,
                                        std::uint16_t max_permille) {
  DecodedCommand d;
  if (f.extended || f.remote || f.id != cob_id) {
    d.error = PdoError::kNotThisPdo;
    return d;
  }
  if (f.dlc != 8) {
    d.error = PdoError::kLength;
    return d;
  }
  for (std::size_t k = 0; k < kSlotsPerCommandPdo; ++k) {
    const std::int16_t t = get_i16(f.data, 2 * k);
    if (t > static_cast<std::int32_t>(max_permille) ||
        t < -static_cast<std::int32_t>(max_permille)) {
      d.error = PdoError::kRange;
      return d;
    }
    d.command.torque_permille[k] = t;
  }
  d.command.controlword = static_cast<std::uint16_t>(get_le(f.data, 6, 2));
  return d;
}

// Scaling. Non-finite inputs map to 0; out-of-range values saturate (and say so).
struct Scaled16 {
  std::int16_t value = 0;
  bool saturated = false;
};

template <typename S>
Scaled16 to_permille(S torque_nm, S rated_nm) {
  Scaled16 r;
  if (!std::isfinite(torque_nm) || !(rated_nm > S(0))) {
    r.saturated = !std::isfinite(torque_nm);
    return r;
  }
  const S pm = std::round(torque_nm / rated_nm * S(1000));
  if (pm > S(32767) || pm < S(-32767)) {
    r.value = pm > S(0) ? std::int16_t{32767} : std::int16_t{-32767};
    r.saturated = true;
    return r;
  }
  r.value = static_cast<std::int16_t>(pm);
  return r;
}

template <typename S>
S from_permille(std::int16_t permille, S rated_nm) {
  return static_cast<S>(permille) * rated_nm / S(1000);
}

template <typename S>
Scaled16 to_velocity_units(S qd_rad_s) {
  Scaled16 r;
  if (!std::isfinite(qd_rad_s)) {
    r.saturated = true;
    return r;
  }
  const S v = std::round(qd_rad_s / S(kVelocityUnitRadS));
  if (v > S(32767) || v < S(-32767)) {
    r.value = v > S(0) ? std::int16_t{32767} : std::int16_t{-32767};
    r.saturated = true;
    return r;
  }
  r.value = static_cast<std::int16_t>(v);
  return r;
}

template <typename S>
S from_velocity_units(std::int16_t v) {
  return static_cast<S>(v) * S(kVelocityUnitRadS);
}

}  // namespace antsm::protocol
