#include "firmware/protocol/heartbeat.hpp"
#include "firmware/protocol/nmt.hpp"

#include <gtest/gtest.h>

namespace antsm::protocol {
namespace test_nmt_local {

TEST(Nmt, BootsIntoPreOperationalWithABootUpMessage) {
  NmtSlave n(0x11);
  EXPECT_EQ(n.state(), NmtState::kInitialising);
  const CanFrame b = n.boot();
  EXPECT_EQ(b.id, 0x711U);
  EXPECT_EQ(b.dlc, 1);
  EXPECT_EQ(b.data[0], 0x00);
  EXPECT_EQ(n.state(), NmtState::kPreOperational);
  EXPECT_TRUE(n.sdo_allowed());
  EXPECT_FALSE(n.pdo_allowed());
}

TEST(Nmt, CommandsAddressedToTheNodeOrToAll) {
  NmtSlave n(0x11);
  n.boot();
  EXPECT_EQ(n.on_frame(nmt_command_frame(NmtCommand::kStart, 0x12)), NmtResult::kOtherNode);
  EXPECT_EQ(n.state(), NmtState::kPreOperational);
  EXPECT_EQ(n.on_frame(nmt_command_frame(NmtCommand::kStart, 0x11)), NmtResult::kApplied);
  EXPECT_EQ(n.state(), NmtState::kOperational);
  EXPECT_TRUE(n.pdo_allowed());
  EXPECT_EQ(n.on_frame(nmt_command_frame(NmtCommand::kStop, 0)), NmtResult::kApplied);
  EXPECT_EQ(n.state(), NmtState::kStopped);
  EXPECT_FALSE(n.sdo_allowed());
  EXPECT_EQ(n.on_frame(nmt_command_frame(NmtCommand::kEnterPreOperational, 0)),
            NmtResult::kApplied);
  EXPECT_EQ(n.state(), NmtState::kPreOperational);
  EXPECT_EQ(n.on_frame(nmt_command_frame(NmtCommand::kResetNode, 0x11)),
            NmtResult::kResetNodeRequested);
  EXPECT_EQ(n.state(), NmtState::kInitialising);
  n.boot();
  EXPECT_EQ(n.boots(), 2U);
  EXPECT_EQ(n.on_frame(nmt_command_frame(NmtCommand::kResetCommunication, 0)),
            NmtResult::kResetCommRequested);
}

TEST(Nmt, MalformedCommandsAreRejectedAndCounted) {
  NmtSlave n(5);
  n.boot();
  CanFrame f = nmt_command_frame(NmtCommand::kStart, 5);
  f.dlc = 1;
  EXPECT_EQ(n.on_frame(f), NmtResult::kRejected);
  f = nmt_command_frame(NmtCommand::kStart, 5);
  f.data[0] = 0x03;  // no such command specifier
  EXPECT_EQ(n.on_frame(f), NmtResult::kRejected);
  EXPECT_EQ(n.rejected(), 2U);
  EXPECT_EQ(n.state(), NmtState::kPreOperational);
  CanFrame other;
  other.id = 0x080;
  EXPECT_EQ(n.on_frame(other), NmtResult::kNotNmt);
}

TEST(Heartbeat, DecodesOnlyValidHeartbeats) {
  const auto h = decode_heartbeat(heartbeat_frame(0x12, NmtState::kOperational));
  ASSERT_TRUE(h.has_value());
  EXPECT_EQ(h->node, 0x12);
  EXPECT_EQ(h->state, NmtState::kOperational);
  CanFrame bad = heartbeat_frame(0x12, NmtState::kOperational);
  bad.data[0] = 0x85;  // toggle bit of node guarding: not a heartbeat
  EXPECT_FALSE(decode_heartbeat(bad).has_value());
  bad = heartbeat_frame(0x12, NmtState::kOperational);
  bad.dlc = 2;
  EXPECT_FALSE(decode_heartbeat(bad).has_value());
}

TEST(Heartbeat, ProducerEveryPeriod) {
  HeartbeatProducer p;
  EXPECT_FALSE(p.due(0));  // 0x1017 = 0: off
  p.set_period_ms(100);
  EXPECT_TRUE(p.due(0));
  EXPECT_FALSE(p.due(99 * kNsPerMs));
  EXPECT_TRUE(p.due(100 * kNsPerMs));
  EXPECT_FALSE(p.due(150 * kNsPerMs));
}

TEST(Heartbeat, ConsumerWaitsThenWatchesAndReportsLossAndReboot) {
  HeartbeatConsumer<4> c;
  EXPECT_TRUE(c.configure(0, (0x11U << 16U) | 150U));
  EXPECT_FALSE(c.configure(1, (0x11U << 16U) | 200U));  // one entry per node
  EXPECT_FALSE(c.configure(1, (0x80U << 16U) | 200U));  // not a node-ID
  EXPECT_EQ(c.entry(0), (0x11U << 16U) | 150U);
  EXPECT_EQ(c.status(0x11), PeerStatus::kWaiting);
  EXPECT_EQ(c.status(0x12), PeerStatus::kUnmonitored);
  EXPECT_FALSE(c.check(10'000 * kNsPerMs));  // no heartbeat yet: nothing to lose
  c.on_heartbeat({0x11, NmtState::kPreOperational}, 0);
  EXPECT_EQ(c.status(0x11), PeerStatus::kAlive);
  EXPECT_FALSE(c.check(150 * kNsPerMs));
  EXPECT_TRUE(c.check(151 * kNsPerMs));
  EXPECT_EQ(c.status(0x11), PeerStatus::kLost);
  EXPECT_FALSE(c.check(300 * kNsPerMs));  // reported once
  const PeerEvent ev = c.on_heartbeat({0x11, NmtState::kInitialising}, 310 * kNsPerMs);
  EXPECT_TRUE(ev.rebooted);
  EXPECT_EQ(c.status(0x11), PeerStatus::kAlive);
  EXPECT_EQ(c.last_state(0x11), NmtState::kInitialising);
}

}  // namespace test_nmt_local
}  // namespace antsm::protocol
