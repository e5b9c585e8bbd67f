#include "firmware/protocol/agent_packet.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace antsm::protocol {
namespace {

AgentPacket sample(bool force) {
  AgentPacket p;
  p.sender = 3;
  p.sequence = 0xFFFFFFF0U;
  p.sent = 123'456'789'012LL;
  for (int k = 0; k < 7; ++k) {
    p.state.pose(k) = 0.1 * (k + 1);
    p.state.pose_rate(k) = -0.01 * k;
    p.state.pose_accel(k) = 1e-3 * k * k;
  }
  p.state.energy_index = 0.85;
  p.state.theta_hat = 2.5;
  p.state.regressor = 0.3;
  p.state.inertia_pinv_norm = 7.0;
  p.has_force = force;
  for (std::size_t k = 0; k < p.force.size(); ++k) {
    p.force[k] = 0.01 * static_cast<double>(k);
  }
  return p;
}

TEST(AgentPacket, Crc32MatchesTheIeeeCheckValue) {
  // The standard check value of CRC-32/ISO-HDLC for "123456789".
  const std::array<std::uint8_t, 9> s{'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  EXPECT_EQ(crc32(s), 0xCBF43926U);
}

TEST(AgentPacket, RoundTripWithAndWithoutForceParameters) {
  for (bool force : {false, true}) {
    std::array<std::uint8_t, kAgentPacketMaxBytes> buf{};
    const AgentPacket p = sample(force);
    const std::size_t n = encode_agent_packet(p, buf);
    EXPECT_EQ(n, force ? kAgentPacketMaxBytes : kAgentPacketBytes);
    const DecodedPacket d = decode_agent_packet(std::span<const std::uint8_t>(buf.data(), n));
    ASSERT_EQ(d.error, PacketError::kNone);
    EXPECT_EQ(d.packet.sender, 3);
    EXPECT_EQ(d.packet.sequence, 0xFFFFFFF0U);
    EXPECT_EQ(d.packet.sent, p.sent);
    EXPECT_EQ(d.packet.state.pose, p.state.pose);  // bit-exact float64
    EXPECT_EQ(d.packet.state.pose_accel, p.state.pose_accel);
    EXPECT_EQ(d.packet.state.energy_index, 0.85);
    EXPECT_EQ(d.packet.has_force, force);
    if (force) {
      EXPECT_EQ(d.packet.force[26], 0.26);
    }
  }
}

TEST(AgentPacket, RejectsEveryKindOfDamage) {
  std::array<std::uint8_t, kAgentPacketMaxBytes> buf{};
  const std::size_t n = encode_agent_packet(sample(false), buf);
  const auto decode = [&](std::array<std::uint8_t, kAgentPacketMaxBytes> b, std::size_t len) {
    return decode_agent_packet(std::span<const std::uint8_t>(b.data(), len)).error;
  };
  EXPECT_EQ(decode(buf, n - 1), PacketError::kTooShort);
  auto b = buf;
  b[0] = 'X';
  EXPECT_EQ(decode(b, n), PacketError::kBadMagic);
  b = buf;
  b[2] = 2;
  EXPECT_EQ(decode(b, n), PacketError::kUnknownVersion);
  b = buf;
  b[3] = 0x02;
  EXPECT_EQ(decode(b, n), PacketError::kUnknownFlags);
  b = buf;
  b[3] = kFlagForce;  // says force parameters follow, but the packet is short
  EXPECT_EQ(decode(b, n), PacketError::kLengthMismatch);
  EXPECT_EQ(decode(buf, n + 1), PacketError::kLengthMismatch);
  b = buf;
  b[100] ^= 0x01;  // one flipped bit in the payload
  EXPECT_EQ(decode(b, n), PacketError::kBadChecksum);
  AgentPacket nan = sample(false);
  nan.state.pose_rate(2) = std::numeric_limits<double>::quiet_NaN();
  const std::size_t m = encode_agent_packet(nan, b);
  EXPECT_EQ(decode(b, m), PacketError::kNonFinite);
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
