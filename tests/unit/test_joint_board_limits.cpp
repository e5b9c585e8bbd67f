// The joint board's limits against its hardware rating (joint_rating.hpp,
// joint_board_limits.hpp): what an SDO client may write, the target range that follows
// 0x6072, commands that cannot be applied, and the output stage's refresh.
#include "firmware/node/joint_board.hpp"
#include "tests/support/fake_board_io.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <vector>

namespace antsm::node {
namespace joint_board_limits_test {

using test::FakeBus;
using test::FakeJoint;
namespace abort_code = protocol::sdo_abort;

constexpr std::uint8_t kNode = 0x11;
constexpr TimeNs kMs = 1'000'000;

// A joint whose output stage counts its refreshes.
struct CountingJoint : FakeJoint {
  int refreshes = 0;
  void apply_torque(float t) {
    torque = t;
    ++refreshes;
  }
};

class LimitsTest : public ::testing::Test {
 protected:
  // Phantom Omni joint 1 (0.30 N m rated) on hardware with a 0.90 N m peak.
  static JointBoardDefaults defaults() {
    JointBoardDefaults d;
    d.rating.peak_torque_mnm = 900;
    return d;
  }
  FakeBus bus;
  CountingJoint joint;
  JointBoard<FakeBus, CountingJoint> board{bus, joint, kNode, defaults()};
  TimeNs now = 0;

  // An expedited SDO download; the abort code, or 0 when it was accepted.
  std::uint32_t write(std::uint16_t index, std::uint8_t sub, std::int64_t v, std::size_t bytes) {
    bus.take();
    board.on_frame(protocol::SdoServer::download_request(kNode, index, sub,
                                                         static_cast<std::uint32_t>(v), bytes),
                   now);
    const auto out = bus.take();
    EXPECT_EQ(out.size(), 1U);
    if (out.empty() || out[0].data[0] == 0x60) {
      return 0;
    }
    return static_cast<std::uint32_t>(protocol::get_le(out[0].data, 4, 4));
  }
  hal::Frame command(std::int16_t torque_permille, std::uint16_t cw) const {
    protocol::TorqueCommand c;
    c.torque_permille = {torque_permille, 0, 0};
    c.controlword = cw;
    return protocol::command_frame(0x201, c);
  }
  std::vector<hal::Frame> period(std::int16_t torque_permille,
                                 std::uint16_t cw = protocol::controlword::kEnableOperationCmd) {
    now += kMs;
    board.on_frame(command(torque_permille, cw), now);
    board.on_frame(sync(), now);
    return bus.take();
  }
  static hal::Frame sync() {
    hal::Frame f;
    f.id = protocol::kCobSync;
    return f;
  }
  void start() {
    board.boot(now);
    board.on_frame(protocol::nmt_command_frame(protocol::NmtCommand::kStart, kNode), now);
    bus.take();
  }
  void enable() {
    for (auto cw : {protocol::controlword::kShutdownCmd, protocol::controlword::kSwitchOnCmd,
                    protocol::controlword::kEnableOperationCmd}) {
      period(0, cw);
    }
    bus.take();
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

TEST_F(LimitsTest, TorqueLimitNeverAboveThePeak) {
  start();
  // The case: 100 N m "rated" on a 0.3 N m joint.
  EXPECT_EQ(write(od::kRatedTorque, 0, 100'000, 4), abort_code::kValueTooHigh);
  EXPECT_EQ(write(od::kMaxTorque, 0, 3001, 2), abort_code::kValueTooHigh);  // the table's range
  EXPECT_EQ(write(od::kMaxTorque, 0, 3000, 2), 0U);  // 3000 per mille of 0.30 = 0.90 N m
  EXPECT_EQ(write(od::kRatedTorque, 0, 301, 4), abort_code::kValueTooHigh);  // 0.903 N m
  EXPECT_EQ(write(od::kMaxTorque, 0, 1500, 2), 0U);
  EXPECT_EQ(write(od::kRatedTorque, 0, 600, 4), 0U);  // 1500 per mille of 0.60: the peak
  EXPECT_EQ(write(od::kRatedTorque, 0, 601, 4), abort_code::kValueTooHigh);
  EXPECT_EQ(write(od::kMaxTorque, 0, 1501, 2), abort_code::kValueTooHigh);
  EXPECT_EQ(board.dictionary().get(od::kRatedTorque), 600);
  EXPECT_EQ(board.dictionary().get(od::kMaxTorque), 1500);
}

TEST_F(LimitsTest, TargetRangeFollowsEveryAcceptedMaxTorque) {
  start();
  ASSERT_EQ(write(od::kMaxTorque, 0, 3000, 2), 0U);
  enable();
  period(2500);  // beyond the set-up's 1000 per mille, within the new 0x6072
  EXPECT_FLOAT_EQ(joint.torque, 0.75F);
  EXPECT_EQ(board.counters().rejected_commands, 0U);
  EXPECT_EQ(board.dictionary().get(od::kTargetTorque), 2500);

  period(0, protocol::controlword::kSwitchOnCmd);  // disable operation to write 0x6072
  ASSERT_EQ(write(od::kMaxTorque, 0, 400, 2), 0U);
  enable();
  period(300);
  EXPECT_FLOAT_EQ(joint.torque, 0.09F);
  period(500);  // beyond 0x6072 now: refused, counted, the previous target held
  EXPECT_FLOAT_EQ(joint.torque, 0.09F);
  EXPECT_EQ(board.counters().rejected_commands, 1U);
  EXPECT_EQ(board.dictionary().get(od::kRejectedCommands), 1);
  EXPECT_EQ(board.dictionary().get(od::kTargetTorque), 300);
}

TEST_F(LimitsTest, NmtResetNodeRestoresTheTargetRange) {
  start();
  ASSERT_EQ(write(od::kMaxTorque, 0, 3000, 2), 0U);
  board.on_frame(protocol::nmt_command_frame(protocol::NmtCommand::kResetNode, kNode), now);
  board.on_frame(protocol::nmt_command_frame(protocol::NmtCommand::kStart, kNode), now);
  enable();
  period(1000);
  EXPECT_FLOAT_EQ(joint.torque, 0.30F);
  period(1001);
  EXPECT_EQ(board.counters().rejected_commands, 1U);
  EXPECT_FLOAT_EQ(joint.torque, 0.30F);
}

TEST_F(LimitsTest, RejectedCommandsInARowFaultTheDrive) {
  start();
  enable();
  period(200);
  period(1200);
  period(1200);
  period(200);  // two in a row, then a valid one: the row starts again
  EXPECT_EQ(board.power_state(), protocol::PowerState::kOperationEnabled);
  std::vector<std::uint16_t> codes;
  for (int k = 0; k < 3; ++k) {
    for (auto c : emcy_codes(period(1200))) {
      codes.push_back(c);
    }
  }
  EXPECT_EQ(board.power_state(), protocol::PowerState::kFault);
  EXPECT_EQ(codes, std::vector<std::uint16_t>{protocol::emcy_code::kCommandRejected});
  EXPECT_EQ(board.counters().command_faults, 1U);
  EXPECT_EQ(board.counters().rejected_commands, 5U);
  EXPECT_EQ(board.dictionary().get(od::kRejectedCommands), 5);
  // The watchdog's reaction 0x2121 (viscous brake, here on a joint at rest): no drive torque.
  EXPECT_FLOAT_EQ(joint.torque, 0.0F);
}

TEST_F(LimitsTest, ShortCommandsFaultWithThePdoLengthCode) {
  start();
  ASSERT_EQ(write(od::kRejectLimit, 0, 1, 1), 0U);  // the first one faults
  EXPECT_EQ(write(od::kRejectLimit, 0, 0, 1), abort_code::kValueTooLow);
  enable();
  period(200);
  hal::Frame shorter = command(200, protocol::controlword::kEnableOperationCmd);
  shorter.dlc = 6;
  now += kMs;
  board.on_frame(shorter, now);
  EXPECT_EQ(emcy_codes(bus.take()),
            std::vector<std::uint16_t>{protocol::emcy_code::kPdoLengthError});
  EXPECT_EQ(board.power_state(), protocol::PowerState::kFault);
}

// Torque flows or not, a master whose commands cannot be applied is faulty; once in fault
// the board does not send an EMCY for every further one.
TEST_F(LimitsTest, RejectedCommandsFaultADisabledDriveTooButOnce) {
  start();
  std::vector<std::uint16_t> codes;
  for (int k = 0; k < 6; ++k) {
    for (auto c : emcy_codes(period(1200, protocol::controlword::kShutdownCmd))) {
      codes.push_back(c);
    }
  }
  EXPECT_EQ(board.counters().rejected_commands, 6U);
  EXPECT_EQ(board.power_state(), protocol::PowerState::kFault);
  EXPECT_EQ(board.counters().command_faults, 1U);
  EXPECT_EQ(codes, std::vector<std::uint16_t>{protocol::emcy_code::kCommandRejected});
}

// 15000 increments per revolution: the default travel +-2.7 rad is +-6445.8 increments.
TEST_F(LimitsTest, SoftwareLimitsStayWithinTheTravelAndInOrder) {
  start();
  EXPECT_EQ(write(od::kSoftwareLimits, 2, 6446, 4), 0U);
  EXPECT_EQ(write(od::kSoftwareLimits, 2, 6447, 4), abort_code::kValueTooHigh);
  EXPECT_EQ(write(od::kSoftwareLimits, 1, -6447, 4), abort_code::kValueTooLow);
  EXPECT_EQ(write(od::kSoftwareLimits, 1, -6446, 4), 0U);
  EXPECT_EQ(write(od::kSoftwareLimits, 1, 6447, 4), abort_code::kValueTooHigh);
  EXPECT_EQ(write(od::kSoftwareLimits, 1, 6000, 4), 0U);  // min = 6000 < max = 6446
  EXPECT_EQ(write(od::kSoftwareLimits, 2, 5999, 4), abort_code::kIncompatible);
  EXPECT_EQ(write(od::kSoftwareLimits, 1, 6446, 4), 0U);  // a window of one position
  EXPECT_EQ(board.dictionary().get(od::kSoftwareLimits, 1), 6446);
  EXPECT_EQ(board.dictionary().get(od::kSoftwareLimits, 2), 6446);
}

TEST_F(LimitsTest, EncoderResolutionMayNotMoveTheLimitsOutsideTheTravel) {
  start();
  // +-6000 increments: 2.51 rad at 15000 per revolution, 3.77 rad at 10000.
  EXPECT_EQ(write(od::kEncoderResolution, 1, 10000, 4), abort_code::kIncompatible);
  EXPECT_EQ(write(od::kEncoderResolution, 2, 2, 4), abort_code::kIncompatible);
  EXPECT_EQ(write(od::kEncoderResolution, 1, 30000, 4), 0U);
  EXPECT_EQ(write(od::kEncoderResolution, 2, 2, 4), 0U);  // 30000 per 2 revolutions: the same
  EXPECT_EQ(board.dictionary().get(od::kEncoderResolution, 1), 30000);
}

TEST(JointBoardRating, SetUpBeyondItsRatingFailsTheSelfTest) {
  FakeBus bus;
  FakeJoint joint;
  JointBoardDefaults over;
  over.rated_torque_mnm = 600;  // 1000 per mille of 0.6 N m on a 0.3 N m rating
  JointBoard<FakeBus, FakeJoint> a{bus, joint, kNode, over};
  a.boot(0);
  EXPECT_EQ(a.power_state(), protocol::PowerState::kNotReadyToSwitchOn);

  JointBoardDefaults outside;
  outside.position_max = 7000;  // 2.93 rad on a +-2.7 rad travel
  JointBoard<FakeBus, FakeJoint> b{bus, joint, kNode, outside};
  b.boot(0);
  EXPECT_EQ(b.power_state(), protocol::PowerState::kNotReadyToSwitchOn);

  JointBoardDefaults unlimited;
  unlimited.position_min = std::numeric_limits<std::int32_t>::min();
  unlimited.position_max = std::numeric_limits<std::int32_t>::max();
  unlimited.rating.travel_min_rad = -std::numeric_limits<float>::infinity();
  unlimited.rating.travel_max_rad = std::numeric_limits<float>::infinity();
  JointBoard<FakeBus, FakeJoint> c{bus, joint, kNode, unlimited};
  c.boot(0);
  EXPECT_EQ(c.power_state(), protocol::PowerState::kSwitchOnDisabled);

  JointBoardDefaults nan_travel;
  nan_travel.rating.travel_max_rad = std::numeric_limits<float>::quiet_NaN();
  JointBoard<FakeBus, FakeJoint> e{bus, joint, kNode, nan_travel};
  e.boot(0);
  EXPECT_EQ(e.power_state(), protocol::PowerState::kNotReadyToSwitchOn);
}

// The output stage has its own timeout (a drive that stops refreshing it delivers no
// torque): a live board refreshes it from its fast loop and its tick, not only at SYNC.
TEST_F(LimitsTest, FastLoopAndTickRefreshTheOutputStage) {
  start();
  enable();
  period(500);
  const int before = joint.refreshes;
  joint.torque = 0.0F;  // as if the output stage had timed out
  board.on_sample(now + kMs / 10);
  EXPECT_FLOAT_EQ(joint.torque, 0.15F);
  board.on_tick(now + kMs / 5);
  EXPECT_EQ(joint.refreshes, before + 2);
  EXPECT_FLOAT_EQ(joint.torque, 0.15F);
}

}  // namespace joint_board_limits_test
}  // namespace antsm::node
