// The joint board's CiA 301 / CiA 402 standard objects and the rules between them
// (joint_board_access.hpp): identity texts by segmented upload, the error history 0x1003,
// EMCY 0x0000 on a fault reset, the error behaviour 0x1029, the PDO communication and
// mapping records, the event timer, the SYNC and EMCY COB-IDs, 0x606C and 0x6502.
#include "firmware/node/joint_board.hpp"
#include "tests/support/fake_board_io.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

// A named namespace: the unit tests are compiled in unity batches with other joint-board tests.
namespace antsm::node::standard_objects {
namespace test_joint_board_standard_objects_local {

namespace cw = protocol::controlword;
using protocol::sdo_abort::kCannotMap;
using protocol::sdo_abort::kIncompatible;
using protocol::sdo_abort::kNoData;
using protocol::sdo_abort::kUnsupportedAccess;
using protocol::sdo_abort::kValueRange;
using protocol::sdo_abort::kValueTooLow;
using test::FakeBus;
using test::FakeJoint;

constexpr std::uint8_t kNode = 0x21;
constexpr TimeNs kMs = 1'000'000;

class StandardObjectsTest : public ::testing::Test {
 protected:
  FakeBus bus;
  FakeJoint joint;
  JointBoard<FakeBus, FakeJoint> board{bus, joint, kNode};
  TimeNs now = 0;
  std::uint32_t sync_cob = protocol::kCobSync;

  void SetUp() override {
    board.boot(now);
    nmt(protocol::NmtCommand::kStart);
  }
  void nmt(protocol::NmtCommand c) {
    board.on_frame(protocol::nmt_command_frame(c, kNode), now);
    bus.take();
  }
  // The SDO answer to one request.
  hal::Frame request(const hal::Frame& f) {
    board.on_frame(f, now);
    const auto out = bus.take();
    EXPECT_EQ(out.size(), 1U);
    return out.empty() ? hal::Frame{} : out[0];
  }
  // 0 when acknowledged, else the abort code.
  std::uint32_t write(std::uint16_t index, std::uint8_t sub, std::uint32_t raw, std::size_t bytes) {
    const hal::Frame r =
        request(protocol::SdoServer::download_request(kNode, index, sub, raw, bytes));
    return r.data[0] == 0x60 ? 0U : protocol::get_le(r.data, 4, 4);
  }
  std::uint32_t read(std::uint16_t index, std::uint8_t sub) {
    const hal::Frame r = request(protocol::SdoServer::upload_request(kNode, index, sub));
    return r.data[0] == 0x80 ? 0xDEADBEEF : protocol::get_le(r.data, 4, 4);
  }
  std::uint32_t read_abort(std::uint16_t index, std::uint8_t sub) {
    const hal::Frame r = request(protocol::SdoServer::upload_request(kNode, index, sub));
    return r.data[0] == 0x80 ? protocol::get_le(r.data, 4, 4) : 0U;
  }
  std::string read_text(std::uint16_t index) {
    const hal::Frame init = request(protocol::SdoServer::upload_request(kNode, index, 0));
    EXPECT_EQ(init.data[0], 0x41);
    std::string s;
    bool toggle = false;
    for (int k = 0; k < 8; ++k) {
      hal::Frame seg;
      seg.id = protocol::kCobSdoRx + kNode;
      seg.dlc = 8;
      seg.data[0] = toggle ? 0x70 : 0x60;
      const hal::Frame r = request(seg);
      for (std::size_t j = 0; j < 7U - ((r.data[0] >> 1U) & 0x07U); ++j) {
        s.push_back(static_cast<char>(r.data[1 + j]));
      }
      if ((r.data[0] & 0x01) != 0) {
        break;
      }
      toggle = !toggle;
    }
    return s;
  }
  std::vector<hal::Frame> period(std::int16_t permille, std::uint16_t controlword) {
    now += kMs;
    protocol::TorqueCommand c;
    c.torque_permille = {permille, 0, 0};
    c.controlword = controlword;
    board.on_frame(protocol::command_frame(0x201, c), now);
    return sync();
  }
  std::vector<hal::Frame> sync() {
    hal::Frame f;
    f.id = sync_cob;
    board.on_frame(f, now);
    return bus.take();
  }
  void enable() {
    for (auto c : {cw::kShutdownCmd, cw::kSwitchOnCmd, cw::kEnableOperationCmd}) {
      period(0, c);
    }
    ASSERT_EQ(board.power_state(), protocol::PowerState::kOperationEnabled);
  }
  // Commands stop: the watchdog (0x2120 = 3) faults within four SYNCs.
  std::vector<hal::Frame> starve() {
    std::vector<hal::Frame> all;
    for (int k = 0; k < 4; ++k) {
      now += kMs;
      for (const auto& f : sync()) {
        all.push_back(f);
      }
    }
    return all;
  }
  static std::vector<std::uint16_t> emcy_codes(const std::vector<hal::Frame>& out) {
    std::vector<std::uint16_t> codes;
    for (const auto& f : out) {
      if (const auto e = protocol::decode_emcy(f)) {
        codes.push_back(e->code);
      }
    }
    return codes;
  }
};

TEST_F(StandardObjectsTest, IdentityTextsAndDriveModes) {
  EXPECT_EQ(read_text(od::kDeviceName), "antsm joint board");
  EXPECT_EQ(read_text(od::kSoftwareVersion).size(), std::string(kFirmwareVersion).size());
  EXPECT_EQ(read(od::kSupportedDriveModes, 0) & od::kModeBitCst, od::kModeBitCst);
  EXPECT_EQ(read(od::kEncoderResolution, 0), 2U);
  EXPECT_EQ(read(od::kEncoderResolution, 2), 1U);
  EXPECT_EQ(read(od::kCobIdEmcy, 0), 0x80U + kNode);
  EXPECT_EQ(read(od::kTpdo1Communication, 1) & od::kCobCanIdMask, 0x180U + kNode);
  EXPECT_EQ(read(od::kRpdo1Mapping, 1), od::mapping(od::kTargetTorque, 0, 16));
  EXPECT_EQ(read(od::kTpdo1Mapping, 2), od::mapping(od::kVelocity16, 0, 16));
}

TEST_F(StandardObjectsTest, AnUnfinishedTransferTimesOutButNotWhenStopped) {
  const auto sdo_frames = [&] {
    int n = 0;
    for (const auto& f : bus.take()) {
      n += f.id == protocol::kCobSdoTx + kNode ? 1 : 0;
    }
    return n;
  };
  // Operational: the server aborts the transfer the client left (0x05040000).
  ASSERT_EQ(request(protocol::SdoServer::upload_request(kNode, od::kDeviceName, 0)).data[0], 0x41);
  board.on_tick(now + protocol::SdoServer::kTimeoutNs + kMs);
  EXPECT_EQ(sdo_frames(), 1);
  // Stopped: no SDO at all, so the transfer is dropped without an abort.
  ASSERT_EQ(request(protocol::SdoServer::upload_request(kNode, od::kDeviceName, 0)).data[0], 0x41);
  nmt(protocol::NmtCommand::kStop);
  board.on_tick(now + protocol::SdoServer::kTimeoutNs + kMs);
  EXPECT_EQ(sdo_frames(), 0);
}

TEST_F(StandardObjectsTest, VelocityActualIsInIncrementsPerSecond) {
  joint.counts = 0;
  sync();
  joint.counts = 15;  // 15 counts in 1 ms: 15 000 increments/s, 6.28 rad/s
  now += kMs;
  sync();
  EXPECT_EQ(static_cast<std::int32_t>(read(od::kVelocityActual, 0)), 15000);
  EXPECT_EQ(static_cast<std::int16_t>(read(od::kVelocity16, 0)), 6283);
}

TEST_F(StandardObjectsTest, ErrorHistoryRecordsFaultsAndClearsOnlyWithZero) {
  EXPECT_EQ(read(od::kPreDefinedErrors, 0), 0U);
  EXPECT_EQ(read_abort(od::kPreDefinedErrors, 1), kNoData);
  enable();
  const auto out = starve();
  ASSERT_EQ(board.power_state(), protocol::PowerState::kFault);
  EXPECT_EQ(emcy_codes(out), std::vector<std::uint16_t>{protocol::emcy_code::kRpdoTimeout});
  EXPECT_EQ(read(od::kPreDefinedErrors, 0), 1U);
  EXPECT_EQ(read(od::kPreDefinedErrors, 1), protocol::emcy_code::kRpdoTimeout);  // slot 0
  EXPECT_EQ(write(od::kPreDefinedErrors, 0, 1, 1), kValueRange);
  EXPECT_EQ(write(od::kPreDefinedErrors, 1, 0, 4), protocol::sdo_abort::kReadOnly);
  // The fault reset clears the error register and says so with EMCY 0x0000.
  period(0, cw::kFaultResetCmd);
  EXPECT_EQ(read(od::kErrorRegister, 0), 0U);
  EXPECT_EQ(write(od::kPreDefinedErrors, 0, 0, 1), 0U);
  EXPECT_EQ(read(od::kPreDefinedErrors, 0), 0U);
  EXPECT_EQ(read_abort(od::kPreDefinedErrors, 1), kNoData);
}

TEST_F(StandardObjectsTest, FaultResetSendsErrorResetEmcy) {
  enable();
  starve();
  ASSERT_EQ(board.power_state(), protocol::PowerState::kFault);
  now += kMs;
  protocol::TorqueCommand c;
  c.controlword = cw::kFaultResetCmd;
  board.on_frame(protocol::command_frame(0x201, c), now);
  const auto out = bus.take();
  ASSERT_EQ(emcy_codes(out), std::vector<std::uint16_t>{protocol::emcy_code::kErrorReset});
  EXPECT_EQ(protocol::decode_emcy(out[0])->error_register, 0);
  EXPECT_NE(board.power_state(), protocol::PowerState::kFault);
}

TEST_F(StandardObjectsTest, ControlwordBySdoWalksTheCiA402StateMachine) {
  for (auto c : {cw::kShutdownCmd, cw::kSwitchOnCmd, cw::kEnableOperationCmd}) {
    ASSERT_EQ(write(od::kControlword, 0, c, 2), 0U);
  }
  EXPECT_EQ(board.power_state(), protocol::PowerState::kOperationEnabled);
  EXPECT_EQ(read(od::kStatusword, 0) & 0x6FU, 0x27U);  // operation enabled
  // Enabled: parameters are refused, the controlword is not (a master may disable).
  EXPECT_EQ(write(od::kMaxTorque, 0, 500, 2), protocol::sdo_abort::kDeviceState);
  ASSERT_EQ(write(od::kControlword, 0, cw::kDisableVoltageCmd, 2), 0U);
  EXPECT_EQ(board.power_state(), protocol::PowerState::kSwitchOnDisabled);
  EXPECT_EQ(joint.torque, 0.0F);
}

TEST_F(StandardObjectsTest, EventDrivenCommandsWithoutSyncFaultTheDrive) {
  ASSERT_EQ(write(od::kRpdo1Communication, 2, od::kTransmissionEventDriven, 1), 0U);
  enable();
  period(500, cw::kEnableOperationCmd);
  ASSERT_NE(joint.torque, 0.0F);
  // SYNC stops, commands go on: within (0x2120 + 1) periods the drive faults (EMCY 0x8100)
  // and stays without torque however many commands follow.
  std::vector<std::uint16_t> codes;
  for (int k = 0; k < 50; ++k) {
    now += kMs;
    protocol::TorqueCommand c;
    c.torque_permille = {500, 0, 0};
    c.controlword = cw::kEnableOperationCmd;
    board.on_frame(protocol::command_frame(0x201, c), now);
    board.on_tick(now);
    for (const auto code : emcy_codes(bus.take())) {
      codes.push_back(code);
    }
    if (k >= 5) {
      EXPECT_EQ(joint.torque, 0.0F) << "ms " << k;
    }
  }
  EXPECT_EQ(board.power_state(), protocol::PowerState::kFault);
  EXPECT_EQ(codes, std::vector<std::uint16_t>{protocol::emcy_code::kSyncLost});
}

TEST_F(StandardObjectsTest, APositionLimitExcursionIsAnErrorUntilItEnds) {
  enable();
  joint.counts = 7000;  // past 0x607D:2 = 6000
  EXPECT_EQ(emcy_codes(period(0, cw::kEnableOperationCmd)),
            std::vector<std::uint16_t>{protocol::emcy_code::kPositionLimit});
  EXPECT_EQ(read(od::kErrorRegister, 0), protocol::error_register::kGeneric);
  joint.counts = 5000;  // back inside: EMCY 0x0000 and the error register clears
  EXPECT_EQ(emcy_codes(period(0, cw::kEnableOperationCmd)),
            std::vector<std::uint16_t>{protocol::emcy_code::kErrorReset});
  EXPECT_EQ(read(od::kErrorRegister, 0), 0U);
  EXPECT_EQ(board.power_state(), protocol::PowerState::kOperationEnabled);
}

TEST_F(StandardObjectsTest, NmtResetsRestorePowerOnValues) {
  ASSERT_EQ(write(od::kErrorBehaviour, 1, od::kErrorToStopped, 1), 0U);  // communication
  ASSERT_EQ(write(od::kBrakeDamping, 0, 77, 2), 0U);                     // manufacturer
  nmt(protocol::NmtCommand::kResetCommunication);
  nmt(protocol::NmtCommand::kEnterPreOperational);
  EXPECT_EQ(read(od::kErrorBehaviour, 1), od::kErrorNoStateChange);
  EXPECT_EQ(read(od::kBrakeDamping, 0), 77U) << "reset communication keeps the application's";
  nmt(protocol::NmtCommand::kResetNode);
  nmt(protocol::NmtCommand::kEnterPreOperational);
  EXPECT_EQ(read(od::kBrakeDamping, 0), 20U);
}

TEST_F(StandardObjectsTest, CommunicationErrorBehaviourLeavesOperational) {
  EXPECT_EQ(read(od::kErrorBehaviour, 1), od::kErrorNoStateChange);
  EXPECT_EQ(write(od::kErrorBehaviour, 1, 3, 1), protocol::sdo_abort::kValueTooHigh);
  ASSERT_EQ(write(od::kErrorBehaviour, 1, od::kErrorToPreOperational, 1), 0U);
  enable();
  period(500, cw::kEnableOperationCmd);
  ASSERT_NE(joint.torque, 0.0F);
  starve();
  EXPECT_EQ(board.nmt_state(), protocol::NmtState::kPreOperational);
  EXPECT_EQ(joint.torque, 0.0F) << "no brake: pre-operational removes the torque";
  EXPECT_EQ(board.power_state(), protocol::PowerState::kFault);
  // With 2 the board stops instead.
  board.boot(now);
  nmt(protocol::NmtCommand::kStart);
  ASSERT_EQ(write(od::kErrorBehaviour, 1, od::kErrorToStopped, 1), 0U);
  enable();
  starve();
  EXPECT_EQ(board.nmt_state(), protocol::NmtState::kStopped);
}

TEST_F(StandardObjectsTest, PdoCobIdsMoveOnlyWhileDisabled) {
  EXPECT_EQ(write(od::kTpdo1Communication, 1, 0x40000190, 4), kValueRange);
  EXPECT_EQ(write(od::kTpdo1Communication, 1, 0x80000000U | (0x180U + kNode), 4), 0U);
  EXPECT_TRUE(sync().empty()) << "a TPDO that is not valid is not sent";
  EXPECT_EQ(write(od::kTpdo1Communication, 1, 0x80000000U | 0x701U, 4), 0U);  // may be parked
  EXPECT_EQ(write(od::kTpdo1Communication, 1, 0x701, 4), kValueRange);        // restricted
  EXPECT_EQ(write(od::kTpdo1Communication, 1, 0x20000190, 4), kValueRange);   // 29-bit
  EXPECT_EQ(write(od::kTpdo1Communication, 1, 0x190, 4), kValueRange);        // RTR allowed
  ASSERT_EQ(write(od::kTpdo1Communication, 1, 0x40000190, 4), 0U);
  const auto out = sync();
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(out[0].id, 0x190U);
  // Every second SYNC with transmission type 2.
  ASSERT_EQ(write(od::kTpdo1Communication, 2, 2, 1), 0U);
  EXPECT_EQ(write(od::kTpdo1Communication, 2, 254, 1), protocol::sdo_abort::kValueTooHigh);
  int sent = 0;
  for (int k = 0; k < 4; ++k) {
    sent += static_cast<int>(sync().size());
  }
  EXPECT_EQ(sent, 2);
  EXPECT_EQ(write(od::kRpdo1Communication, 2, 245, 1), kValueRange);  // reserved types
}

TEST_F(StandardObjectsTest, RpdoMappingFollowsTheCiA301Sequence) {
  const std::uint32_t target = od::mapping(od::kTargetTorque, 0, 16);
  const std::uint32_t dummy = od::mapping(od::kDummyInt16, 0, 16);
  EXPECT_EQ(write(od::kRpdo1Mapping, 0, 0, 1), kUnsupportedAccess) << "the RPDO is valid";
  ASSERT_EQ(write(od::kRpdo1Communication, 1, 0x80000201, 4), 0U);
  EXPECT_EQ(write(od::kRpdo1Mapping, 2, target, 4), kUnsupportedAccess) << "sub 0 is not 0";
  ASSERT_EQ(write(od::kRpdo1Mapping, 0, 0, 1), 0U);
  EXPECT_EQ(write(od::kRpdo1Mapping, 1, od::mapping(0x5000, 0, 16), 4), kCannotMap);
  EXPECT_EQ(write(od::kRpdo1Mapping, 1, od::mapping(od::kStatusword, 0, 16), 4), kCannotMap);
  EXPECT_EQ(write(od::kRpdo1Mapping, 1, od::mapping(od::kTargetTorque, 0, 32), 4), kCannotMap);
  // The board's layout with the torque in slot 1.
  ASSERT_EQ(write(od::kRpdo1Mapping, 1, dummy, 4), 0U);
  ASSERT_EQ(write(od::kRpdo1Mapping, 2, target, 4), 0U);
  ASSERT_EQ(write(od::kRpdo1Mapping, 3, dummy, 4), 0U);
  ASSERT_EQ(write(od::kRpdo1Mapping, 0, 4, 1), 0U);
  EXPECT_EQ(read(od::kCommandSlot, 0), 1U);
  // A layout the codec does not implement is refused at sub 0.
  ASSERT_EQ(write(od::kRpdo1Mapping, 0, 0, 1), 0U);
  ASSERT_EQ(write(od::kRpdo1Mapping, 3, target, 4), 0U);  // two torques
  EXPECT_EQ(write(od::kRpdo1Mapping, 0, 4, 1), kIncompatible);
  ASSERT_EQ(write(od::kRpdo1Mapping, 3, dummy, 4), 0U);
  ASSERT_EQ(write(od::kRpdo1Mapping, 0, 4, 1), 0U);
  // 0x2124 and the mapping state the same thing: writing one sets the other (and 0x2124,
  // as a mapping, only while the RPDO is disabled).
  ASSERT_EQ(write(od::kCommandSlot, 0, 0, 1), 0U);
  EXPECT_EQ(read(od::kRpdo1Mapping, 1), target);
  EXPECT_EQ(read(od::kRpdo1Mapping, 2), dummy);
  ASSERT_EQ(write(od::kRpdo1Communication, 1, 0x201, 4), 0U);
  EXPECT_EQ(write(od::kCommandSlot, 0, 1, 1), kUnsupportedAccess);
  enable();
  period(500, cw::kEnableOperationCmd);
  EXPECT_FLOAT_EQ(joint.torque, 0.15F);
}

TEST_F(StandardObjectsTest, TpdoMappingIsTheFeedbackLayoutOnly) {
  ASSERT_EQ(write(od::kTpdo1Communication, 1, 0x80000000U | (0x180U + kNode), 4), 0U);
  ASSERT_EQ(write(od::kTpdo1Mapping, 0, 0, 1), 0U);
  EXPECT_EQ(write(od::kTpdo1Mapping, 1, od::mapping(od::kDummyInt16, 0, 16), 4), kCannotMap);
  ASSERT_EQ(write(od::kTpdo1Mapping, 1, od::mapping(od::kVelocityActual, 0, 32), 4), 0U);
  EXPECT_EQ(write(od::kTpdo1Mapping, 0, 3, 1), kIncompatible);
  ASSERT_EQ(write(od::kTpdo1Mapping, 1, od::mapping(od::kPositionActual, 0, 32), 4), 0U);
  ASSERT_EQ(write(od::kTpdo1Mapping, 0, 3, 1), 0U);
  ASSERT_EQ(write(od::kTpdo1Communication, 1, 0x40000180U + kNode, 4), 0U);
  EXPECT_EQ(sync().size(), 1U);
}

TEST_F(StandardObjectsTest, EventTimerAndWatchdogPeriodsAreOneLimit) {
  EXPECT_EQ(read(od::kRpdo1Communication, 5), 4U);  // (3 + 1) x 1 ms
  ASSERT_EQ(write(od::kRpdo1Communication, 5, 10, 2), 0U);
  EXPECT_EQ(read(od::kWatchdogPeriods, 0), 9U);
  ASSERT_EQ(write(od::kWatchdogPeriods, 0, 4, 1), 0U);
  EXPECT_EQ(read(od::kRpdo1Communication, 5), 5U);
  EXPECT_EQ(write(od::kRpdo1Communication, 5, 1, 2), kValueTooLow);  // under two periods
  // A new cycle keeps the master's deadline: 5 ms at 1.5 ms is 2 periods + 1 (4.5 ms).
  ASSERT_EQ(write(od::kCyclePeriod, 0, 1500, 4), 0U);
  EXPECT_EQ(read(od::kRpdo1Communication, 5), 5U);
  EXPECT_EQ(read(od::kWatchdogPeriods, 0), 2U);
  // A cycle the deadline cannot hold (5 ms is under two 3 ms periods) is refused.
  EXPECT_EQ(write(od::kCyclePeriod, 0, 3000, 4), protocol::sdo_abort::kIncompatible);
}

TEST_F(StandardObjectsTest, SyncAndEmcyCobIds) {
  EXPECT_EQ(write(od::kCobIdSync, 0, 0x40000080, 4), kValueRange) << "not a SYNC producer";
  ASSERT_EQ(write(od::kCobIdSync, 0, 0x81, 4), 0U);
  EXPECT_TRUE(sync().empty()) << "0x080 is no longer SYNC";
  sync_cob = 0x81;
  EXPECT_EQ(sync().size(), 1U);
  EXPECT_EQ(write(od::kCobIdEmcy, 0, 0x90, 4), kValueRange) << "valid: disable first";
  ASSERT_EQ(write(od::kCobIdEmcy, 0, 0x80000000U | (0x80U + kNode), 4), 0U);
  enable();
  EXPECT_TRUE(emcy_codes(starve()).empty()) << "EMCY not valid: not sent";
  EXPECT_EQ(board.power_state(), protocol::PowerState::kFault);
}

}  // namespace test_joint_board_standard_objects_local
}  // namespace antsm::node::standard_objects
