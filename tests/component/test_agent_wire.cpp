// The simulated network carries encoded agent packets: a state survives the trip bit for
// bit, and a packet damaged in transit is counted and never reaches the law.
#include "sil/net/agent_wire.hpp"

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

TEST(AgentWire, StateCrossesTheNetworkBitForBit) {
  protocol::AgentInbox<protocol::StateMessage> held(2);
  InboxDelivery<protocol::StateMessage> rx(held);
  protocol::AgentOutbox out(2);
  const control::AgentState s = sample_state();
  encode_for_wire(out, 1'000'000, message());  // the sender's sequence moves on
  rx.accept(Packet<WireBytes>{0, 5'000'000, encode_for_wire(out, 5'000'000, message())});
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
  protocol::AgentInbox<protocol::StateMessage> held(1);
  InboxDelivery<protocol::StateMessage> rx(held);
  protocol::AgentOutbox out(1);
  protocol::AgentOutbox stranger(5);
  WireBytes w = encode_for_wire(out, 1000, message());
  w.bytes[40] ^= 0x10;  // one bit flipped inside the pose: the CRC-32 catches it
  rx.accept(Packet<WireBytes>{0, 1000, w});
  WireBytes short_packet = encode_for_wire(out, 2000, message());
  short_packet.size = 10;
  rx.accept(Packet<WireBytes>{1, 2000, short_packet});
  rx.accept(Packet<WireBytes>{2, 3000, encode_for_wire(stranger, 3000, message())});
  EXPECT_EQ(held.counters().rejected, 3U);
  EXPECT_EQ(held.counters().by_error[static_cast<std::size_t>(protocol::PacketError::kWrongSender)],
            1U);
  EXPECT_FALSE(held.has_value());
}

}  // namespace
}  // namespace antsm::sil
