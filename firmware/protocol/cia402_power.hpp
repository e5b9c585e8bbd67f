// The CiA 402 power drive state machine (IEC 61800-7-201 §6.3 / CiA 402-2, Figure 6): the
// controlword commands (0x6040), the statusword (0x6041) of each state, the fault reaction
// and the fault reset on a rising edge of controlword bit 7.
//   not ready to switch on -> switch on disabled -(shutdown)-> ready to switch on
//   -(switch on)-> switched on -(enable operation)-> operation enabled
//   operation enabled -(quick stop)-> quick stop active -(disable voltage)-> switch on disabled
//   any -(fault)-> fault reaction active -> fault -(fault reset 0->1)-> switch on disabled
// Torque may be applied only in operation enabled. Quick stop uses option code 2 (0x605A):
// the joint board removes torque, reports quick_stop_done() and enters switch on disabled.
#pragma once

#include <array>
#include <cstdint>

namespace antsm::protocol {

enum class PowerState : std::uint8_t {
  kNotReadyToSwitchOn,
  kSwitchOnDisabled,
  kReadyToSwitchOn,
  kSwitchedOn,
  kOperationEnabled,
  kQuickStopActive,
  kFaultReactionActive,
  kFault,
};

namespace controlword {
inline constexpr std::uint16_t kSwitchOn = 0x0001;
inline constexpr std::uint16_t kEnableVoltage = 0x0002;
inline constexpr std::uint16_t kQuickStop = 0x0004;  // active low
inline constexpr std::uint16_t kEnableOperation = 0x0008;
inline constexpr std::uint16_t kFaultReset = 0x0080;
// The commands of CiA 402 Table 4 as the words a master sends.
inline constexpr std::uint16_t kShutdownCmd = 0x0006;
inline constexpr std::uint16_t kSwitchOnCmd = 0x0007;
inline constexpr std::uint16_t kEnableOperationCmd = 0x000F;
inline constexpr std::uint16_t kDisableVoltageCmd = 0x0000;
inline constexpr std::uint16_t kQuickStopCmd = 0x0002;
inline constexpr std::uint16_t kFaultResetCmd = 0x0080;
}  // namespace controlword

namespace statusword {
inline constexpr std::uint16_t kReadyToSwitchOn = 0x0001;
inline constexpr std::uint16_t kSwitchedOn = 0x0002;
inline constexpr std::uint16_t kOperationEnabled = 0x0004;
inline constexpr std::uint16_t kFault = 0x0008;
inline constexpr std::uint16_t kVoltageEnabled = 0x0010;
inline constexpr std::uint16_t kQuickStop = 0x0020;  // 0: quick stop active
inline constexpr std::uint16_t kSwitchOnDisabled = 0x0040;
inline constexpr std::uint16_t kWarning = 0x0080;
inline constexpr std::uint16_t kRemote = 0x0200;
inline constexpr std::uint16_t kTargetReached = 0x0400;
inline constexpr std::uint16_t kInternalLimit = 0x0800;
}  // namespace statusword

// The state bits of the statusword (CiA 402 Table 30), without the informative bits.
constexpr std::uint16_t state_bits(PowerState s) {
  switch (s) {
    case PowerState::kNotReadyToSwitchOn:
      return 0x0000;
    case PowerState::kSwitchOnDisabled:
      return 0x0040;
    case PowerState::kReadyToSwitchOn:
      return 0x0021;
    case PowerState::kSwitchedOn:
      return 0x0023;
    case PowerState::kOperationEnabled:
      return 0x0027;
    case PowerState::kQuickStopActive:
      return 0x0007;
    case PowerState::kFaultReactionActive:
      return 0x000F;
    case PowerState::kFault:
      return 0x0008;
  }
  return 0x0000;
}

// The state a statusword shows (what a master decodes), by the masks of Table 30.
constexpr PowerState decode_state(std::uint16_t sw) {
  struct Pattern {
    std::uint16_t mask;
    std::uint16_t bits;
    PowerState state;
  };
  constexpr std::array<Pattern, 8> kPatterns{{
      {0x004F, 0x0000, PowerState::kNotReadyToSwitchOn},
      {0x004F, 0x0040, PowerState::kSwitchOnDisabled},
      {0x006F, 0x0021, PowerState::kReadyToSwitchOn},
      {0x006F, 0x0023, PowerState::kSwitchedOn},
      {0x006F, 0x0027, PowerState::kOperationEnabled},
      {0x006F, 0x0007, PowerState::kQuickStopActive},
      {0x004F, 0x000F, PowerState::kFaultReactionActive},
      {0x004F, 0x0008, PowerState::kFault},
  }};
  for (const Pattern& p : kPatterns) {
    if ((sw & p.mask) == p.bits) {
      return p.state;
    }
  }
  return PowerState::kNotReadyToSwitchOn;
}

class PowerStateMachine {
 public:
  // Self-test done (transition 1): switch on disabled.
  void initialised() {
    if (state_ == PowerState::kNotReadyToSwitchOn) {
      state_ = PowerState::kSwitchOnDisabled;
    }
  }

  // A fault occurred (transition 13); the reaction completes at the next fault_reacted().
  void fault() {
    if (state_ != PowerState::kFault) {
      state_ = PowerState::kFaultReactionActive;
    }
  }
  // The fault reaction (torque off or brake) is complete (transition 14).
  void fault_reacted() {
    if (state_ == PowerState::kFaultReactionActive) {
      state_ = PowerState::kFault;
    }
  }

  // Applies a controlword (CiA 402 Table 4 device-control commands).
  void on_controlword(std::uint16_t cw) {
    const bool reset_edge = (cw & controlword::kFaultReset) != 0 && !last_reset_bit_;
    last_reset_bit_ = (cw & controlword::kFaultReset) != 0;
    if (state_ == PowerState::kFault) {
      if (reset_edge) {
        state_ = PowerState::kSwitchOnDisabled;  // transition 15
      }
      return;
    }
    if (state_ == PowerState::kFaultReactionActive || state_ == PowerState::kNotReadyToSwitchOn) {
      return;
    }
    const bool ev = (cw & controlword::kEnableVoltage) != 0;
    const bool qs = (cw & controlword::kQuickStop) != 0;  // 1: no quick stop
    const bool so = (cw & controlword::kSwitchOn) != 0;
    const bool eo = (cw & controlword::kEnableOperation) != 0;
    if (!ev) {  // disable voltage (transitions 7, 9, 10, 12)
      state_ = PowerState::kSwitchOnDisabled;
      return;
    }
    if (!qs) {  // quick stop (transitions 7, 10, 11)
      state_ = state_ == PowerState::kOperationEnabled || state_ == PowerState::kQuickStopActive
                   ? PowerState::kQuickStopActive
                   : PowerState::kSwitchOnDisabled;
      return;
    }
    switch (state_) {
      case PowerState::kSwitchOnDisabled:
        if (!so) {
          state_ = PowerState::kReadyToSwitchOn;  // 2: shutdown
        }
        return;
      case PowerState::kReadyToSwitchOn:
        if (so) {
          state_ = eo ? PowerState::kOperationEnabled : PowerState::kSwitchedOn;  // 3 (+4)
        }
        return;
      case PowerState::kSwitchedOn:
        if (!so) {
          state_ = PowerState::kReadyToSwitchOn;  // 6
        } else if (eo) {
          state_ = PowerState::kOperationEnabled;  // 4
        }
        return;
      case PowerState::kOperationEnabled:
        if (!so) {
          state_ = PowerState::kReadyToSwitchOn;  // 8
        } else if (!eo) {
          state_ = PowerState::kSwitchedOn;  // 5
        }
        return;
      default:  // quick stop active leaves by quick_stop_done() (option code 2) or 12
        return;
    }
  }

  // The quick-stop reaction (torque off) is complete: quick-stop option code 2, transition
  // 12 into switch on disabled.
  void quick_stop_done() {
    if (state_ == PowerState::kQuickStopActive) {
      state_ = PowerState::kSwitchOnDisabled;
    }
  }

  PowerState state() const { return state_; }
  bool torque_enabled() const { return state_ == PowerState::kOperationEnabled; }
  bool faulted() const {
    return state_ == PowerState::kFault || state_ == PowerState::kFaultReactionActive;
  }
  std::uint16_t statusword(std::uint16_t informative = 0) const {
    return static_cast<std::uint16_t>(state_bits(state_) | (informative & 0xFF90U) |
                                      (state_ != PowerState::kNotReadyToSwitchOn &&
                                               state_ != PowerState::kSwitchOnDisabled &&
                                               state_ != PowerState::kFault
                                           ? statusword::kVoltageEnabled
                                           : 0U));
  }

 private:
  PowerState state_ = PowerState::kNotReadyToSwitchOn;
  bool last_reset_bit_ = false;
};

}  // namespace antsm::protocol
