// Emergency object of CiA 301 §7.2.7 (COB-ID 0x080 + node-ID, 8 bytes): emergency error
// code (2 bytes), error register 0x1001 (1 byte), 5 manufacturer-specific bytes. The codes
// used by the nodes of this project, from CiA 301 Table 21 and CiA 402 (the manufacturer
// bytes carry the joint and a value, see each node's description).
#pragma once

#include "firmware/protocol/can_frame.hpp"
#include "firmware/protocol/cob_id.hpp"

#include <array>
#include <cstdint>
#include <optional>

namespace antsm::protocol {

namespace emcy_code {
inline constexpr std::uint16_t kErrorReset = 0x0000;       // error reset or no error
inline constexpr std::uint16_t kCanOverrun = 0x8110;       // CAN overrun (objects lost)
inline constexpr std::uint16_t kCanErrorPassive = 0x8120;  // CAN in error passive mode
inline constexpr std::uint16_t kHeartbeatError = 0x8130;   // life guard / heartbeat error
inline constexpr std::uint16_t kRecoveredBusOff = 0x8140;  // recovered from bus off
inline constexpr std::uint16_t kCommandRejected = 0x8200;  // protocol error: not applicable
inline constexpr std::uint16_t kPdoLengthError = 0x8210;   // PDO not processed: length
inline constexpr std::uint16_t kRpdoTimeout = 0x8250;      // RPDO timeout (watchdog)
inline constexpr std::uint16_t kSyncLost = 0x8100;         // communication: no SYNC (watchdog)
inline constexpr std::uint16_t kPositionLimit = 0x8612;    // CiA 402: reference limit
inline constexpr std::uint16_t kSensorError = 0x7300;      // sensor (encoder) fault
inline constexpr std::uint16_t kSoftwareError = 0x6100;    // internal software
}  // namespace emcy_code

// Error register 0x1001 bits (CiA 301 Table 48).
namespace error_register {
inline constexpr std::uint8_t kGeneric = 0x01;
inline constexpr std::uint8_t kCurrent = 0x02;
inline constexpr std::uint8_t kVoltage = 0x04;
inline constexpr std::uint8_t kTemperature = 0x08;
inline constexpr std::uint8_t kCommunication = 0x10;
inline constexpr std::uint8_t kProfile = 0x20;
inline constexpr std::uint8_t kManufacturer = 0x80;
}  // namespace error_register

struct Emergency {
  std::uint8_t node = 0;
  std::uint16_t code = 0;
  std::uint8_t error_register = 0;
  std::array<std::uint8_t, 5> vendor{};
};

constexpr CanFrame emcy_frame(const Emergency& e) {
  CanFrame f;
  f.id = kCobEmcy + e.node;
  f.dlc = 8;
  put_le(f.data, 0, 2, e.code);
  f.data[2] = e.error_register;
  for (std::size_t k = 0; k < 5; ++k) {
    f.data[3 + k] = e.vendor[k];
  }
  return f;
}

constexpr std::optional<Emergency> decode_emcy(const CanFrame& f) {
  const CobId c = classify(f);
  if (c.kind != CobKind::kEmcy || f.dlc != 8) {
    return std::nullopt;
  }
  Emergency e;
  e.node = c.node;
  e.code = static_cast<std::uint16_t>(get_le(f.data, 0, 2));
  e.error_register = f.data[2];
  for (std::size_t k = 0; k < 5; ++k) {
    e.vendor[k] = f.data[3 + k];
  }
  return e;
}

}  // namespace antsm::protocol
