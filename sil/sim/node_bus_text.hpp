// The arm bus's faults and boot errors in words, for reports and errors (sil/sim/node_bus.hpp).
#pragma once

#include "firmware/node/arm_boot_plan.hpp"
#include "firmware/node/arm_fault.hpp"
#include "sil/common/hex.hpp"

#include <string>

namespace antsm::sil {

inline const char* name_of(node::ArmFault f) {
  switch (f) {
    case node::ArmFault::kNone:
      return "none";
    case node::ArmFault::kJointEmergency:
      return "joint emergency";
    case node::ArmFault::kJointFaultState:
      return "joint fault state";
    case node::ArmFault::kHeartbeatLost:
      return "heartbeat lost";
    case node::ArmFault::kJointRebooted:
      return "joint rebooted";
    case node::ArmFault::kStaleFeedback:
      return "stale feedback";
    case node::ArmFault::kNonFiniteCommand:
      return "non-finite command";
    case node::ArmFault::kBoardBoot:
      return "board boot failed";
    case node::ArmFault::kImplausiblePosition:
      return "implausible position";
    case node::ArmFault::kImplausibleVelocity:
      return "implausible velocity";
    case node::ArmFault::kFrozenEncoder:
      return "frozen encoder";
    case node::ArmFault::kBusOff:
      return "bus off";
    case node::ArmFault::kBusErrorPassive:
      return "bus error passive";
    case node::ArmFault::kBabblingNode:
      return "babbling node";
  }
  return "unknown";
}

// A board's boot error in words, with its values ("" when there is none).
inline std::string describe(const node::BootError& e) {
  if (e.node == 0) {
    return "";
  }
  const std::string s = "; board 0x" + hex_digits(e.node, 2) + ", CiA 302-2 error " +
                        std::string(1, static_cast<char>(e.code)) + " at 0x" +
                        hex_digits(e.index, 4) + ":" + hex_digits(e.sub, 2);
  if (e.abort_code != 0) {
    return s + ": SDO abort 0x" + hex_digits(e.abort_code, 8);
  }
  return s + ": read 0x" + hex_digits(e.read, 8) + ", expected 0x" + hex_digits(e.expected, 8);
}

}  // namespace antsm::sil
