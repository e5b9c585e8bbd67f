// The simulated network carries encoded, signed agent packets: a state survives the trip bit
// for bit, and a packet damaged in transit, forged or for another link is counted and never
// reaches the law.
#include "hal/sodium/sodium_mac.hpp"
#include "sil/net/agent_wire.hpp"
#include "sil/net/link_keys.hpp"

#include <gtest/gtest.h>

namespace antsm::sil {
namespace {

control::AgentState sample_state() {
  control::AgentState s;
  s.pose << 0.1, -0.2, 0.3, 0.5, 0.5, 0.5, 0.5;
  s.pose_rate << 1e-3, 2e-3, -3e-3, 0.0, 0.01, 0.0, -0.01;
  s.pose_accel << 0.7, 0.0, -0.7, 0.0, 0.0, 0.1, 0.0;
  s.theta_hat = 1.25;
  s.regressor = 3.5;
  s.inertia_pinv_norm = 42.0;
  s.energy_index = 0.3;
  return s;
}

protocol::StateMessage message() {
  protocol::StateMessage m;
  m.state = sample_state();
  return m;
}

// The SIL's keys for agents 1, 2, 5 from seed 7, with the host MAC.
struct Keys {
  Keyring ring = derived_keyring(7, {1, 2, 5});
  protocol::OutLink out(std::uint8_t from, std::uint8_t to) const {
    return protocol::OutLink{to, hal::sodium::link_auth(*ring.find(from, to))};
  }
  protocol::InboxPolicy in(std::uint8_t from, std::uint8_t to) const {
    protocol::InboxPolicy p;
    p.auth = hal::sodium::link_auth(*ring.find(from, to));
    p.receiver = to;
    return p;
  }
};

TEST(AgentWire, StateCrossesTheNetworkBitForBit) {
  ASSERT_TRUE(hal::sodium::initialise());
  const Keys k;
  protocol::AgentInbox<protocol::StateMessage> held(2, k.in(2, 1));
  InboxDelivery<protocol::StateMessage> rx(held, 6'000'000);
  protocol::AgentOutbox out(2);
  const control::AgentState s = sample_state();
  encode_for_wire(out, 1'000'000, message(), k.out(2, 1));  // the sender's sequence moves on
  rx.accept(
      Packet<WireBytes>{0, 5'000'000, encode_for_wire(out, 5'000'000, message(), k.out(2, 1))});
  ASSERT_TRUE(held.has_value());
  EXPECT_EQ(held.counters().rejected, 0U);
  EXPECT_EQ(held.latest().sent, 5'000'000);
  EXPECT_EQ(held.latest().sequence, 1U);
  EXPECT_EQ(held.message().state.pose, s.pose);
  EXPECT_EQ(held.message().state.pose_rate, s.pose_rate);
  EXPECT_EQ(held.message().state.pose_accel, s.pose_accel);
  EXPECT_EQ(held.message().state.theta_hat, s.theta_hat);
  EXPECT_EQ(held.message().state.energy_index, s.energy_index);
}

TEST(AgentWire, DamagedTruncatedOrForeignPacketsAreCountedAndDropped) {
  ASSERT_TRUE(hal::sodium::initialise());
  const Keys k;
  protocol::AgentInbox<protocol::StateMessage> held(1, k.in(1, 2));
  InboxDelivery<protocol::StateMessage> rx(held, 4000);
  protocol::AgentOutbox out(1);
  protocol::AgentOutbox stranger(5);
  WireBytes w = encode_for_wire(out, 1000, message(), k.out(1, 2));
  w.bytes[40] ^= 0x10;  // one bit flipped inside the pose: the tag catches it
  rx.accept(Packet<WireBytes>{0, 1000, w});
  WireBytes short_packet = encode_for_wire(out, 2000, message(), k.out(1, 2));
  short_packet.size = 10;
  rx.accept(Packet<WireBytes>{1, 2000, short_packet});
  // Agent 5 signs with its own key for 5 -> 2 and claims to be agent 1: the tag fails.
  protocol::AgentOutbox liar(1);
  rx.accept(Packet<WireBytes>{2, 3000, encode_for_wire(liar, 3000, message(), k.out(5, 2))});
  // Agent 5 as itself on agent 1's link.
  rx.accept(Packet<WireBytes>{3, 3000, encode_for_wire(stranger, 3000, message(), k.out(1, 2))});
  // Agent 1's packet for agent 5, replayed towards agent 2.
  rx.accept(Packet<WireBytes>{4, 3000, encode_for_wire(out, 3000, message(), k.out(1, 5))});
  const auto& by = held.counters().by_error;
  EXPECT_EQ(held.counters().rejected, 5U);
  EXPECT_EQ(by[static_cast<std::size_t>(protocol::PacketError::kBadTag)], 3U);
  EXPECT_EQ(by[static_cast<std::size_t>(protocol::PacketError::kTooShort)], 1U);
  EXPECT_EQ(by[static_cast<std::size_t>(protocol::PacketError::kWrongSender)], 1U);
  EXPECT_FALSE(held.has_value());
}

}  // namespace
}  // namespace antsm::sil
