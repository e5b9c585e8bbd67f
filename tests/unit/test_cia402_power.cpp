#include "firmware/protocol/cia402_power.hpp"

#include <gtest/gtest.h>

namespace antsm::protocol {
namespace test_cia402_power_local {

using namespace controlword;

TEST(Cia402Power, StandardEnableSequence) {
  PowerStateMachine p;
  EXPECT_EQ(p.state(), PowerState::kNotReadyToSwitchOn);
  p.on_controlword(kEnableOperationCmd);  // ignored before initialisation
  EXPECT_EQ(p.state(), PowerState::kNotReadyToSwitchOn);
  p.initialised();
  EXPECT_EQ(p.state(), PowerState::kSwitchOnDisabled);
  p.on_controlword(kEnableOperationCmd);  // must pass through shutdown first
  EXPECT_EQ(p.state(), PowerState::kSwitchOnDisabled);
  p.on_controlword(kShutdownCmd);
  EXPECT_EQ(p.state(), PowerState::kReadyToSwitchOn);
  p.on_controlword(kSwitchOnCmd);
  EXPECT_EQ(p.state(), PowerState::kSwitchedOn);
  EXPECT_FALSE(p.torque_enabled());
  p.on_controlword(kEnableOperationCmd);
  EXPECT_EQ(p.state(), PowerState::kOperationEnabled);
  EXPECT_TRUE(p.torque_enabled());
  p.on_controlword(kSwitchOnCmd);  // disable operation (5)
  EXPECT_EQ(p.state(), PowerState::kSwitchedOn);
  p.on_controlword(kEnableOperationCmd);
  p.on_controlword(kDisableVoltageCmd);
  EXPECT_EQ(p.state(), PowerState::kSwitchOnDisabled);
}

TEST(Cia402Power, QuickStopRemovesTorqueThenSwitchOnDisabled) {
  PowerStateMachine p;
  p.initialised();
  for (auto cw : {kShutdownCmd, kSwitchOnCmd, kEnableOperationCmd}) {
    p.on_controlword(cw);
  }
  p.on_controlword(kQuickStopCmd);
  EXPECT_EQ(p.state(), PowerState::kQuickStopActive);
  EXPECT_FALSE(p.torque_enabled());
  p.on_controlword(kEnableOperationCmd);  // option code 2: no way back to operation
  EXPECT_EQ(p.state(), PowerState::kQuickStopActive);
  p.quick_stop_done();
  EXPECT_EQ(p.state(), PowerState::kSwitchOnDisabled);
}

TEST(Cia402Power, FaultLatchesUntilARisingFaultResetEdge) {
  PowerStateMachine p;
  p.initialised();
  for (auto cw : {kShutdownCmd, kSwitchOnCmd, kEnableOperationCmd}) {
    p.on_controlword(cw);
  }
  p.fault();
  EXPECT_EQ(p.state(), PowerState::kFaultReactionActive);
  EXPECT_FALSE(p.torque_enabled());
  p.on_controlword(kFaultResetCmd);  // too early: the reaction is not complete
  EXPECT_EQ(p.state(), PowerState::kFaultReactionActive);
  p.fault_reacted();
  EXPECT_EQ(p.state(), PowerState::kFault);
  p.on_controlword(kFaultResetCmd);  // bit 7 still high: no new edge
  EXPECT_EQ(p.state(), PowerState::kFault);
  p.on_controlword(kEnableOperationCmd);
  EXPECT_EQ(p.state(), PowerState::kFault);
  p.on_controlword(kFaultResetCmd);  // 0 -> 1
  EXPECT_EQ(p.state(), PowerState::kSwitchOnDisabled);
}

TEST(Cia402Power, StatuswordDecodesBackToEveryState) {
  for (auto s :
       {PowerState::kNotReadyToSwitchOn, PowerState::kSwitchOnDisabled,
        PowerState::kReadyToSwitchOn, PowerState::kSwitchedOn, PowerState::kOperationEnabled,
        PowerState::kQuickStopActive, PowerState::kFaultReactionActive, PowerState::kFault}) {
    EXPECT_EQ(decode_state(state_bits(s)), s);
    // Informative bits (remote, target reached, warning) do not change the decoded state.
    EXPECT_EQ(decode_state(static_cast<std::uint16_t>(state_bits(s) | 0x0690U)), s);
  }
  PowerStateMachine p;
  p.initialised();
  EXPECT_EQ(p.statusword(statusword::kRemote), 0x0240);
}

}  // namespace test_cia402_power_local
}  // namespace antsm::protocol
