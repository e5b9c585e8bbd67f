#include "firmware/protocol/bus_load.hpp"
#include "firmware/protocol/emcy.hpp"
#include "firmware/protocol/joint_pdo.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace antsm::protocol {
namespace test_joint_pdo_local {

TEST(JointPdo, FeedbackRoundTripAndLayout) {
  const JointFeedback fb{-123456, -1500, 0x0627};
  const CanFrame f = feedback_frame(0x12, fb);
  EXPECT_EQ(f.id, 0x192U);
  EXPECT_EQ(f.dlc, 8);
  EXPECT_EQ(f.data[6], 0x27);  // statusword low byte last but one
  const auto d = decode_feedback(f, 0x12);
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(d->position_counts, -123456);
  EXPECT_EQ(d->velocity_mrad_s, -1500);
  EXPECT_EQ(d->statusword, 0x0627);
  EXPECT_FALSE(decode_feedback(f, 0x13).has_value());
  CanFrame shorter = f;
  shorter.dlc = 7;
  EXPECT_FALSE(decode_feedback(shorter, 0x12).has_value());
}

TEST(JointPdo, CommandIsRejectedOnLengthAndRange) {
  TorqueCommand c;
  c.torque_permille = {500, -1000, 0};
  c.controlword = 0x000F;
  const CanFrame f = command_frame(0x201, c);
  const DecodedCommand ok = decode_command(f, 0x201, 1000);
  ASSERT_EQ(ok.error, PdoError::kNone);
  EXPECT_EQ(ok.command.torque_permille[1], -1000);
  EXPECT_EQ(ok.command.controlword, 0x000F);
  EXPECT_EQ(decode_command(f, 0x202, 1000).error, PdoError::kNotThisPdo);
  EXPECT_EQ(decode_command(f, 0x201, 999).error, PdoError::kRange);  // slot 1 over 0x6072
  CanFrame shorter = f;
  shorter.dlc = 6;
  EXPECT_EQ(decode_command(shorter, 0x201, 1000).error, PdoError::kLength);
}

TEST(JointPdo, ScalingSaturatesAndRejectsNonFinite) {
  // Omni joint 1: rated torque taken as the Table 3.4 limit 0.30 N m.
  EXPECT_EQ(to_permille(0.15f, 0.30f).value, 500);
  EXPECT_FLOAT_EQ(from_permille(500, 0.30f), 0.15f);
  const Scaled16 big = to_permille(1e3, 0.30);
  EXPECT_TRUE(big.saturated);
  EXPECT_EQ(big.value, 32767);
  const Scaled16 nan = to_permille(std::numeric_limits<double>::quiet_NaN(), 0.30);
  EXPECT_TRUE(nan.saturated);
  EXPECT_EQ(nan.value, 0);
  EXPECT_EQ(to_velocity_units(-1.2345).value, -1235);  // 1 mrad/s
  EXPECT_TRUE(to_velocity_units(40.0).saturated);
  EXPECT_DOUBLE_EQ(from_velocity_units<double>(-1235), -1.235);
}

TEST(Emcy, RoundTripAndRejection) {
  Emergency e;
  e.node = 0x11;
  e.code = emcy_code::kRpdoTimeout;
  e.error_register = error_register::kGeneric | error_register::kCommunication;
  e.vendor = {1, 2, 3, 4, 5};
  const CanFrame f = emcy_frame(e);
  EXPECT_EQ(f.id, 0x091U);
  EXPECT_EQ(f.data[0], 0x50);
  EXPECT_EQ(f.data[1], 0x82);
  const auto d = decode_emcy(f);
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(d->code, 0x8250);
  EXPECT_EQ(d->error_register, 0x11);
  EXPECT_EQ(d->vendor[4], 5);
  CanFrame shorter = f;
  shorter.dlc = 5;
  EXPECT_FALSE(decode_emcy(shorter).has_value());
}

TEST(BusLoad, WorstCaseStuffedFrameLengths) {
  // Davis et al. 2007: 135 bits for 8 data bytes with 11-bit identifiers, 160 with 29-bit.
  EXPECT_EQ(worst_case_frame_bits(8), 135U);
  EXPECT_EQ(worst_case_frame_bits(8, true), 160U);
  EXPECT_EQ(worst_case_frame_bits(0), 55U);
  EXPECT_EQ(worst_case_frame_bits(1), 65U);
}

TEST(BusLoad, ThreeJointsAtOneKilohertzFitSeventyPercent) {
  const BusLoad b = bus_load(BusConfig{});
  // Per 1 ms: SYNC 55 + one shared command PDO 135 + three feedback PDOs 405 = 595 bits;
  // heartbeats of four nodes every 100 ms add 2600 bit/s.
  EXPECT_EQ(b.sync_bits + b.command_bits + b.feedback_bits, 595U);
  EXPECT_NEAR(b.load, 0.5976, 1e-12);
  EXPECT_LE(b.load, 0.70);
  BusConfig separate;
  separate.shared_command_pdo = false;  // one command frame per joint: over budget
  EXPECT_GT(bus_load(separate).load, 0.70);
}

}  // namespace test_joint_pdo_local
}  // namespace antsm::protocol
