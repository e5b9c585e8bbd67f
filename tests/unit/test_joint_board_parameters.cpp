// The joint board's cached parameters (joint_board_parameters.hpp): for each one, an SDO
// download changes what the board does at the next use, as when the board read the
// dictionary at every use. SDO writes are refused while torque is enabled, so each test
// writes before enabling (or in the watchdog's fault) and then looks at the next use.
#include "firmware/node/joint_board.hpp"
#include "tests/support/fake_board_io.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

namespace antsm::node {
namespace test_joint_board_parameters_local {

namespace cw = protocol::controlword;

using test::FakeBus;
using test::FakeJoint;

constexpr std::uint8_t kNode = 0x11;
constexpr TimeNs kMs = 1'000'000;
constexpr std::uint32_t kCommandCob = 0x201;  // the default 0x1400:1

class JointBoardParametersTest : public ::testing::Test {
 protected:
  FakeBus bus;
  FakeJoint joint;
  JointBoard<FakeBus, FakeJoint> board{bus, joint, kNode};
  TimeNs now = 0;
  std::uint32_t command_cob = kCommandCob;

  void SetUp() override {
    board.boot(now);
    board.on_frame(protocol::nmt_command_frame(protocol::NmtCommand::kStart, kNode), now);
    bus.take();
  }
  // An expedited SDO download the board must acknowledge.
  void write(std::uint16_t index, std::uint8_t sub, std::uint32_t raw, std::size_t bytes) {
    board.on_frame(protocol::SdoServer::download_request(kNode, index, sub, raw, bytes), now);
    const auto out = bus.take();
    ASSERT_EQ(out.size(), 1U);
    ASSERT_EQ(out[0].data[0], 0x60) << "download of 0x" << std::hex << index << ":" << +sub;
  }
  hal::Frame command(std::int16_t permille, std::uint16_t controlword) const {
    protocol::TorqueCommand c;
    c.torque_permille = {permille, 0, 0};
    c.controlword = controlword;
    return protocol::command_frame(command_cob, c);
  }
  void sync() {
    hal::Frame f;
    f.id = protocol::kCobSync;
    board.on_frame(f, now);
  }
  std::vector<hal::Frame> period(std::int16_t permille, std::uint16_t controlword) {
    now += kMs;
    board.on_frame(command(permille, controlword), now);
    sync();
    return bus.take();
  }
  void enable() {
    for (auto c : {cw::kShutdownCmd, cw::kSwitchOnCmd, cw::kEnableOperationCmd}) {
      period(0, c);
    }
    ASSERT_EQ(board.power_state(), protocol::PowerState::kOperationEnabled);
  }
  // Commands stop while the joint turns 15 counts per SYNC (6.28 rad/s at 15000 counts per
  // revolution): the watchdog (0x2120 = 3) faults within these four SYNCs and brakes.
  void fault_while_moving(std::int32_t counts_per_sync = 15) {
    period(0, cw::kEnableOperationCmd);
    for (int k = 0; k < 4; ++k) {
      joint.counts += counts_per_sync;
      now += kMs;
      sync();
    }
    bus.take();
    ASSERT_EQ(board.power_state(), protocol::PowerState::kFault);
  }
  static std::int16_t feedback_velocity(const std::vector<hal::Frame>& out) {
    for (const auto& f : out) {
      if (const auto d = protocol::decode_feedback(f, kNode)) {
        return d->velocity_mrad_s;
      }
    }
    ADD_FAILURE() << "no feedback";
    return 0;
  }
  static const hal::Frame* find(const std::vector<hal::Frame>& out, std::uint32_t id) {
    for (const auto& f : out) {
      if (f.id == id) {
        return &f;
      }
    }
    return nullptr;
  }
  // The result points into `out`: a temporary would be gone before it is read.
  static const hal::Frame* find(std::vector<hal::Frame>&& out, std::uint32_t id) = delete;
};

TEST_F(JointBoardParametersTest, RatedTorqueScalesTargetAndActualTorque) {
  // 0x6076: 0.6 N m instead of 0.3, with 0x6072 halved first: the torque limit stays within
  // the joint's 0.3 N m rating (joint_board_limits.hpp).
  write(od::kMaxTorque, 0, 500, 2);
  write(od::kRatedTorque, 0, 600, 4);
  enable();
  period(500, cw::kEnableOperationCmd);
  EXPECT_FLOAT_EQ(joint.torque, 0.30F);
  EXPECT_EQ(board.dictionary().get(od::kTorqueActual), 500);  // per mille of the new rating
}

TEST_F(JointBoardParametersTest, MaxTorqueRejectsCommandsAndCapsTheBrake) {
  write(od::kMaxTorque, 0, 200, 2);  // 0x6072: 20 %
  enable();
  period(300, cw::kEnableOperationCmd);
  EXPECT_EQ(board.counters().rejected_commands, 1U);
  EXPECT_FLOAT_EQ(joint.torque, 0.0F);
  period(200, cw::kEnableOperationCmd);
  EXPECT_FLOAT_EQ(joint.torque, 0.06F);
  fault_while_moving(300);                   // 126 rad/s: the brake would want 2.5 N m
  EXPECT_NEAR(joint.torque, -0.06F, 1e-6F);  // min(0x2123 = 300, 0x6072 = 200) of 0.3 N m
}

TEST_F(JointBoardParametersTest, EncoderResolutionScalesTheVelocity) {
  write(od::kEncoderResolution, 1, 30000, 4);  // 0x608F:1
  enable();
  joint.counts = 0;
  period(0, cw::kEnableOperationCmd);
  joint.counts = 15;
  // 15 counts in 1 ms at 30000 counts per revolution: 3.14 rad/s (6.28 at the default).
  EXPECT_EQ(feedback_velocity(period(0, cw::kEnableOperationCmd)), 3142);
}

TEST_F(JointBoardParametersTest, SoftwareLimitsMoveTheGuard) {
  write(od::kSoftwareLimits, 2, 1000, 4);                               // 0x607D:2
  write(od::kSoftwareLimits, 1, static_cast<std::uint32_t>(-1000), 4);  // 0x607D:1
  enable();
  joint.counts = 1100;  // inside the default +-6000, outside the new limit
  auto out = period(500, cw::kEnableOperationCmd);
  EXPECT_FLOAT_EQ(joint.torque, 0.0F);
  ASSERT_NE(find(out, protocol::kCobEmcy + kNode), nullptr);
  joint.counts = -1100;
  period(-500, cw::kEnableOperationCmd);
  EXPECT_FLOAT_EQ(joint.torque, 0.0F);
  period(500, cw::kEnableOperationCmd);  // back inwards: allowed
  EXPECT_FLOAT_EQ(joint.torque, 0.15F);
}

TEST_F(JointBoardParametersTest, WatchdogPeriodsShortenBothWatchdogs) {
  write(od::kWatchdogPeriods, 0, 1, 1);  // 0x2120: one SYNC period per command
  enable();
  period(500, cw::kEnableOperationCmd);
  EXPECT_EQ(board.power_state(), protocol::PowerState::kOperationEnabled);
  now += kMs;
  sync();  // the first SYNC without a command (the default faults at the third)
  EXPECT_EQ(board.power_state(), protocol::PowerState::kFault);

  period(0, cw::kFaultResetCmd);
  enable();
  period(500, cw::kEnableOperationCmd);
  board.on_tick(now + 2 * kMs);  // (0x2120 + 1) cycle periods: not yet beyond
  EXPECT_EQ(board.power_state(), protocol::PowerState::kOperationEnabled);
  board.on_tick(now + 2 * kMs + 1);  // the default would wait until 4 ms
  EXPECT_EQ(board.power_state(), protocol::PowerState::kFault);
}

TEST_F(JointBoardParametersTest, WatchdogReactionTorqueOffBySdo) {
  write(od::kWatchdogReaction, 0, 0, 1);  // 0x2121: torque off instead of the brake
  enable();
  fault_while_moving();
  EXPECT_EQ(joint.torque, 0.0F);
}

TEST_F(JointBoardParametersTest, BrakeDampingSetsTheBrakeTorque) {
  write(od::kBrakeDamping, 0, 10, 2);  // 0x2122: 0.01 N m s / rad
  enable();
  fault_while_moving();
  // -0.01 x 6.28 rad/s, under the cap of 0.09 N m (the default 0.02 would reach the cap).
  EXPECT_NEAR(joint.torque, -0.0628F, 1e-4F);
}

TEST_F(JointBoardParametersTest, BrakeCapLimitsTheBrakeTorque) {
  write(od::kBrakeTorqueCap, 0, 100, 2);  // 0x2123: 10 % of 0.3 N m
  enable();
  fault_while_moving();
  EXPECT_NEAR(joint.torque, -0.03F, 1e-6F);
}

// As the 0x6072 case in test_joint_board.cpp: a lowered limit caps the brake without a SYNC.
TEST_F(JointBoardParametersTest, LoweringTheCapOrTheRatingCapsTheBrakeAtOnce) {
  enable();
  fault_while_moving(300);
  ASSERT_NEAR(joint.torque, -0.09F, 1e-6F);
  write(od::kBrakeTorqueCap, 0, 200, 2);
  EXPECT_NEAR(joint.torque, -0.06F, 1e-6F);
  write(od::kRatedTorque, 0, 150, 4);
  EXPECT_NEAR(joint.torque, -0.03F, 1e-6F);  // 200 per mille of 0.15 N m
}

TEST_F(JointBoardParametersTest, VelocityFilterActsAtTheNextSample) {
  joint.counts = 0;
  board.on_sample(0);
  joint.counts = 15;
  board.on_sample(kMs / 10);  // 15 counts in 0.1 ms: 62.83 rad/s, unfiltered
  ASSERT_NEAR(board.velocity_rad_s(), 62.83F, 0.01F);
  write(od::kVelocityFilter, 0, 900, 2);  // 0x2111: 0.9 ms
  board.on_sample(2 * kMs / 10);          // standing still: one tenth of the way to 0
  EXPECT_NEAR(board.velocity_rad_s(), 56.55F, 0.01F);
}

TEST_F(JointBoardParametersTest, CommandSlotPicksTheTorqueAndTagsTheEmcy) {
  // 0x2124 rewrites the RPDO mapping: only while the RPDO is disabled (CiA 301's rule).
  write(od::kRpdo1Communication, 1, 0x80000201, 4);
  write(od::kCommandSlot, 0, 1, 1);  // 0x2124: the second torque of the command PDO
  write(od::kRpdo1Communication, 1, 0x201, 4);
  enable();
  protocol::TorqueCommand c;
  c.torque_permille = {100, 400, 0};
  c.controlword = cw::kEnableOperationCmd;
  now += kMs;
  board.on_frame(protocol::command_frame(command_cob, c), now);
  sync();
  EXPECT_FLOAT_EQ(joint.torque, 0.12F);
  joint.counts = 7000;  // beyond 0x607D:2: the guard's EMCY carries the slot
  now += kMs;
  sync();
  const std::vector<hal::Frame> sent = bus.take();
  const hal::Frame* emcy = find(sent, protocol::kCobEmcy + kNode);
  ASSERT_NE(emcy, nullptr);
  EXPECT_EQ(protocol::decode_emcy(*emcy)->vendor[0], 1);
}

TEST_F(JointBoardParametersTest, RpdoCobIdSelectsTheCommandPdo) {
  // CiA 301: a valid PDO's identifier does not move; disable it (bit 31), then move it.
  board.on_frame(protocol::SdoServer::download_request(kNode, od::kRpdo1Communication, 1, 0x202, 4),
                 now);
  const auto refused = bus.take();
  ASSERT_EQ(refused.size(), 1U);
  EXPECT_EQ(protocol::get_le(refused[0].data, 4, 4), protocol::sdo_abort::kValueRange);
  write(od::kRpdo1Communication, 1, 0x80000202, 4);
  write(od::kRpdo1Communication, 1, 0x202, 4);  // 0x1400:1
  period(0, cw::kShutdownCmd);                  // on the old COB-ID: not a command any more
  EXPECT_EQ(board.counters().commands, 0U);
  command_cob = 0x202;
  enable();
  period(500, cw::kEnableOperationCmd);
  EXPECT_FLOAT_EQ(joint.torque, 0.15F);
}

TEST_F(JointBoardParametersTest, TransmissionTypeDecidesWhenATargetActs) {
  write(od::kRpdo1Communication, 2, 255, 1);  // 0x1400:2: event-driven
  enable();
  now += kMs;
  board.on_frame(command(-400, cw::kEnableOperationCmd), now);
  EXPECT_FLOAT_EQ(joint.torque, -0.12F);    // on reception
  period(0, cw::kSwitchOnCmd);              // disable operation: SDO writes allowed again
  write(od::kRpdo1Communication, 2, 1, 1);  // synchronous
  enable();
  board.on_frame(command(300, cw::kEnableOperationCmd), now);
  EXPECT_FLOAT_EQ(joint.torque, 0.0F);  // waits for the SYNC
  sync();
  EXPECT_FLOAT_EQ(joint.torque, 0.09F);
}

TEST_F(JointBoardParametersTest, CyclePeriodScalesTheVelocityAndTheTimeWatchdog) {
  write(od::kCyclePeriod, 0, 2000, 4);  // 0x1006: 2 ms
  enable();
  joint.counts = 0;
  period(0, cw::kEnableOperationCmd);
  joint.counts = 15;
  // No fast loop: the difference over one cycle period, 15 counts in 2 ms = 3.14 rad/s.
  EXPECT_EQ(feedback_velocity(period(500, cw::kEnableOperationCmd)), 3142);
  // The new cycle keeps the event timer's 4 ms: 0x2120 becomes 1, (1 + 1) x 2 ms.
  EXPECT_EQ(board.dictionary().get(entry::kWatchdogPeriods), 1);
  board.on_tick(now + 4 * kMs);
  EXPECT_EQ(board.power_state(), protocol::PowerState::kOperationEnabled);
  board.on_tick(now + 4 * kMs + 1);
  EXPECT_EQ(board.power_state(), protocol::PowerState::kFault);
}

TEST_F(JointBoardParametersTest, HeartbeatPeriodActsFromTheNextTick) {
  write(od::kProducerHeartbeat, 0, 20, 2);  // 0x1017: 20 ms
  board.on_tick(100 * kMs);                 // the heartbeat scheduled at boot
  ASSERT_EQ(bus.take().size(), 1U);
  board.on_tick(119 * kMs);
  EXPECT_TRUE(bus.take().empty());
  board.on_tick(120 * kMs);  // 20 ms later, not 100
  EXPECT_EQ(bus.take().size(), 1U);
  write(od::kProducerHeartbeat, 0, 0, 2);  // off
  board.on_tick(140 * kMs);
  EXPECT_TRUE(bus.take().empty());
}

// Not only SDO: any write through the dictionary is seen at the next use.
TEST_F(JointBoardParametersTest, LocalWritesThroughTheDictionaryAreSeenToo) {
  enable();
  period(500, cw::kEnableOperationCmd);
  ASSERT_FLOAT_EQ(joint.torque, 0.15F);
  ASSERT_TRUE(board.dictionary().set(od::kRatedTorque, 0, 600));
  now += kMs;
  sync();
  EXPECT_FLOAT_EQ(joint.torque, 0.30F);
}

// The board's own writes (statusword, actual values, targets) are process data: they leave
// the revision alone, so the periodic paths never re-read the parameters.
TEST_F(JointBoardParametersTest, ProcessDataLeavesTheRevisionAlone) {
  const std::uint32_t before = board.dictionary().revision();
  enable();
  for (int k = 0; k < 10; ++k) {
    joint.counts += 20;
    board.on_sample(now + kMs / 2);
    period(300, cw::kEnableOperationCmd);
    board.on_tick(now);
  }
  EXPECT_EQ(board.dictionary().revision(), before);
  EXPECT_EQ(board.dictionary().get(od::kTargetTorque), 300);  // yet the objects are current
  EXPECT_EQ(board.dictionary().get(od::kPositionActual), joint.counts);
}

// A bad node-ID fails the self-test before the dictionary is built: it stays empty, so
// every parameter reads 0 (no heartbeat) and the drive never leaves not-ready-to-switch-on.
TEST(JointBoardSelfTest, BadNodeIdLeavesTheDictionaryEmpty) {
  FakeBus bus;
  FakeJoint joint;
  JointBoard<FakeBus, FakeJoint> board{bus, joint, 0};
  board.boot(0);
  EXPECT_EQ(board.dictionary().size(), 0U);
  EXPECT_EQ(board.power_state(), protocol::PowerState::kNotReadyToSwitchOn);
  bus.take();
  board.on_tick(500 * kMs);
  EXPECT_TRUE(bus.take().empty());
}

}  // namespace test_joint_board_parameters_local
}  // namespace antsm::node
