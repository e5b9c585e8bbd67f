#include "firmware/node/joint_board.hpp"
#include "tests/support/fake_board_io.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace antsm::node {
namespace test_joint_board_local {

using protocol::CanFrame;

using test::FakeBus;
using test::FakeJoint;

// A joint with a tachometer (hal::JointVelocitySensor).
struct TachoJoint : FakeJoint {
  float velocity = 0.0F;
  bool valid = true;
  bool velocity_valid() const { return valid; }
  float velocity_rad_s() const { return velocity; }
};
static_assert(hal::JointVelocitySensor<TachoJoint>);
static_assert(!hal::JointVelocitySensor<FakeJoint>);

constexpr std::uint8_t kNode = 0x11;
constexpr TimeNs kMs = 1'000'000;

class JointBoardTest : public ::testing::Test {
 protected:
  FakeBus bus;
  FakeJoint joint;
  JointBoard<FakeBus, FakeJoint> board{bus, joint, kNode};
  TimeNs now = 0;

  hal::Frame sync() {
    hal::Frame f;
    f.id = protocol::kCobSync;
    return f;
  }
  hal::Frame command(std::int16_t torque_permille, std::uint16_t cw) {
    protocol::TorqueCommand c;
    c.torque_permille = {torque_permille, 0, 0};
    c.controlword = cw;
    return protocol::command_frame(0x201, c);
  }
  // One period: command, then SYNC; returns the frames the board sent.
  std::vector<hal::Frame> period(std::int16_t torque_permille, std::uint16_t cw) {
    now += kMs;
    board.on_frame(command(torque_permille, cw), now);
    board.on_frame(sync(), now);
    return bus.take();
  }
  void enable() {
    board.boot(now);
    board.on_frame(protocol::nmt_command_frame(protocol::NmtCommand::kStart, kNode), now);
    for (auto cw : {protocol::controlword::kShutdownCmd, protocol::controlword::kSwitchOnCmd,
                    protocol::controlword::kEnableOperationCmd}) {
      period(0, cw);
    }
    bus.take();
  }
  static const hal::Frame* find(const std::vector<hal::Frame>& fs, std::uint32_t id) {
    for (const auto& f : fs) {
      if (f.id == id) {
        return &f;
      }
    }
    return nullptr;
  }
};

TEST_F(JointBoardTest, BootsAndAnswersSdoInPreOperational) {
  board.boot(0);
  auto out = bus.take();
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(out[0].id, 0x711U);
  EXPECT_EQ(out[0].data[0], 0x00);  // boot-up
  board.on_tick(50 * kMs);
  EXPECT_TRUE(bus.take().empty());
  board.on_tick(100 * kMs);
  out = bus.take();
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(out[0].data[0], 0x7F);  // heartbeat: pre-operational
  board.on_frame(protocol::SdoServer::upload_request(kNode, od::kDeviceType, 0), 0);
  out = bus.take();
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(out[0].id, 0x591U);
  EXPECT_EQ(protocol::get_le(out[0].data, 4, 4), od::kDeviceTypeServoDrive);
  board.on_frame(sync(), 0);  // no process data before NMT start
  EXPECT_TRUE(bus.take().empty());
}

TEST_F(JointBoardTest, EnableSequenceThenTorqueAndFeedback) {
  enable();
  EXPECT_EQ(board.power_state(), protocol::PowerState::kOperationEnabled);
  joint.counts = 1200;
  const auto out = period(500, protocol::controlword::kEnableOperationCmd);
  EXPECT_FLOAT_EQ(joint.torque, 0.15F);  // 500 per mille of 0.30 N m
  const hal::Frame* fb = find(out, 0x191);
  ASSERT_NE(fb, nullptr);
  const auto d = protocol::decode_feedback(*fb, kNode);
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(d->position_counts, 1200);
  EXPECT_EQ(protocol::decode_state(d->statusword), protocol::PowerState::kOperationEnabled);
  // 1200 counts in 1 ms from 0: 1200 * 2 pi / 15000 / 1e-3 = 502.65 rad/s saturates 0x2110.
  EXPECT_EQ(d->velocity_mrad_s, 32767);
}

TEST_F(JointBoardTest, FastLoopVelocityIsTheDifferenceOfTheLastTwoSamples) {
  enable();
  // 10 kHz fast loop: 15 counts per 0.1 ms = 15 * 2 pi / 15000 / 1e-4 = 62.83 rad/s, then
  // the joint stops during the last sample interval before the SYNC.
  for (int k = 1; k <= 9; ++k) {
    joint.counts = 15 * k;
    board.on_sample(now + k * kMs / 10);
  }
  EXPECT_NEAR(board.velocity_rad_s(), 62.83F, 0.01F);
  board.on_sample(now + kMs);  // same count: zero velocity over the last 0.1 ms
  joint.counts = 9999;         // the SYNC uses the latest sample, not a fresh reading
  now += kMs;
  board.on_frame(sync(), now);
  const auto out = bus.take();
  const hal::Frame* fb = find(out, 0x191);
  ASSERT_NE(fb, nullptr);
  const auto d = protocol::decode_feedback(*fb, kNode);
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(d->position_counts, 135);
  EXPECT_EQ(d->velocity_mrad_s, 0);  // the difference over the cycle would be 56.5 rad/s
}

TEST_F(JointBoardTest, FastLoopFilterAndCounterWrap) {
  JointBoardDefaults d;
  d.velocity_filter_us = 900;  // tau = 0.9 ms: one 0.1 ms step moves 0.1 of the way
  JointBoard<FakeBus, FakeJoint> b{bus, joint, kNode, d};
  b.boot(0);
  joint.counts = INT32_MAX - 5;
  b.on_sample(0);
  joint.counts = INT32_MIN + 9;  // the counter wrapped: +15 counts
  b.on_sample(kMs / 10);
  EXPECT_NEAR(b.velocity_rad_s(), 6.283F, 1e-3F);  // 0.1 of 62.83 rad/s
}

TEST_F(JointBoardTest, VelocitySensorIsReportedInsteadOfTheDifference) {
  TachoJoint tacho;
  JointBoard<FakeBus, TachoJoint> b{bus, tacho, kNode};
  b.boot(0);
  tacho.counts = 500;
  tacho.velocity = -1.25F;
  b.on_sample(kMs / 10);
  EXPECT_FLOAT_EQ(b.velocity_rad_s(), -1.25F);
  tacho.velocity = std::numeric_limits<float>::quiet_NaN();  // a broken sensor never leaks
  b.on_sample(2 * kMs / 10);
  EXPECT_FLOAT_EQ(b.velocity_rad_s(), 0.0F);
  tacho.valid = false;  // invalid: back to the encoder difference (no motion: 0)
  b.on_sample(3 * kMs / 10);
  EXPECT_FLOAT_EQ(b.velocity_rad_s(), 0.0F);
}

// Found by fuzz_joint_board: each of these left a torque applied.
TEST_F(JointBoardTest, LeavingOperationEnabledRemovesTorqueWithoutWaitingForSync) {
  // 0x0007 from operation enabled is "disable operation" (CiA 402 Table 4).
  for (auto cw : {protocol::controlword::kSwitchOnCmd, protocol::controlword::kShutdownCmd,
                  protocol::controlword::kQuickStopCmd}) {
    enable();
    period(500, protocol::controlword::kEnableOperationCmd);
    ASSERT_FLOAT_EQ(joint.torque, 0.15F);
    board.on_frame(command(500, cw), now);  // no SYNC follows
    EXPECT_FLOAT_EQ(joint.torque, 0.0F) << "controlword " << cw;
    EXPECT_FLOAT_EQ(board.applied_torque_nm(), 0.0F);
  }
}

TEST_F(JointBoardTest, BrakeNeverExceedsTheMaximumTorque) {
  enable();
  board.dictionary().set(od::kMaxTorque, 0, 100);  // 0x6072 = 10 %, below the brake cap 30 %
  joint.counts = 0;
  period(0, protocol::controlword::kEnableOperationCmd);
  for (int k = 0; k < 5; ++k) {  // fast motion, and the commands stop: the watchdog brakes
    joint.counts += 300;         // 126 rad/s: the uncapped brake would be 2.5 N m
    now += kMs;
    board.on_frame(sync(), now);
  }
  ASSERT_EQ(board.power_state(), protocol::PowerState::kFault);
  ASSERT_NE(board.applied_torque_nm(), 0.0F);
  EXPECT_LE(std::abs(board.applied_torque_nm()), 0.030F + 1e-6F);  // 100 per mille of 0.30
}

// Found by fuzz_joint_board: an SDO write lowering 0x6072 under the brake's torque took
// effect only at the next SYNC.
TEST_F(JointBoardTest, LoweringTheLimitBySdoCapsTheBrakeAtOnce) {
  enable();
  period(0, protocol::controlword::kEnableOperationCmd);
  for (int k = 0; k < 5; ++k) {
    joint.counts += 300;
    now += kMs;
    board.on_frame(sync(), now);
  }
  ASSERT_EQ(board.power_state(), protocol::PowerState::kFault);
  ASSERT_GT(std::abs(joint.torque), 0.031F);
  board.on_frame(protocol::SdoServer::download_request(kNode, od::kMaxTorque, 0, 100, 2), now);
  EXPECT_LE(std::abs(joint.torque), 0.030F + 1e-6F);  // 100 per mille of 0.30 N m, no SYNC
}

TEST_F(JointBoardTest, SilentMasterRemovesEvenTheBrakeTorque) {
  enable();
  period(0, protocol::controlword::kEnableOperationCmd);
  for (int k = 0; k < 5; ++k) {  // commands stop, SYNC goes on: fault, viscous brake
    joint.counts += 300;
    now += kMs;
    board.on_frame(sync(), now);
  }
  ASSERT_NE(board.applied_torque_nm(), 0.0F);
  board.on_tick(now + 5 * kMs);  // then SYNC stops too
  EXPECT_FLOAT_EQ(joint.torque, 0.0F);
  EXPECT_FLOAT_EQ(board.applied_torque_nm(), 0.0F);
}

// Found by the vcan closed loop: a command before the first SYNC judged the position guard
// on an angle never sampled (0) and sent a position-limit EMCY.
TEST_F(JointBoardTest, CommandBeforeTheFirstSyncNeitherGuardsNorAppliesAStaleAngle) {
  JointBoardDefaults d;
  d.position_min = -9000;  // a range that excludes 0 counts
  d.position_max = -1000;
  JointBoard<FakeBus, FakeJoint> b{bus, joint, kNode, d};
  b.boot(0);
  b.on_frame(protocol::nmt_command_frame(protocol::NmtCommand::kStart, kNode), 0);
  bus.take();
  b.on_frame(command(0, protocol::controlword::kShutdownCmd), 0);
  EXPECT_EQ(b.counters().emcy_sent, 0U);
  EXPECT_EQ(b.counters().limit_events, 0U);
  EXPECT_FLOAT_EQ(joint.torque, 0.0F);
}

TEST_F(JointBoardTest, ResetClearsTheReportedTorque) {
  enable();
  period(500, protocol::controlword::kEnableOperationCmd);
  ASSERT_FLOAT_EQ(board.applied_torque_nm(), 0.15F);
  board.on_frame(protocol::nmt_command_frame(protocol::NmtCommand::kResetNode, kNode), now);
  EXPECT_FLOAT_EQ(joint.torque, 0.0F);
  EXPECT_FLOAT_EQ(board.applied_torque_nm(), 0.0F);
}

TEST_F(JointBoardTest, SynchronousTargetTakesEffectAtTheNextSync) {
  enable();
  now += kMs;
  board.on_frame(command(500, protocol::controlword::kEnableOperationCmd), now);
  EXPECT_FLOAT_EQ(joint.torque, 0.0F);  // not before the SYNC
  board.on_frame(sync(), now);
  EXPECT_FLOAT_EQ(joint.torque, 0.15F);
}

TEST_F(JointBoardTest, EventDrivenTargetTakesEffectOnReception) {
  JointBoardDefaults d;
  d.rpdo_transmission = od::kTransmissionEventDriven;
  JointBoard<FakeBus, FakeJoint> b{bus, joint, kNode, d};
  b.boot(now);
  b.on_frame(protocol::nmt_command_frame(protocol::NmtCommand::kStart, kNode), now);
  for (auto cw : {protocol::controlword::kShutdownCmd, protocol::controlword::kSwitchOnCmd,
                  protocol::controlword::kEnableOperationCmd}) {
    now += kMs;
    b.on_frame(command(0, cw), now);
    b.on_frame(sync(), now);
  }
  ASSERT_EQ(b.power_state(), protocol::PowerState::kOperationEnabled);
  now += kMs;
  b.on_frame(command(-400, protocol::controlword::kEnableOperationCmd), now);
  EXPECT_FLOAT_EQ(joint.torque, -0.12F);  // at once: -400 per mille of 0.30 N m
  b.on_frame(sync(), now);
  EXPECT_FLOAT_EQ(joint.torque, -0.12F);  // and held through the SYNC
  // Before the drive is enabled an event-driven target applies nothing.
  b.on_frame(command(300, protocol::controlword::kShutdownCmd), now);
  EXPECT_FLOAT_EQ(joint.torque, 0.0F);
}

TEST_F(JointBoardTest, WatchdogFaultsBrakesAndLatchesUntilFaultReset) {
  enable();
  joint.counts = 0;
  period(0, protocol::controlword::kEnableOperationCmd);
  joint.counts = 15;  // moving: 15 counts / ms = 6.28 rad/s
  std::vector<hal::Frame> out;
  for (int k = 0; k < 4; ++k) {  // 0x2120 = 3 periods allowed without a command
    now += kMs;
    board.on_frame(sync(), now);
    joint.counts += 15;
    const auto sent = bus.take();
    out.insert(out.end(), sent.begin(), sent.end());
  }
  EXPECT_EQ(board.power_state(), protocol::PowerState::kFault);
  EXPECT_EQ(board.counters().watchdog_expiries, 1U);
  const hal::Frame* emcy = find(out, 0x091);
  ASSERT_NE(emcy, nullptr);
  EXPECT_EQ(protocol::decode_emcy(*emcy)->code, protocol::emcy_code::kRpdoTimeout);
  // Viscous brake: -0.02 N m s/rad * 6.28 rad/s = -0.126 N m, beyond the cap of 300 per
  // mille of 0.30 N m, so the brake applies -0.09 N m.
  EXPECT_NEAR(joint.torque, -0.09F, 1e-6F);
  period(800, protocol::controlword::kEnableOperationCmd);  // commands do not clear it
  EXPECT_EQ(board.power_state(), protocol::PowerState::kFault);
  period(0, protocol::controlword::kFaultResetCmd);
  EXPECT_EQ(board.power_state(), protocol::PowerState::kSwitchOnDisabled);
  EXPECT_EQ(joint.torque, 0.0F);
}

TEST_F(JointBoardTest, TorqueOffReactionWhenConfigured) {
  board.dictionary().set(od::kWatchdogReaction, 0, 0);
  enable();
  joint.counts = 0;
  period(0, protocol::controlword::kEnableOperationCmd);
  for (int k = 0; k < 4; ++k) {
    now += kMs;
    joint.counts += 15;
    board.on_frame(sync(), now);
  }
  EXPECT_EQ(board.power_state(), protocol::PowerState::kFault);
  EXPECT_EQ(joint.torque, 0.0F);
}

TEST_F(JointBoardTest, PositionGuardBlocksTorqueOutwardAndReportsOnce) {
  enable();
  joint.counts = 6100;  // above 0x607D:02 = 6000
  auto out = period(500, protocol::controlword::kEnableOperationCmd);
  EXPECT_EQ(joint.torque, 0.0F);
  const hal::Frame* emcy = find(out, 0x091);
  ASSERT_NE(emcy, nullptr);
  EXPECT_EQ(protocol::decode_emcy(*emcy)->code, protocol::emcy_code::kPositionLimit);
  const auto fb = protocol::decode_feedback(*find(out, 0x191), kNode);
  EXPECT_NE(fb->statusword & protocol::statusword::kInternalLimit, 0);
  out = period(-500, protocol::controlword::kEnableOperationCmd);  // back inwards: allowed
  EXPECT_FLOAT_EQ(joint.torque, -0.15F);
  EXPECT_EQ(find(out, 0x091), nullptr);  // reported once per excursion
  EXPECT_EQ(board.counters().limit_events, 1U);
}

TEST_F(JointBoardTest, BadCommandsAreCountedAndNeverApplied) {
  enable();
  period(300, protocol::controlword::kEnableOperationCmd);
  EXPECT_FLOAT_EQ(joint.torque, 0.09F);
  hal::Frame shorter = command(800, protocol::controlword::kEnableOperationCmd);
  shorter.dlc = 6;
  board.on_frame(shorter, now);
  board.on_frame(command(1500, protocol::controlword::kEnableOperationCmd), now);  // > 0x6072
  EXPECT_EQ(board.counters().rejected_commands, 2U);
  now += kMs;
  board.on_frame(sync(), now);
  EXPECT_FLOAT_EQ(joint.torque, 0.09F);  // the last valid command is held
}

TEST_F(JointBoardTest, ParametersAreLockedWhileTorqueIsEnabled) {
  enable();
  board.on_frame(protocol::SdoServer::download_request(kNode, od::kMaxTorque, 0, 500, 2), now);
  auto out = bus.take();
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(protocol::get_le(out[0].data, 4, 4), protocol::sdo_abort::kDeviceState);
  period(0, protocol::controlword::kSwitchOnCmd);  // disable operation
  board.on_frame(protocol::SdoServer::download_request(kNode, od::kMaxTorque, 0, 500, 2), now);
  out = bus.take();
  EXPECT_EQ(out[0].data[0], 0x60);
  EXPECT_EQ(board.dictionary().get(od::kMaxTorque), 500);
}

TEST_F(JointBoardTest, NmtStopRemovesTorqueAndResetReboots) {
  enable();
  period(500, protocol::controlword::kEnableOperationCmd);
  EXPECT_NE(joint.torque, 0.0F);
  board.on_frame(protocol::nmt_command_frame(protocol::NmtCommand::kStop, 0), now);
  EXPECT_EQ(joint.torque, 0.0F);
  EXPECT_EQ(board.nmt_state(), protocol::NmtState::kStopped);
  board.on_frame(protocol::nmt_command_frame(protocol::NmtCommand::kResetNode, kNode), now);
  const auto out = bus.take();
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(out[0].data[0], 0x00);  // boot-up again
  EXPECT_EQ(board.nmt_state(), protocol::NmtState::kPreOperational);
  EXPECT_EQ(board.power_state(), protocol::PowerState::kSwitchOnDisabled);
}

TEST_F(JointBoardTest, QuickStopRemovesTorqueAndEndsInSwitchOnDisabled) {
  enable();
  period(500, protocol::controlword::kEnableOperationCmd);
  EXPECT_NE(joint.torque, 0.0F);
  period(500, protocol::controlword::kQuickStopCmd);
  EXPECT_EQ(joint.torque, 0.0F);
  EXPECT_EQ(board.power_state(), protocol::PowerState::kSwitchOnDisabled);
}

TEST_F(JointBoardTest, NoSyncAtAllStillTripsTheWatchdog) {
  // The master dies: no SYNC, no command. The period watchdog cannot count; the time-based
  // one in on_tick faults after (0x2120 + 1) cycle periods.
  enable();
  period(500, protocol::controlword::kEnableOperationCmd);
  EXPECT_FLOAT_EQ(joint.torque, 0.15F);
  board.on_tick(now + 3 * kMs);
  EXPECT_EQ(board.power_state(), protocol::PowerState::kOperationEnabled);
  board.on_tick(now + 5 * kMs);
  EXPECT_EQ(board.power_state(), protocol::PowerState::kFault);
  EXPECT_EQ(board.counters().watchdog_expiries, 1U);
  EXPECT_EQ(joint.torque, 0.0F);  // torque off: without SYNC there is no velocity to brake on
  board.on_tick(now + 50 * kMs);
  EXPECT_EQ(joint.torque, 0.0F);
}

TEST_F(JointBoardTest, RestartAfterNmtStopNeedsTheEnableSequenceAgain) {
  enable();
  period(500, protocol::controlword::kEnableOperationCmd);
  board.on_frame(protocol::nmt_command_frame(protocol::NmtCommand::kEnterPreOperational, 0), now);
  EXPECT_EQ(joint.torque, 0.0F);
  EXPECT_EQ(board.power_state(), protocol::PowerState::kSwitchOnDisabled);
  board.on_frame(protocol::nmt_command_frame(protocol::NmtCommand::kStart, 0), now);
  now += kMs;
  board.on_frame(sync(), now);  // the old target must not come back
  EXPECT_EQ(joint.torque, 0.0F);
}

TEST_F(JointBoardTest, FullMailboxesAreCounted) {
  bus.mailboxes = 0;
  board.boot(0);
  EXPECT_EQ(board.counters().tx_failures, 1U);
}

}  // namespace test_joint_board_local
}  // namespace antsm::node
