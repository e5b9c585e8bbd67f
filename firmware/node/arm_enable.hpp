// The controlword an arm controller sends all its boards in the shared command PDO: it
// walks every board towards operation enabled (CiA 402 Table 4) from the state the least
// advanced board reports; fault reset while a board is in fault and the arm fault has been
// cleared (on alternate periods, since a fault reset needs a rising edge); quick stop while
// the arm is faulted.
#pragma once

#include "firmware/protocol/cia402_power.hpp"

#include <array>
#include <cstddef>
#include <cstdint>

namespace antsm::node {

template <std::size_t N>
constexpr std::uint16_t arm_controlword(bool arm_faulted, bool reset_edge,
                                        const std::array<protocol::PowerState, N>& boards) {
  using protocol::PowerState;
  if (arm_faulted) {
    return protocol::controlword::kQuickStopCmd;
  }
  bool any_fault = false;
  PowerState least = PowerState::kOperationEnabled;
  for (const PowerState s : boards) {
    any_fault = any_fault || s == PowerState::kFault;
    if (static_cast<int>(s) < static_cast<int>(least)) {
      least = s;
    }
  }
  if (any_fault) {
    return reset_edge ? protocol::controlword::kFaultResetCmd : 0;
  }
  switch (least) {
    case PowerState::kSwitchOnDisabled:
    case PowerState::kNotReadyToSwitchOn:
      return protocol::controlword::kShutdownCmd;
    case PowerState::kReadyToSwitchOn:
      return protocol::controlword::kSwitchOnCmd;
    default:
      return protocol::controlword::kEnableOperationCmd;
  }
}

}  // namespace antsm::node
