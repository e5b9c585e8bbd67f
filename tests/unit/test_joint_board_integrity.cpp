// Command integrity at the joint board (firmware/node/command_freshness.hpp): the command
// PDO's alive counter, the synchronous window as its deadline, SYNC loss on a synchronous
// board, and the feedback's own counter.
#include "firmware/node/arm_joints.hpp"
#include "firmware/node/joint_board.hpp"
#include "tests/support/fake_board_io.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

namespace antsm::node {
namespace joint_board_integrity_test {

using test::FakeBus;
using test::FakeJoint;
namespace cw = protocol::controlword;

constexpr std::uint8_t kNode = 0x11;
constexpr TimeNs kMs = 1'000'000;

class Integrity : public ::testing::Test {
 protected:
  FakeBus bus;
  FakeJoint joint;
  JointBoard<FakeBus, FakeJoint> board{bus, joint, kNode};
  TimeNs now = 0;
  std::uint8_t alive = 0;

  void write(std::uint16_t index, std::uint8_t sub, std::uint32_t raw, std::size_t bytes) {
    bus.take();
    board.on_frame(protocol::SdoServer::download_request(kNode, index, sub, raw, bytes), now);
    const auto out = bus.take();
    ASSERT_EQ(out.size(), 1U);
    ASSERT_EQ(out[0].data[0], 0x60) << "download of 0x" << std::hex << index;
  }
  // A command with the alive counter `counter` in bits 12-15.
  static hal::Frame command(std::int16_t permille, std::uint16_t controlword,
                            std::uint8_t counter) {
    protocol::TorqueCommand c;
    c.torque_permille = {permille, 0, 0};
    c.controlword = static_cast<std::uint16_t>(controlword | (counter << kAliveShift));
    return protocol::command_frame(0x201, c);
  }
  static hal::Frame sync() {
    hal::Frame f;
    f.id = protocol::kCobSync;
    return f;
  }
  // One period of a master that counts: SYNC, then its command 0.3 ms later.
  std::vector<hal::Frame> period(std::int16_t permille,
                                 std::uint16_t controlword = cw::kEnableOperationCmd) {
    now += kMs;
    board.on_frame(sync(), now);
    alive = static_cast<std::uint8_t>((alive + 1) & 0x0F);
    board.on_frame(command(permille, controlword, alive), now + 3 * kMs / 10);
    return bus.take();
  }
  // Event-driven, the counter checked with steps of up to 2, the window 0.5 ms.
  void start_and_enable() {
    board.boot(now);
    write(od::kRpdo1Communication, 2, od::kTransmissionEventDriven, 1);
    write(od::kAliveStep, 0, 2, 1);
    write(od::kSyncWindow, 0, 500, 4);
    board.on_frame(protocol::nmt_command_frame(protocol::NmtCommand::kStart, kNode), now);
    for (auto c : {cw::kShutdownCmd, cw::kSwitchOnCmd, cw::kEnableOperationCmd}) {
      period(0, c);
    }
    bus.take();
    ASSERT_EQ(board.power_state(), protocol::PowerState::kOperationEnabled);
  }
  static std::vector<std::uint16_t> emcy_codes(const std::vector<hal::Frame>& fs) {
    std::vector<std::uint16_t> codes;
    for (const auto& f : fs) {
      if (f.id == 0x080U + kNode) {
        codes.push_back(static_cast<std::uint16_t>(protocol::get_le(f.data, 0, 2)));
      }
    }
    return codes;
  }
};

TEST_F(Integrity, ACountingMasterCommandsTorque) {
  start_and_enable();
  period(500);
  EXPECT_FLOAT_EQ(joint.torque, 0.15F);
  EXPECT_EQ(board.counters().stale_commands, 0U);
}

// A stuck master repeating its last frame: not applied, and the watchdog trips after 0x2120
// (3) periods with its EMCY, the viscous brake acting then.
TEST_F(Integrity, ARepeatedFrameTripsTheWatchdog) {
  start_and_enable();
  period(500);
  const hal::Frame stuck = command(500, cw::kEnableOperationCmd, alive);
  std::vector<std::uint16_t> codes;
  int periods = 0;
  while (board.power_state() != protocol::PowerState::kFault && periods < 10) {
    now += kMs;
    board.on_frame(sync(), now);
    board.on_frame(stuck, now + 3 * kMs / 10);
    for (auto c : emcy_codes(bus.take())) {
      codes.push_back(c);
    }
    ++periods;
  }
  EXPECT_EQ(periods, 4);  // (0x2120 + 1) SYNCs without a fresh command
  EXPECT_EQ(codes, std::vector<std::uint16_t>{protocol::emcy_code::kRpdoTimeout});
  EXPECT_GE(board.counters().stale_commands, 3U);
}

TEST_F(Integrity, ASkipBeyondTheStepIsNotAppliedThenTheCountResumes) {
  start_and_enable();
  period(500);
  alive = static_cast<std::uint8_t>((alive + 4) & 0x0F);  // three commands lost: a step of 4
  period(100);
  EXPECT_FLOAT_EQ(joint.torque, 0.15F);  // the previous target held
  EXPECT_EQ(board.counters().stale_commands, 1U);
  alive = static_cast<std::uint8_t>((alive + 1) & 0x0F);  // one lost: a step of 2, accepted
  period(200);
  EXPECT_FLOAT_EQ(joint.torque, 0.06F);
  EXPECT_EQ(board.power_state(), protocol::PowerState::kOperationEnabled);
}

TEST_F(Integrity, ACommandPastTheWindowIsNotApplied) {
  start_and_enable();
  period(500);
  now += kMs;
  board.on_frame(sync(), now);
  alive = static_cast<std::uint8_t>((alive + 1) & 0x0F);
  board.on_frame(command(100, cw::kEnableOperationCmd, alive), now + 6 * kMs / 10);  // > 0.5 ms
  EXPECT_FLOAT_EQ(joint.torque, 0.15F);
  EXPECT_EQ(board.counters().stale_commands, 1U);
  period(100);
  EXPECT_FLOAT_EQ(joint.torque, 0.03F);
}

TEST_F(Integrity, WithoutTheCheckAStandardMastersRepeatsAreCommands) {
  board.boot(now);
  board.on_frame(protocol::nmt_command_frame(protocol::NmtCommand::kStart, kNode), now);
  for (auto c : {cw::kShutdownCmd, cw::kSwitchOnCmd, cw::kEnableOperationCmd}) {
    now += kMs;
    board.on_frame(command(0, c, 0), now);
    board.on_frame(sync(), now);
  }
  for (int k = 0; k < 10; ++k) {  // the same frame, counter 0, every period
    now += kMs;
    board.on_frame(command(500, cw::kEnableOperationCmd, 0), now);
    board.on_frame(sync(), now);
  }
  EXPECT_EQ(board.power_state(), protocol::PowerState::kOperationEnabled);
  EXPECT_FLOAT_EQ(joint.torque, 0.15F);
}

// A synchronous board (the default 0x1400:02 = 1) that keeps receiving fresh commands but
// no SYNC faults after (0x2120 + 1) cycle periods with EMCY 0x8100 and removes its torque.
TEST_F(Integrity, CommandsWithoutSyncOnASynchronousBoardFault) {
  board.boot(now);
  write(od::kAliveStep, 0, 1, 1);
  board.on_frame(protocol::nmt_command_frame(protocol::NmtCommand::kStart, kNode), now);
  for (auto c : {cw::kShutdownCmd, cw::kSwitchOnCmd, cw::kEnableOperationCmd}) {
    period(0, c);
  }
  period(500);
  period(500);  // synchronous: the target received in a period acts at the next SYNC
  ASSERT_FLOAT_EQ(joint.torque, 0.15F);
  bus.take();
  const TimeNs lost = now;
  TimeNs faulted = -1;
  std::vector<std::uint16_t> codes;
  for (TimeNs t = lost + kMs; t <= lost + 10 * kMs; t += kMs) {
    alive = static_cast<std::uint8_t>((alive + 1) & 0x0F);
    board.on_frame(command(500, cw::kEnableOperationCmd, alive), t);
    board.on_tick(t);
    for (auto c : emcy_codes(bus.take())) {
      codes.push_back(c);
    }
    if (faulted < 0 && board.power_state() == protocol::PowerState::kFault) {
      faulted = t;
    }
  }
  EXPECT_EQ(codes, std::vector<std::uint16_t>{protocol::emcy_code::kSyncLost});
  // The first tick past (0x2120 + 1) x 0x1006 = 4 ms without SYNC.
  EXPECT_GT(faulted - lost, 4 * kMs);
  EXPECT_LE(faulted - lost, 5 * kMs);
  EXPECT_FLOAT_EQ(joint.torque, 0.0F);
}

TEST_F(Integrity, TheFeedbackCountsInStatuswordBits14And15) {
  start_and_enable();
  std::vector<std::uint16_t> sw;
  for (int k = 0; k < 5; ++k) {
    for (const auto& f : period(0)) {
      if (const auto fb = protocol::decode_feedback(f, kNode)) {
        sw.push_back(fb->statusword);
      }
    }
  }
  ASSERT_EQ(sw.size(), 5U);
  for (std::size_t k = 1; k < sw.size(); ++k) {
    EXPECT_EQ(feedback_alive_step(sw[k - 1], sw[k]), 1U);
    EXPECT_EQ(protocol::decode_state(sw[k]), protocol::PowerState::kOperationEnabled);
  }
  ArmJoints<1> joints({15000.0});
  protocol::JointFeedback fb{0, 0, sw[0]};
  joints.on_feedback(0, fb, 1);
  EXPECT_TRUE(joints.repeats(0, fb));  // the same counter again: a replay or a stuck board
  fb.statusword = sw[1];
  EXPECT_FALSE(joints.repeats(0, fb));
}

// On a synchronous board a target acts at the next SYNC: a stale command must store nothing
// that a SYNC would then apply.
TEST_F(Integrity, AStaleCommandIsNotAppliedAtTheNextSyncEither) {
  board.boot(now);
  write(od::kAliveStep, 0, 1, 1);
  board.on_frame(protocol::nmt_command_frame(protocol::NmtCommand::kStart, kNode), now);
  for (auto c : {cw::kShutdownCmd, cw::kSwitchOnCmd, cw::kEnableOperationCmd}) {
    period(0, c);
  }
  period(500);
  period(500);
  ASSERT_FLOAT_EQ(joint.torque, 0.15F);
  const hal::Frame repeated = command(-900, cw::kEnableOperationCmd, alive);  // no step
  now += kMs;
  board.on_frame(sync(), now);
  board.on_frame(repeated, now + 3 * kMs / 10);
  now += kMs;
  board.on_frame(sync(), now);
  EXPECT_FLOAT_EQ(joint.torque, 0.15F);
  EXPECT_EQ(board.dictionary().get(od::kTargetTorque), 500);
  EXPECT_EQ(board.counters().stale_commands, 1U);
}

TEST(CommandFreshness, CountsModulo16WithinTheStep) {
  CommandFreshness f;
  const auto cw_of = [](unsigned c) { return static_cast<std::uint16_t>(0x000F | (c << 12U)); };
  EXPECT_EQ(f.judge(cw_of(14), 2, false), CommandVerdict::kFresh);  // the first sets it
  EXPECT_EQ(f.judge(cw_of(15), 2, false), CommandVerdict::kFresh);
  EXPECT_EQ(f.judge(cw_of(1), 2, false), CommandVerdict::kFresh);  // wraps: a step of 2
  EXPECT_EQ(f.judge(cw_of(1), 2, false), CommandVerdict::kRepeated);
  EXPECT_EQ(f.judge(cw_of(4), 2, false), CommandVerdict::kSkipped);
  EXPECT_EQ(f.judge(cw_of(5), 2, true), CommandVerdict::kLate);
  EXPECT_EQ(f.judge(cw_of(6), 2, false), CommandVerdict::kFresh);
  EXPECT_EQ(f.judge(cw_of(6), 0, false), CommandVerdict::kFresh);  // 0x2127 = 0: no check
  f.restart();
  EXPECT_EQ(f.judge(cw_of(6), 2, false), CommandVerdict::kFresh);
}

}  // namespace joint_board_integrity_test
}  // namespace antsm::node
