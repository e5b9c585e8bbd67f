// The arm controller's table for booting its boards (CiA 302-2 §4.2, arm_boot.hpp runs it):
// what it expects of each board (identity 0x1F84-0x1F88 and its ratings), the PDO
// configuration it writes, and the boot's steps, one SDO transfer each.
#pragma once

#include "firmware/node/joint_board_access.hpp"
#include "firmware/node/joint_board_dictionary.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>

namespace antsm::node {

// What the controller expects of a board (0x1F84-0x1F88 of CiA 302; 0: not compared).
struct BoardIdentity {
  std::uint32_t device_type = od::kDeviceTypeServoDrive;
  std::uint32_t vendor_id = 0;
  std::uint32_t product_code = JointBoardDefaults{}.product_code;
  std::uint32_t revision = 0;
  std::uint32_t serial = 0;
};

// CiA 302-2 boot error codes (R is this project's: a rating differs).
enum class BootErrorCode : std::uint8_t {
  kNone = 0,
  kNoResponse = 'B',
  kDeviceType = 'C',
  kVendor = 'D',
  kConfiguration = 'J',
  kProductCode = 'M',
  kRevision = 'N',
  kSerial = 'O',
  kRating = 'R',
};

struct BootError {
  std::uint8_t node = 0;
  BootErrorCode code = BootErrorCode::kNone;
  std::uint16_t index = 0;
  std::uint8_t sub = 0;
  std::uint32_t expected = 0;    // the value compared with, or the value written
  std::uint32_t read = 0;        // the board's value (a failed comparison)
  std::uint32_t abort_code = 0;  // the SDO abort (a failed transfer), 0 otherwise
};

// One board's part of the controller's table.
struct BoardBootPlan {
  std::uint8_t node = 0;
  BoardIdentity identity{};
  std::uint32_t rated_torque_mnm = 0;
  std::uint32_t encoder_increments = 0;
  bool configure = false;
  std::uint8_t slot = 0;
  std::uint32_t command_cob_id = 0;
  std::uint8_t rpdo_transmission = od::kTransmissionSynchronous;
  std::uint32_t period_us = 1000;
  std::uint16_t heartbeat_ms = 100;
  std::uint8_t watchdog_periods = 3;
  std::uint8_t alive_step = 2;       // 0x2127 (0: the board checks no counter)
  std::uint32_t sync_window_us = 0;  // 0x1007 (0: no window)
};

struct BootOp {
  bool upload = true;
  std::uint16_t index = 0;
  std::uint8_t sub = 0;
  std::uint32_t value = 0;  // written, or expected (check)
  std::uint8_t bytes = 4;
  bool check = false;
  BootErrorCode code = BootErrorCode::kConfiguration;
};

inline constexpr std::size_t kBootSteps = 24;

// Steps 0-7 (identity and ratings) of a board's boot; nullopt: skipped.
constexpr std::optional<BootOp> board_identity_op(const BoardBootPlan& p, std::size_t s) {
  using enum BootErrorCode;
  const auto read = [](std::uint16_t i, std::uint8_t sub, std::uint32_t want, BootErrorCode c) {
    return std::optional<BootOp>{BootOp{true, i, sub, want, 4, want != 0 || c == kRating, c}};
  };
  switch (s) {
    case 0:
      return read(od::kDeviceType, 0, p.identity.device_type, kDeviceType);
    case 1:
      return p.identity.vendor_id != 0 ? read(od::kIdentity, 1, p.identity.vendor_id, kVendor)
                                       : std::nullopt;
    case 2:
      return p.identity.product_code != 0
                 ? read(od::kIdentity, 2, p.identity.product_code, kProductCode)
                 : std::nullopt;
    case 3:
      return p.identity.revision != 0 ? read(od::kIdentity, 3, p.identity.revision, kRevision)
                                      : std::nullopt;
    case 4:
      return p.identity.serial != 0 ? read(od::kIdentity, 4, p.identity.serial, kSerial)
                                    : std::nullopt;
    case 5:
      return read(od::kRatedTorque, 0, p.rated_torque_mnm, kRating);
    case 6:
      return read(od::kEncoderResolution, 1, p.encoder_increments, kRating);
    case 7:
      return read(od::kEncoderResolution, 2, 1, kRating);
    default:
      return std::nullopt;
  }
}

// Steps 8-23 of a board's boot: its PDO configuration written, or (not configure) checked.
// `cycle_read` is the board's 0x1006 as read at step 8.
constexpr std::optional<BootOp> board_configuration_op(const BoardBootPlan& p, std::size_t s,
                                                       std::uint32_t cycle_read) {
  using enum BootErrorCode;
  const auto write = [](std::uint16_t i, std::uint8_t sub, std::uint32_t v, std::uint8_t bytes) {
    return std::optional<BootOp>{BootOp{false, i, sub, v, bytes, false, kConfiguration}};
  };
  const auto verify = [](std::uint16_t i, std::uint8_t sub, std::uint32_t want) {
    return std::optional<BootOp>{BootOp{true, i, sub, want, 4, true, kConfiguration}};
  };
  if (!p.configure) {  // the board must already carry the command PDO this controller sends
    return s == 8 ? verify(od::kRpdo1Communication, 1, p.command_cob_id)
                  : (s == 9 ? verify(od::kCommandSlot, 0, p.slot) : std::nullopt);
  }
  const std::uint16_t timer = rpdo_event_timer_ms(p.watchdog_periods, p.period_us);
  // The board checks a new period against its timer and a new timer against its period.
  const bool timer_first = watchdog_from_event_timer(timer, cycle_read).result == OdResult::kOk;
  switch (s) {
    case 8:
      return std::optional<BootOp>{BootOp{true, od::kCyclePeriod, 0, 0, 4, false, kConfiguration}};
    case 9:
      return timer_first ? write(od::kRpdo1Communication, 5, timer, 2)
                         : write(od::kCyclePeriod, 0, p.period_us, 4);
    case 10:
      return timer_first ? write(od::kCyclePeriod, 0, p.period_us, 4)
                         : write(od::kRpdo1Communication, 5, timer, 2);
    case 11:
      return write(od::kRpdo1Communication, 1, od::kCobInvalid | p.command_cob_id, 4);
    case 12:
      return write(od::kRpdo1Mapping, 0, 0, 1);
    case 13:
    case 14:
    case 15:
    case 16: {
      const auto sub = static_cast<std::uint8_t>(s - 12);
      return write(od::kRpdo1Mapping, sub, rpdo1_default_map(p.slot, sub), 4);
    }
    case 17:
      return write(od::kRpdo1Mapping, 0, kRpdo1MappedObjects, 1);
    case 18:
      return write(od::kRpdo1Communication, 2, p.rpdo_transmission, 1);
    case 19:
      return write(od::kRpdo1Communication, 1, p.command_cob_id, 4);
    case 20:
      return write(od::kTpdo1Communication, 2, 1, 1);
    case 21:
      return write(od::kProducerHeartbeat, 0, p.heartbeat_ms, 2);
    case 22:
      return write(od::kAliveStep, 0, p.alive_step, 1);
    case 23:
      return write(od::kSyncWindow, 0, p.sync_window_us, 4);
    default:
      return std::nullopt;
  }
}

// Step `s` of a board's boot (nullopt: skipped).
constexpr std::optional<BootOp> board_boot_op(const BoardBootPlan& p, std::size_t s,
                                              std::uint32_t cycle_read) {
  return s < 8 ? board_identity_op(p, s) : board_configuration_op(p, s, cycle_read);
}

}  // namespace antsm::node
