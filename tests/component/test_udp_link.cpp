// The UDP agent link on this host's loopback interface: agent packets arrive byte for byte,
// nothing blocks, oversize datagrams are refused on both ends, bad endpoints give errors that
// name them, and a valid packet re-sent from another source address is rejected.
#include "firmware/protocol/agent_inbox.hpp"
#include "firmware/protocol/agent_messages.hpp"
#include "firmware/protocol/agent_packet.hpp"
#include "hal/sodium/sodium_mac.hpp"
#include "hal/udp/udp_link.hpp"

#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <string>
#include <thread>
#include <vector>

namespace antsm::hal::udp {
namespace {

static_assert(hal::AgentLink<Link>);

std::unique_ptr<Link> open_or_fail(const LinkOptions& o) {
  auto r = open_link(o);
  EXPECT_TRUE(r) << r.error;
  return std::move(r.link);
}

LinkOptions sending_to(std::uint16_t port) {
  LinkOptions o;
  o.peers.push_back(Endpoint{"127.0.0.1", port});
  return o;
}

LinkOptions bound_to(const std::string& address, std::uint16_t port) {
  LinkOptions o;
  o.local.address = address;
  o.local.port = port;
  return o;
}

protocol::LinkAuth test_auth() {
  protocol::LinkKey k{};
  k.fill(0x3C);
  return hal::sodium::link_auth(k);
}

bool receive_within(Link& l, Datagram& d) {
  for (int k = 0; k < 200; ++k) {
    if (l.receive(d)) {
      return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return false;
}

TEST(UdpLink, AgentPacketArrivesByteForByte) {
  auto rx = open_or_fail(LinkOptions{});
  ASSERT_NE(rx, nullptr);
  auto tx = open_or_fail(sending_to(rx->local_port()));
  ASSERT_NE(tx, nullptr);
  Datagram d;
  EXPECT_FALSE(rx->receive(d));  // empty: returns at once
  protocol::StateMessage m;
  m.state.energy_index = 0.25;
  std::array<std::uint8_t, protocol::kAgentPacketMaxBytes> buf{};
  ASSERT_TRUE(hal::sodium::initialise());
  const std::size_t n = protocol::encode_agent_message(
      protocol::AgentHeader{protocol::AgentMessageType::kState, 3, 0, 1, 41, 123'456'789}, m,
      test_auth(), buf);
  ASSERT_EQ(tx->send(std::span<const std::uint8_t>(buf.data(), n)), LinkSendResult::kQueued);
  ASSERT_TRUE(receive_within(*rx, d));
  ASSERT_EQ(d.size, n);
  EXPECT_TRUE(
      std::equal(buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n), d.bytes.begin()));
  EXPECT_GT(d.timestamp_ns, 0);
  protocol::AgentHeader h;
  protocol::StateMessage got;
  EXPECT_EQ(protocol::decode_agent_message(std::span<const std::uint8_t>(d.bytes.data(), d.size),
                                           test_auth(), h, got),
            protocol::PacketError::kNone);
  EXPECT_TRUE(d.source.known);
  EXPECT_EQ(d.source.ipv4, 0x7F000001U);
  EXPECT_EQ(d.source.port, tx->local_port());
  EXPECT_EQ(h.sequence, 41U);
  EXPECT_EQ(got.state.energy_index, 0.25);
  EXPECT_EQ(rx->counters().received, 1U);
}

TEST(UdpLink, OversizeDatagramsAreRefusedAndDroppedNeverTruncated) {
  auto rx = open_or_fail(LinkOptions{});
  ASSERT_NE(rx, nullptr);
  auto tx = open_or_fail(sending_to(rx->local_port()));
  ASSERT_NE(tx, nullptr);
  const std::vector<std::uint8_t> big(kMaxDatagramBytes + 1, 0xAB);
  EXPECT_EQ(tx->send(big), LinkSendResult::kTooLong);
  // A foreign sender's oversize datagram: dropped and counted by the receiver.
  const int raw = ::socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(raw, 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(rx->local_port());
  inet_pton(AF_INET, "127.0.0.1", &to.sin_addr);
  // NOLINTNEXTLINE(cppcoreguidelines-pro-type-reinterpret-cast): sendto() takes a sockaddr
  ASSERT_EQ(
      ::sendto(raw, big.data(), big.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to),
      static_cast<ssize_t>(big.size()));
  ::close(raw);
  Datagram d;
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_FALSE(rx->receive(d));
  EXPECT_EQ(rx->counters().truncated, 1U);
}

// The sender is bound to its key and to its configured address: the same authentic bytes,
// captured and re-sent by another process (another source port), are rejected.
TEST(UdpLink, AForgedDatagramFromAnotherSourceAddressIsRejected) {
  ASSERT_TRUE(hal::sodium::initialise());
  auto rx = open_or_fail(bound_to("127.0.0.1", 0));
  ASSERT_NE(rx, nullptr);
  auto sender = open_or_fail(sending_to(rx->local_port()));
  auto attacker = open_or_fail(sending_to(rx->local_port()));
  ASSERT_NE(sender, nullptr);
  ASSERT_NE(attacker, nullptr);
  protocol::InboxPolicy policy;
  policy.auth = test_auth();
  policy.receiver = 0;
  const auto from = source_of(Endpoint{"127.0.0.1", sender->local_port()});
  ASSERT_TRUE(from.has_value());
  policy.source = *from;
  protocol::AgentInbox<protocol::StateMessage> inbox(3, policy);
  protocol::AgentOutbox out(3);
  std::array<std::uint8_t, protocol::kAgentPacketMaxBytes> buf{};
  const std::size_t n =
      out.encode(1'000, protocol::StateMessage{}, protocol::OutLink{0, test_auth()}, buf);
  const std::span<const std::uint8_t> bytes(buf.data(), n);
  ASSERT_EQ(attacker->send(bytes), LinkSendResult::kQueued);  // first: the copy
  Datagram d;
  ASSERT_TRUE(receive_within(*rx, d));
  EXPECT_EQ(inbox.accept(d, 2'000), protocol::InboxResult::kRejected);
  EXPECT_EQ(
      inbox.counters().by_error[static_cast<std::size_t>(protocol::PacketError::kWrongSource)], 1U);
  ASSERT_EQ(sender->send(bytes), LinkSendResult::kQueued);
  ASSERT_TRUE(receive_within(*rx, d));
  EXPECT_EQ(inbox.accept(d, 2'000), protocol::InboxResult::kAccepted);
}

TEST(UdpLink, BadEndpointsAreClearErrors) {
  auto bad = open_link(bound_to("not-an-address", 0));
  EXPECT_FALSE(bad);
  EXPECT_NE(bad.error.find("not-an-address"), std::string::npos) << bad.error;
  auto peer = open_link(sending_to(0));
  EXPECT_FALSE(peer);
  EXPECT_NE(peer.error.find("127.0.0.1:0"), std::string::npos) << peer.error;
  auto first = open_or_fail(LinkOptions{});
  ASSERT_NE(first, nullptr);
  auto taken = open_link(bound_to("127.0.0.1", first->local_port()));
  EXPECT_FALSE(taken);
  EXPECT_NE(taken.error.find(std::to_string(first->local_port())), std::string::npos)
      << taken.error;
}

}  // namespace
}  // namespace antsm::hal::udp
