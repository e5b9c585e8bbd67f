// Where the process data the joint board writes every period (statusword, actual values,
// the target and controlword it was sent, the error register) sit in its sealed
// dictionary: found once at construction, so publishing them on the 1 kHz path is a
// typed store without a search.
#pragma once

#include "firmware/node/joint_board_dictionary.hpp"

#include <cstdint>

namespace antsm::node {

struct JointBoardProcessData {
  protocol::OdSlot<std::uint8_t> error_register;
  protocol::OdSlot<std::uint16_t> controlword;
  protocol::OdSlot<std::uint16_t> statusword;
  protocol::OdSlot<std::int32_t> position_actual;
  protocol::OdSlot<std::int16_t> target_torque;
  protocol::OdSlot<std::int16_t> torque_actual;
  protocol::OdSlot<std::int16_t> velocity;

  // Every object found with its type (part of the board's self-test).
  bool valid() const {
    return error_register.valid() && controlword.valid() && statusword.valid() &&
           position_actual.valid() && target_torque.valid() && torque_actual.valid() &&
           velocity.valid();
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
  return p;
}

}  // namespace antsm::node
