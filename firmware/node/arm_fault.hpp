// Why an arm controller stopped its arm (ArmFault, latched until reset()), and how it says so
// on the bus: the EMCY code and error-register bits of each fault (CiA 301 Table 21; 0xFF01
// and 0xFF02 are device-specific: a joint board's own report; 0xFF03 a board that failed
// its CiA 302 boot, with its node-ID and the CiA 302-2 error letter in the EMCY; 0xFF04 a
// babbling node, with the identifier).
#pragma once

#include "firmware/protocol/emcy.hpp"
#include "firmware/protocol/nmt.hpp"

#include <cstdint>
#include <optional>

namespace antsm::node {

enum class ArmFault : std::uint8_t {
  kNone,
  kJointEmergency,   // a joint board sent an EMCY (code in last_emcy())
  kJointFaultState,  // a statusword shows fault or fault reaction
  kHeartbeatLost,
  kJointRebooted,
  kStaleFeedback,     // a control step without every joint's feedback of this period
  kNonFiniteCommand,  // the role returned a non-finite torque
  kBoardBoot,         // a board failed its boot (boot_error(), 0x2006) or the set-up is bad
  // arm_supervision.hpp:
  kImplausiblePosition,  // outside the travel, or a step faster than the joint can move
  kImplausibleVelocity,  // a reported velocity beyond the joint's speed
  kFrozenEncoder,        // no increment under a large torque for the frozen time
  kBusOff,               // this controller's CAN controller is bus-off
  kBusErrorPassive,      // ... error passive
  kBabblingNode,         // SYNC or feedback starved by frames of an unused identifier
};
inline constexpr std::uint8_t kLastArmFault = 14;

struct ArmEmcy {
  std::uint16_t code = 0;
  std::uint8_t error_register = 0;
};

constexpr ArmEmcy arm_controller_emcy(ArmFault f) {
  using namespace protocol::error_register;
  switch (f) {
    case ArmFault::kNone:
      return {};
    case ArmFault::kJointEmergency:
      return {0xFF01, kGeneric | kManufacturer};
    case ArmFault::kJointFaultState:
      return {0xFF02, kGeneric | kManufacturer};
    case ArmFault::kHeartbeatLost:
    case ArmFault::kJointRebooted:  // an unexpected boot-up: the heartbeat protocol's event
      return {protocol::emcy_code::kHeartbeatError, kGeneric | kCommunication};
    case ArmFault::kStaleFeedback:  // the feedback PDOs are this node's RPDOs
      return {protocol::emcy_code::kRpdoTimeout, kGeneric | kCommunication};
    case ArmFault::kNonFiniteCommand:
      return {protocol::emcy_code::kSoftwareError, kGeneric | kManufacturer};
    case ArmFault::kBoardBoot:
      return {0xFF03, kGeneric | kManufacturer};
    case ArmFault::kImplausiblePosition:  // CiA 402: position sensor
      return {0x7320, kGeneric | kManufacturer};
    case ArmFault::kImplausibleVelocity:  // CiA 402: speed sensor
      return {0x7310, kGeneric | kManufacturer};
    case ArmFault::kFrozenEncoder:  // CiA 402: incremental sensor 1
      return {0x7305, kGeneric | kManufacturer};
    case ArmFault::kBusOff:  // sent once the controller is back on the bus
      return {protocol::emcy_code::kRecoveredBusOff, kGeneric | kCommunication};
    case ArmFault::kBusErrorPassive:
      return {protocol::emcy_code::kCanErrorPassive, kGeneric | kCommunication};
    case ArmFault::kBabblingNode:  // the identifier in the manufacturer bytes
      return {0xFF04, kGeneric | kCommunication};
  }
  return {0xFF00, kGeneric};
}

// The NMT state change of 0x1029:01 (`behaviour`: 0 pre-operational, 1 none, 2 stopped) on
// fault f: only for communication errors (the faults whose EMCY sets the communication bit
// of the error register), and pre-operational only from operational (CiA 301 7.5.2.32).
constexpr std::optional<protocol::NmtCommand> error_behaviour(ArmFault f, std::uint8_t behaviour,
                                                              protocol::NmtState now) {
  if ((arm_controller_emcy(f).error_register & protocol::error_register::kCommunication) == 0) {
    return std::nullopt;
  }
  if (behaviour == 0 && now == protocol::NmtState::kOperational) {
    return protocol::NmtCommand::kEnterPreOperational;
  }
  if (behaviour == 2 && now != protocol::NmtState::kStopped) {
    return protocol::NmtCommand::kStop;
  }
  return std::nullopt;
}

}  // namespace antsm::node
