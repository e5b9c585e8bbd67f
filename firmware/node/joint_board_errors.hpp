// How the joint board reports its errors: the pre-defined error field 0x1003 (the newest
// at sub 1, up to kErrorHistoryLength; the code in the low word, the joint's command slot
// in the high word, CiA 301 7.5.2.5) and the EMCY frame on the COB-ID of 0x1014 with the
// command slot in the first manufacturer byte.
#pragma once

#include "firmware/node/command_freshness.hpp"
#include "firmware/node/joint_board_parameters.hpp"
#include "firmware/node/joint_board_process_data.hpp"
#include "firmware/protocol/cia402_power.hpp"
#include "firmware/protocol/emcy.hpp"
#include "firmware/protocol/error_history.hpp"

#include <cstdint>

namespace antsm::node {

inline void record_error(JointBoardDictionary& od, const JointBoardProcessData& pdo,
                         std::uint16_t code, std::uint8_t slot) {
  protocol::push_error(
      od, pdo.error_count, pdo.error_history,
      static_cast<std::uint32_t>(code) | (static_cast<std::uint32_t>(slot) << 16U));
}

// The statusword 0x6041 (remote; internal limit while outside 0x607D; the feedback's alive
// counter in bits 14-15, command_freshness.hpp) and the error register 0x1001: in fault the
// fault's register, otherwise the generic bit while outside 0x607D.
inline void publish_drive_state(JointBoardDictionary& od, const JointBoardProcessData& pdo,
                                const protocol::PowerStateMachine& power, bool outside_limit,
                                std::uint8_t fault_register, std::uint8_t feedback_alive) {
  auto info = static_cast<std::uint16_t>(
      protocol::statusword::kRemote |
      (static_cast<unsigned>(feedback_alive & 0x3U) << kFeedbackAliveShift));
  if (outside_limit) {
    info |= protocol::statusword::kInternalLimit;
  }
  od.publish(pdo.statusword, power.statusword(info));
  const std::uint8_t limit = outside_limit ? protocol::error_register::kGeneric : 0;
  od.publish(pdo.error_register,
             power.state() == protocol::PowerState::kFault ? fault_register : limit);
}

inline protocol::CanFrame emcy_frame(const JointBoardParameters& p, std::uint8_t node,
                                     std::uint16_t code, std::uint8_t reg) {
  protocol::Emergency e;
  e.node = node;
  e.code = code;
  e.error_register = reg;
  e.vendor[0] = p.command_slot;
  protocol::CanFrame f = protocol::emcy_frame(e);
  f.id = p.emcy_cob_id;
  return f;
}

}  // namespace antsm::node
