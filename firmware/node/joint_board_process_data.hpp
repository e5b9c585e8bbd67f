// The joint board's counters (diagnostics), and where the process data it writes every
// period (statusword, actual values, the target and controlword it was sent, the error
// register, the error history) sit in its sealed dictionary: found once at construction, so
// publishing them on the 1 kHz path is a typed store without a search.
#pragma once

#include "firmware/node/joint_board_dictionary.hpp"

#include <array>
#include <cstdint>

namespace antsm::node {

struct JointBoardCounters {
  std::uint32_t syncs = 0;
  std::uint32_t commands = 0;
  std::uint32_t rejected_commands = 0;  // wrong DLC or torque out of range (0x2126)
  std::uint32_t command_faults = 0;     // 0x2125 rejected commands in a row faulted the drive
  std::uint32_t stale_commands = 0;     // repeated or skipped alive counter, past the window
  std::uint32_t watchdog_expiries = 0;
  std::uint32_t limit_events = 0;
  std::uint32_t tx_failures = 0;  // the bus refused a frame (mailboxes full, bus off)
  std::uint32_t emcy_sent = 0;
};

struct JointBoardProcessData {
  protocol::OdSlot<std::uint8_t> error_register;
  protocol::OdSlot<std::uint16_t> controlword;
  protocol::OdSlot<std::uint16_t> statusword;
  protocol::OdSlot<std::int32_t> position_actual;
  protocol::OdSlot<std::int16_t> target_torque;
  protocol::OdSlot<std::int16_t> torque_actual;
  protocol::OdSlot<std::int16_t> velocity;
  protocol::OdSlot<std::int32_t> velocity_actual;     // 0x606C
  protocol::OdSlot<std::uint8_t> error_count;         // 0x1003:00
  protocol::OdSlot<std::uint16_t> rejected_commands;  // 0x2126
  std::array<protocol::OdSlot<std::uint32_t>, kErrorHistoryLength> error_history{};

  // Every object found with its type (part of the board's self-test).
  bool valid() const {
    bool history = true;
    for (const auto& h : error_history) {
      history = history && h.valid();
    }
    return error_register.valid() && controlword.valid() && statusword.valid() &&
           position_actual.valid() && target_torque.valid() && torque_actual.valid() &&
           velocity.valid() && velocity_actual.valid() && error_count.valid() &&
           rejected_commands.valid() && history;
  }
};

inline JointBoardProcessData find_joint_board_process_data(const JointBoardDictionary& d) {
  JointBoardProcessData p;
  p.error_register = d.slot(entry::kErrorRegister);
  p.controlword = d.slot(entry::kControlword);
  p.statusword = d.slot(entry::kStatusword);
  p.position_actual = d.slot(entry::kPositionActual);
  p.target_torque = d.slot(entry::kTargetTorque);
  p.torque_actual = d.slot(entry::kTorqueActual);
  p.velocity = d.slot(entry::kVelocity16);
  p.velocity_actual = d.slot(entry::kVelocityActual);
  p.error_count = d.slot(entry::kErrorCount);
  p.rejected_commands = d.slot(entry::kRejectedCommands);
  for (std::uint8_t k = 0; k < kErrorHistoryLength; ++k) {
    p.error_history[k] = d.slot(entry::error_history(static_cast<std::uint8_t>(k + 1)));
  }
  return p;
}

}  // namespace antsm::node
