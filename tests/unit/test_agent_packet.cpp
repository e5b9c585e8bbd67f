#include "firmware/protocol/agent_inbox.hpp"
#include "firmware/protocol/agent_messages.hpp"
#include "firmware/protocol/agent_packet.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <vector>

namespace antsm::protocol {
namespace {

control::AgentState sample_state() {
  control::AgentState s;
  for (int k = 0; k < 7; ++k) {
    s.pose(k) = 0.1 * (k + 1);
    s.pose_rate(k) = -0.01 * k;
    s.pose_accel(k) = 1e-3 * k * k;
  }
  s.energy_index = 0.85;
  s.theta_hat = 2.5;
  s.regressor = 0.3;
  s.inertia_pinv_norm = 7.0;
  return s;
}

control::smms::TaskMotion sample_motion(double scale) {
  control::smms::TaskMotion m;
  for (int k = 0; k < 7; ++k) {
    m.pose(k) = scale * (k + 1);
  }
  for (int k = 0; k < 6; ++k) {
    m.twist(k) = -scale * k;
    m.accel(k) = scale * k * k;
  }
  return m;
}

template <typename M>
std::vector<std::uint8_t> encoded(const M& m, std::uint8_t sender = 3, TimeNs sent = 1000,
                                  std::uint32_t seq = 0xFFFFFFF0U) {
  std::vector<std::uint8_t> b(kAgentPacketMaxBytes);
  const std::size_t n = encode_agent_message(AgentHeader{M::kType, sender, seq, sent}, m, b);
  b.resize(n);
  return b;
}

template <typename M>
PacketError decode(const std::vector<std::uint8_t>& b, M& out) {
  AgentHeader h;
  return decode_agent_message(std::span<const std::uint8_t>(b.data(), b.size()), h, out);
}

TEST(AgentPacket, Crc32MatchesTheIeeeCheckValue) {
  // The standard check value of CRC-32/ISO-HDLC for "123456789".
  const std::array<std::uint8_t, 9> s{'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  EXPECT_EQ(crc32(s), 0xCBF43926U);
}

TEST(AgentPacket, EveryTypeHasTheDocumentedLength) {
  // The body sizes of agent_messages.hpp, added up by hand from the field list.
  EXPECT_EQ(encoded(StateMessage{}).size(), 20U + 200U + 4U);
  EXPECT_EQ(encoded(TeleopMasterMessage{}).size(), 20U + 224U + 4U);
  EXPECT_EQ(encoded(TeleopSlaveMessage{}).size(), 20U + 177U + 4U);
  EXPECT_EQ(encoded(SmmsMotionMessage{}).size(), 20U + 152U + 4U);
  EXPECT_EQ(encoded(SmmsWrenchMessage{}).size(), 20U + 249U + 4U);
  EXPECT_EQ(encoded(SmmsForwardMessage{}).size(), 20U + 353U + 4U);
  EXPECT_EQ(kAgentPacketMaxBytes, 377U);
}

TEST(AgentPacket, HeaderFieldsSitWhereTheLayoutSays) {
  StateMessage m;
  m.state = sample_state();
  const auto b = encoded(m, 3, 0x0102030405060708LL, 0xA1B2C3D4U);
  EXPECT_EQ(b[0], 'A');
  EXPECT_EQ(b[1], 'N');
  EXPECT_EQ(b[2], 2);
  EXPECT_EQ(b[3], 1);  // kState
  EXPECT_EQ(b[4], 3);
  EXPECT_EQ(b[5], 0);
  EXPECT_EQ(b[6] | (b[7] << 8), 224);
  EXPECT_EQ(b[8], 0xD4);
  EXPECT_EQ(b[11], 0xA1);
  EXPECT_EQ(b[12], 0x08);
  EXPECT_EQ(b[19], 0x01);
  // The first body field is p_x as little-endian IEEE 754: 0.1 = 0x3FB999999999999A.
  EXPECT_EQ(b[20], 0x9A);
  EXPECT_EQ(b[27], 0x3F);
}

TEST(AgentPacket, EveryTypeSurvivesTheRoundTripBitForBit) {
  StateMessage s;
  s.state = sample_state();
  StateMessage s2;
  ASSERT_EQ(decode(encoded(s), s2), PacketError::kNone);
  EXPECT_EQ(s2.state.pose, s.state.pose);
  EXPECT_EQ(s2.state.pose_accel, s.state.pose_accel);
  EXPECT_EQ(s2.state.inertia_pinv_norm, 7.0);

  TeleopMasterMessage tm;
  tm.state = sample_state();
  tm.q = Vec3(0.1, -0.2, 0.3);
  TeleopMasterMessage tm2;
  ASSERT_EQ(decode(encoded(tm), tm2), PacketError::kNone);
  EXPECT_EQ(tm2.q, tm.q);
  EXPECT_EQ(tm2.state.energy_index, 0.85);

  TeleopSlaveMessage ts;
  ts.environment.theta << 1, 2, 3, 4, 5, 6, 7, 8, 9;
  ts.environment.position = Vec3(0.1, 0.2, 0.3);
  ts.environment.velocity = Vec3(-1, -2, -3);
  ts.environment.sent = -42;
  ts.environment.valid = true;
  ts.f_e = Vec3(0.025, 0.04, 0.03);
  ts.q = Vec3(0.7, 0.6, -0.5);
  TeleopSlaveMessage ts2;
  ASSERT_EQ(decode(encoded(ts), ts2), PacketError::kNone);
  EXPECT_EQ(ts2.environment.theta, ts.environment.theta);
  EXPECT_EQ(ts2.environment.theta(0, 1), 2.0);  // row by row
  EXPECT_EQ(ts2.environment.sent, -42);
  EXPECT_TRUE(ts2.environment.valid);
  EXPECT_EQ(ts2.f_e, ts.f_e);
  EXPECT_EQ(ts2.q, ts.q);

  SmmsForwardMessage f;
  f.leader = sample_motion(0.01);
  f.target = sample_motion(-0.02);
  f.wrench << 0, 0, 2.2, 0.01, 0, 0;
  f.target_valid = true;
  SmmsForwardMessage f2;
  ASSERT_EQ(decode(encoded(f), f2), PacketError::kNone);
  EXPECT_EQ(f2.leader.twist, f.leader.twist);
  EXPECT_EQ(f2.target.accel, f.target.accel);
  EXPECT_EQ(f2.wrench, f.wrench);
  EXPECT_TRUE(f2.target_valid);

  SmmsWrenchMessage w;
  w.wrench.theta.setConstant(0.5);
  w.wrench.valid = true;
  SmmsWrenchMessage w2;
  ASSERT_EQ(decode(encoded(w), w2), PacketError::kNone);
  EXPECT_EQ(w2.wrench.theta, w.wrench.theta);

  SmmsMotionMessage mo;
  mo.motion = sample_motion(0.3);
  SmmsMotionMessage mo2;
  ASSERT_EQ(decode(encoded(mo), mo2), PacketError::kNone);
  EXPECT_EQ(mo2.motion.pose, mo.motion.pose);
}

TEST(AgentPacket, RejectsEveryKindOfDamageInTheDocumentedOrder) {
  StateMessage m;
  m.state = sample_state();
  const auto good = encoded(m);
  StateMessage out;
  auto b = good;
  b.pop_back();
  EXPECT_EQ(decode(b, out), PacketError::kLengthMismatch);
  b.resize(23);
  EXPECT_EQ(decode(b, out), PacketError::kTooShort);
  b = good;
  b[0] = 'X';
  EXPECT_EQ(decode(b, out), PacketError::kBadMagic);
  b = good;
  b[2] = 1;  // the first version
  EXPECT_EQ(decode(b, out), PacketError::kUnknownVersion);
  b = good;
  b[3] = 7;
  EXPECT_EQ(decode(b, out), PacketError::kUnknownType);
  b[3] = 0;
  EXPECT_EQ(decode(b, out), PacketError::kUnknownType);
  TeleopMasterMessage other;
  EXPECT_EQ(decode(good, other), PacketError::kUnexpectedType);
  b = good;
  b[5] = 1;
  EXPECT_EQ(decode(b, out), PacketError::kReservedNotZero);
  b = good;
  b[6] = 225;  // the length field disagrees with the type's
  EXPECT_EQ(decode(b, out), PacketError::kLengthMismatch);
  b = good;
  b.push_back(0);
  EXPECT_EQ(decode(b, out), PacketError::kLengthMismatch);
  b = good;
  b[100] ^= 0x01;  // one flipped bit in the body
  EXPECT_EQ(decode(b, out), PacketError::kBadChecksum);
  StateMessage nan = m;
  nan.state.pose_rate(2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(decode(encoded(nan), out), PacketError::kNonFinite);
  nan.state.pose_rate(2) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(decode(encoded(nan), out), PacketError::kNonFinite);
  EXPECT_EQ(out.state.pose, StateMessage{}.state.pose);  // nothing written on a rejection
}

TEST(AgentPacket, AFlagByteOtherThanZeroOrOneIsRejected) {
  SmmsForwardMessage f;
  f.target_valid = true;
  auto b = encoded(f);
  b[20 + 352] = 2;  // the last body byte: target_valid
  const std::uint32_t c = crc32(std::span<const std::uint8_t>(b.data(), b.size() - 4));
  for (std::size_t k = 0; k < 4; ++k) {
    b[b.size() - 4 + k] = static_cast<std::uint8_t>((c >> (8U * k)) & 0xFFU);
  }
  SmmsForwardMessage out;
  EXPECT_EQ(decode(b, out), PacketError::kBadFlag);
}

TEST(AgentPacket, EncodingIntoATooSmallBufferWritesNothing) {
  std::array<std::uint8_t, 100> small{};
  EXPECT_EQ(encode_agent_message(AgentHeader{}, StateMessage{}, small), 0U);
}

TEST(AgentInbox, HoldsTheNewestStampAndCountsStaleDamagedAndForeignPackets) {
  AgentInbox<StateMessage> inbox(3);
  StateMessage m;
  m.state = sample_state();
  EXPECT_FALSE(inbox.has_value());
  EXPECT_EQ(inbox.accept(encoded(m, 3, 2000, 5)), InboxResult::kAccepted);
  EXPECT_EQ(inbox.accept(encoded(m, 3, 1000, 6)), InboxResult::kStale);  // overtaken in transit
  EXPECT_EQ(inbox.accept(encoded(m, 3, 2000, 7)), InboxResult::kStale);  // same stamp
  EXPECT_EQ(inbox.accept(encoded(m, 4, 3000, 8)), InboxResult::kRejected);
  auto damaged = encoded(m, 3, 4000, 9);
  damaged[30] ^= 0x40;
  EXPECT_EQ(inbox.accept(damaged), InboxResult::kRejected);
  EXPECT_EQ(inbox.accept(encoded(TeleopMasterMessage{}, 3, 5000, 10)), InboxResult::kRejected);
  ASSERT_TRUE(inbox.has_value());
  EXPECT_EQ(inbox.latest().sent, 2000);
  EXPECT_EQ(inbox.latest().sequence, 5U);
  EXPECT_EQ(inbox.age(2500), 500);
  const InboxCounters& c = inbox.counters();
  EXPECT_EQ(c.accepted, 1U);
  EXPECT_EQ(c.stale, 2U);
  EXPECT_EQ(c.rejected, 3U);
  EXPECT_EQ(c.by_error[static_cast<std::size_t>(PacketError::kWrongSender)], 1U);
  EXPECT_EQ(c.by_error[static_cast<std::size_t>(PacketError::kBadChecksum)], 1U);
  EXPECT_EQ(c.by_error[static_cast<std::size_t>(PacketError::kUnexpectedType)], 1U);
  EXPECT_EQ(inbox.accept(encoded(m, 3, 6000, 11)), InboxResult::kAccepted);
  EXPECT_EQ(inbox.latest().sent, 6000);
}

TEST(AgentOutbox, NumbersItsMessagesAndStampsItsIndex) {
  AgentOutbox out(2);
  std::array<std::uint8_t, kAgentPacketMaxBytes> b{};
  AgentHeader h;
  StateMessage m;
  for (std::uint32_t k = 0; k < 3; ++k) {
    const std::size_t n = out.encode(static_cast<TimeNs>(k) * 1000, m, b);
    ASSERT_EQ(decode_agent_message(std::span<const std::uint8_t>(b.data(), n), h, m),
              PacketError::kNone);
    EXPECT_EQ(h.sequence, k);
    EXPECT_EQ(h.sender, 2);
    EXPECT_EQ(h.sent, static_cast<TimeNs>(k) * 1000);
  }
}

TEST(AgentPacket, SequenceFilterDropsOldAndDuplicatePacketsAcrossTheWrap) {
  SequenceFilter f;
  EXPECT_TRUE(f.accept(0xFFFFFFFEU));
  EXPECT_TRUE(f.accept(0xFFFFFFFFU));
  EXPECT_TRUE(f.accept(0x00000001U));   // wrapped: newer
  EXPECT_FALSE(f.accept(0x00000001U));  // duplicate
  EXPECT_FALSE(f.accept(0xFFFFFFFFU));  // older
  EXPECT_EQ(f.dropped(), 2U);
}

}  // namespace
}  // namespace antsm::protocol
