#include "firmware/protocol/agent_inbox.hpp"
#include "firmware/protocol/agent_messages.hpp"
#include "firmware/protocol/agent_packet.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <vector>

namespace antsm::protocol {
namespace test_agent_packet_local {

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

LinkAuth test_auth(std::uint8_t fill = 0x5A) {
  LinkAuth a;
  a.key.fill(fill);
  a.keyed = true;
  return a;
}

template <typename M>
std::vector<std::uint8_t> encoded(const M& m, std::uint8_t sender = 3, TimeNs sent = 1000,
                                  std::uint32_t seq = 0xFFFFFFF0U, std::uint8_t receiver = 0,
                                  std::uint32_t epoch = 7) {
  std::vector<std::uint8_t> b(kAgentPacketMaxBytes);
  const AgentHeader h{M::kType, sender, receiver, epoch, seq, sent};
  const std::size_t n = encode_agent_message(h, m, test_auth(), b);
  b.resize(n);
  return b;
}

template <typename M>
PacketError decode(const std::vector<std::uint8_t>& b, M& out, const LinkAuth& auth = test_auth()) {
  AgentHeader h;
  return decode_agent_message(std::span<const std::uint8_t>(b.data(), b.size()), auth, h, out);
}

// Re-signs b after an edit, as a key holder could: the decoder's later checks see the edit.
void resign(std::vector<std::uint8_t>& b) {
  AgentTag tag{};
  portable_mac(test_auth().key, std::span<const std::uint8_t>(b.data(), b.size() - kAgentTagBytes),
               tag);
  std::copy(tag.begin(), tag.end(), b.end() - static_cast<std::ptrdiff_t>(kAgentTagBytes));
}

TEST(AgentPacket, EveryTypeHasTheDocumentedLength) {
  // The body sizes of agent_messages.hpp, added up by hand from the field list.
  EXPECT_EQ(encoded(StateMessage{}).size(), 24U + 200U + 16U);
  EXPECT_EQ(encoded(TeleopMasterMessage{}).size(), 24U + 224U + 16U);
  EXPECT_EQ(encoded(TeleopSlaveMessage{}).size(), 24U + 177U + 16U);
  EXPECT_EQ(encoded(SmmsMotionMessage{}).size(), 24U + 152U + 16U);
  EXPECT_EQ(encoded(SmmsWrenchMessage{}).size(), 24U + 249U + 16U);
  EXPECT_EQ(encoded(SmmsForwardMessage{}).size(), 24U + 353U + 16U);
  EXPECT_EQ(kAgentPacketMaxBytes, 393U);
}

TEST(AgentPacket, HeaderFieldsSitWhereTheLayoutSays) {
  StateMessage m;
  m.state = sample_state();
  const auto b = encoded(m, 3, 0x0102030405060708LL, 0xA1B2C3D4U, 9, 0x11223344U);
  EXPECT_EQ(b[0], 'A');
  EXPECT_EQ(b[1], 'N');
  EXPECT_EQ(b[2], 3);
  EXPECT_EQ(b[3], 1);  // kState
  EXPECT_EQ(b[4], 3);
  EXPECT_EQ(b[5], 9);  // receiver
  EXPECT_EQ(b[6] | (b[7] << 8), 240);
  EXPECT_EQ(b[8], 0x44);  // epoch
  EXPECT_EQ(b[11], 0x11);
  EXPECT_EQ(b[12], 0xD4);  // sequence
  EXPECT_EQ(b[15], 0xA1);
  EXPECT_EQ(b[16], 0x08);  // sender time stamp
  EXPECT_EQ(b[23], 0x01);
  // The first body field is p_x as little-endian IEEE 754: 0.1 = 0x3FB999999999999A.
  EXPECT_EQ(b[24], 0x9A);
  EXPECT_EQ(b[31], 0x3F);
  // The tag is BLAKE2b-128 of the 224 bytes before it under the link's key.
  AgentTag tag{};
  blake2b(test_auth().key, std::span<const std::uint8_t>(b.data(), 224), tag);
  EXPECT_TRUE(std::equal(tag.begin(), tag.end(), b.begin() + 224));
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
  b.resize(39);
  EXPECT_EQ(decode(b, out), PacketError::kTooShort);
  b = good;
  b[0] = 'X';
  EXPECT_EQ(decode(b, out), PacketError::kBadMagic);
  b = good;
  b[2] = 2;  // the CRC-32 version
  EXPECT_EQ(decode(b, out), PacketError::kUnknownVersion);
  b = good;
  b[3] = 7;
  EXPECT_EQ(decode(b, out), PacketError::kUnknownType);
  b[3] = 0;
  EXPECT_EQ(decode(b, out), PacketError::kUnknownType);
  TeleopMasterMessage other;
  EXPECT_EQ(decode(good, other), PacketError::kUnexpectedType);
  b = good;
  b[6] = 241;  // the length field disagrees with the type's
  EXPECT_EQ(decode(b, out), PacketError::kLengthMismatch);
  b = good;
  b.push_back(0);
  EXPECT_EQ(decode(b, out), PacketError::kLengthMismatch);
  b = good;
  b[100] ^= 0x01;  // one flipped bit in the body
  EXPECT_EQ(decode(b, out), PacketError::kBadTag);
  EXPECT_EQ(decode(good, out, test_auth(0x5B)), PacketError::kBadTag);  // another link's key
  EXPECT_EQ(decode(good, out, LinkAuth{}), PacketError::kNoKey);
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
  b[24 + 352] = 2;  // the last body byte: target_valid
  resign(b);
  SmmsForwardMessage out;
  EXPECT_EQ(decode(b, out), PacketError::kBadFlag);
}

TEST(AgentPacket, EncodingIntoATooSmallBufferWritesNothing) {
  std::array<std::uint8_t, 100> small{};
  EXPECT_EQ(encode_agent_message(AgentHeader{}, StateMessage{}, test_auth(), small), 0U);
  std::array<std::uint8_t, kAgentPacketMaxBytes> big{};
  EXPECT_EQ(encode_agent_message(AgentHeader{}, StateMessage{}, LinkAuth{}, big), 0U);  // no key
}

TEST(AgentInbox, HoldsTheNewestStampAndCountsStaleDamagedAndForeignPackets) {
  InboxPolicy policy;
  policy.auth = test_auth();
  AgentInbox<StateMessage> inbox(3, policy);
  StateMessage m;
  m.state = sample_state();
  const TimeNs now = 2500;
  EXPECT_FALSE(inbox.has_value());
  EXPECT_EQ(inbox.accept(encoded(m, 3, 2000, 5), now), InboxResult::kAccepted);
  EXPECT_EQ(inbox.accept(encoded(m, 3, 1000, 6), now), InboxResult::kStale);  // overtaken
  EXPECT_EQ(inbox.accept(encoded(m, 3, 2000, 7), now), InboxResult::kStale);  // same stamp
  EXPECT_EQ(inbox.accept(encoded(m, 4, 3000, 8), now), InboxResult::kRejected);
  auto damaged = encoded(m, 3, 4000, 9);
  damaged[30] ^= 0x40;
  EXPECT_EQ(inbox.accept(damaged, now), InboxResult::kRejected);
  EXPECT_EQ(inbox.accept(encoded(TeleopMasterMessage{}, 3, 5000, 10), now), InboxResult::kRejected);
  ASSERT_TRUE(inbox.has_value());
  EXPECT_EQ(inbox.latest().sent, 2000);
  EXPECT_EQ(inbox.latest().sequence, 5U);
  EXPECT_EQ(inbox.age(2500), 500);
  const InboxCounters& c = inbox.counters();
  EXPECT_EQ(c.accepted, 1U);
  EXPECT_EQ(c.stale, 2U);
  EXPECT_EQ(c.rejected, 3U);
  EXPECT_EQ(c.by_error[static_cast<std::size_t>(PacketError::kWrongSender)], 1U);
  EXPECT_EQ(c.by_error[static_cast<std::size_t>(PacketError::kBadTag)], 1U);
  EXPECT_EQ(c.by_error[static_cast<std::size_t>(PacketError::kUnexpectedType)], 1U);
  EXPECT_EQ(inbox.accept(encoded(m, 3, 6000, 11), 6000), InboxResult::kAccepted);
  EXPECT_EQ(inbox.latest().sent, 6000);
}

TEST(AgentOutbox, NumbersItsMessagesAndStampsItsIndexAndTheLink) {
  AgentOutbox out(2, 5);
  std::array<std::uint8_t, kAgentPacketMaxBytes> b{};
  AgentHeader h;
  StateMessage m;
  const OutLink link{4, test_auth()};
  for (std::uint32_t k = 0; k < 3; ++k) {
    const std::size_t n = out.encode(static_cast<TimeNs>(k) * 1000, m, link, b);
    ASSERT_EQ(decode_agent_message(std::span<const std::uint8_t>(b.data(), n), link.auth, h, m),
              PacketError::kNone);
    EXPECT_EQ(h.sequence, k);
    EXPECT_EQ(h.epoch, 5U);
    EXPECT_EQ(h.sender, 2);
    EXPECT_EQ(h.receiver, 4);
    EXPECT_EQ(h.sent, static_cast<TimeNs>(k) * 1000);
  }
}

TEST(AgentOutbox, MovesToTheNextEpochWhenItsSequenceWraps) {
  AgentOutbox out(2, 5);
  out.resume_at(5, 0xFFFFFFFFU);
  std::array<std::uint8_t, kAgentPacketMaxBytes> b{};
  AgentHeader h;
  StateMessage m;
  const OutLink link{0, test_auth()};
  std::size_t n = out.encode(0, m, link, b);
  ASSERT_EQ(decode_agent_message(std::span<const std::uint8_t>(b.data(), n), link.auth, h, m),
            PacketError::kNone);
  EXPECT_EQ(h.epoch, 5U);
  EXPECT_EQ(h.sequence, 0xFFFFFFFFU);
  n = out.encode(1, m, link, b);
  ASSERT_EQ(decode_agent_message(std::span<const std::uint8_t>(b.data(), n), link.auth, h, m),
            PacketError::kNone);
  EXPECT_EQ(h.epoch, 6U);
  EXPECT_EQ(h.sequence, 0U);
}

}  // namespace test_agent_packet_local
}  // namespace antsm::protocol
