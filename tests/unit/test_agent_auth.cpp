// The authenticated agent link's receiver (agent_inbox.hpp, agent_replay.hpp,
// agent_plausibility.hpp): what an attacker on the network can try and what a broken key
// holder can send, each rejected and counted under its own reason.
#include "firmware/protocol/agent_inbox.hpp"
#include "firmware/protocol/agent_messages.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace antsm::protocol {
namespace auth_test {
namespace test_agent_auth_local {

constexpr std::uint8_t kSender = 2;
constexpr std::uint8_t kReceiver = 5;
constexpr TimeNs kMs = 1'000'000;

LinkAuth auth(std::uint8_t fill = 0x21) {
  LinkAuth a;
  for (std::size_t k = 0; k < a.key.size(); ++k) {
    a.key[k] = static_cast<std::uint8_t>(fill + k);
  }
  a.keyed = true;
  return a;
}

InboxPolicy policy() {
  InboxPolicy p;
  p.auth = auth();
  p.receiver = kReceiver;
  p.max_age_ns = 100 * kMs;
  p.max_lead_ns = 5 * kMs;
  return p;
}

StateMessage state(double x = 0.1) {
  StateMessage m;
  m.state.pose(0) = x;
  return m;
}

struct Packet {
  std::vector<std::uint8_t> bytes;
  std::span<const std::uint8_t> view() const { return bytes; }
};

Packet make(std::uint32_t seq, TimeNs sent, std::uint32_t epoch = 1,
            const StateMessage& m = state(), std::uint8_t sender = kSender,
            std::uint8_t receiver = kReceiver, const LinkAuth& a = auth()) {
  Packet p{std::vector<std::uint8_t>(kAgentPacketMaxBytes)};
  const AgentHeader h{AgentMessageType::kState, sender, receiver, epoch, seq, sent};
  p.bytes.resize(encode_agent_message(h, m, a, p.bytes));
  return p;
}

std::uint32_t count(const AgentInbox<StateMessage>& in, PacketError e) {
  return in.counters().by_error[static_cast<std::size_t>(e)];
}

TEST(ReplayWindow, AcceptsInOrderAndReorderedWithinTheWindowOnce) {
  ReplayWindow w;
  for (std::uint32_t s : {10U, 11U, 15U, 12U, 14U}) {
    ASSERT_EQ(w.check(1, s), PacketError::kNone) << s;
    w.commit(1, s);
  }
  EXPECT_EQ(w.check(1, 13), PacketError::kNone);      // still missing: reordered, accepted
  EXPECT_EQ(w.check(1, 12), PacketError::kReplayed);  // duplicates
  EXPECT_EQ(w.check(1, 15), PacketError::kReplayed);
  w.commit(1, 100);
  EXPECT_EQ(w.check(1, 100 - 63), PacketError::kNone);  // the window's far edge
  EXPECT_EQ(w.check(1, 100 - 64), PacketError::kBehindWindow);
  EXPECT_EQ(w.check(1, 13), PacketError::kBehindWindow);
}

TEST(ReplayWindow, TheSequenceWrapMovesIntoTheNextEpochAndStaysInTheWindow) {
  ReplayWindow w;
  w.commit(4, 0xFFFFFFFEU);
  w.commit(5, 0);  // the sender's wrap: (4, 2^32 - 1) is still missing and one step behind
  EXPECT_EQ(w.check(4, 0xFFFFFFFFU), PacketError::kNone);
  w.commit(4, 0xFFFFFFFFU);
  EXPECT_EQ(w.check(4, 0xFFFFFFFFU), PacketError::kReplayed);
  EXPECT_EQ(w.check(5, 0), PacketError::kReplayed);
  EXPECT_EQ(w.check(5, 1), PacketError::kNone);
  w.commit(5, 1000);
  EXPECT_EQ(w.check(4, 0xFFFFFFFFU), PacketError::kOldEpoch);
}

TEST(AgentAuth, ASenderRestartWithALargerEpochIsHeardAndItsOldSessionIsNot) {
  AgentInbox<StateMessage> in(kSender, policy());
  const TimeNs now = 1000 * kMs;
  EXPECT_EQ(in.accept(make(500, now - 2 * kMs, 3).view(), now), InboxResult::kAccepted);
  // Restarted: sequence from 0 again, epoch 4. Without epochs the window would refuse it.
  EXPECT_EQ(in.accept(make(0, now - kMs, 4).view(), now), InboxResult::kAccepted);
  EXPECT_EQ(in.accept(make(501, now, 3).view(), now), InboxResult::kRejected);
  EXPECT_EQ(count(in, PacketError::kOldEpoch), 1U);
}

TEST(AgentAuth, AForgedFarFutureSequenceNumberNeitherPassesNorLocksTheSenderOut) {
  AgentInbox<StateMessage> in(kSender, policy());
  const TimeNs now = 1000 * kMs;
  ASSERT_EQ(in.accept(make(1, now, 1).view(), now), InboxResult::kAccepted);
  Packet forged = make(0xFFFFFF00U, now + kMs, 0xFFFFFFFFU, state(), kSender, kReceiver,
                       auth(0x77));  // without the link's key
  EXPECT_EQ(in.accept(forged.view(), now + kMs), InboxResult::kRejected);
  EXPECT_EQ(count(in, PacketError::kBadTag), 1U);
  EXPECT_EQ(in.accept(make(2, now + 2 * kMs, 1).view(), now + 2 * kMs), InboxResult::kAccepted);
}

// The attack of the issue: capture, restart the receiver, replay. The restarted receiver's
// window is empty, but its session began after the capture was sent.
TEST(AgentAuth, PacketsCapturedBeforeAReceiverRestartAreRejectedAfterIt) {
  std::vector<Packet> captured;
  AgentInbox<StateMessage> before(kSender, policy());
  for (std::uint32_t k = 0; k < 10; ++k) {
    const TimeNs t = 5000 * kMs + static_cast<TimeNs>(k) * kMs;
    captured.push_back(make(k, t, 1));
    ASSERT_EQ(before.accept(captured.back().view(), t + kMs), InboxResult::kAccepted);
  }
  const TimeNs restarted = 5010 * kMs + kMs;  // reboot right after the last capture
  InboxPolicy p = policy();
  p.session_start_ns = restarted;
  AgentInbox<StateMessage> after(kSender, p);
  for (const Packet& c : captured) {  // replayed at once, within the freshness bound
    EXPECT_EQ(after.accept(c.view(), restarted + kMs), InboxResult::kRejected);
  }
  EXPECT_EQ(count(after, PacketError::kBeforeSession), 10U);
  EXPECT_FALSE(after.has_value());
  // The real sender goes on (same epoch, next numbers) and is heard.
  EXPECT_EQ(after.accept(make(10, restarted + 2 * kMs, 1).view(), restarted + 3 * kMs),
            InboxResult::kAccepted);
}

TEST(AgentAuth, ReplayedPacketsAreRejectedWithinTheWindowAndTheFreshnessBoundAfterIt) {
  AgentInbox<StateMessage> in(kSender, policy());
  const Packet p = make(7, 100 * kMs);
  EXPECT_EQ(in.accept(p.view(), 101 * kMs), InboxResult::kAccepted);
  EXPECT_EQ(in.accept(p.view(), 102 * kMs), InboxResult::kRejected);
  EXPECT_EQ(count(in, PacketError::kReplayed), 1U);
  EXPECT_EQ(in.accept(p.view(), 201 * kMs), InboxResult::kRejected);  // 101 ms old
  EXPECT_EQ(count(in, PacketError::kNotFresh), 1U);
}

TEST(AgentAuth, FreshnessBoundsTheSenderTimeStampOnBothSides) {
  AgentInbox<StateMessage> in(kSender, policy());
  const TimeNs now = 1000 * kMs;
  EXPECT_EQ(in.accept(make(1, now - 100 * kMs).view(), now), InboxResult::kAccepted);  // edge
  EXPECT_EQ(in.accept(make(2, now - 100 * kMs - 1).view(), now), InboxResult::kRejected);
  EXPECT_EQ(in.accept(make(3, now + 5 * kMs).view(), now), InboxResult::kAccepted);  // skew
  EXPECT_EQ(in.accept(make(4, now + 5 * kMs + 1).view(), now), InboxResult::kRejected);
  EXPECT_EQ(count(in, PacketError::kNotFresh), 1U);
  EXPECT_EQ(count(in, PacketError::kFromFuture), 1U);
  // Extreme stamps neither overflow nor pass.
  EXPECT_EQ(in.accept(make(5, std::numeric_limits<TimeNs>::max()).view(), now),
            InboxResult::kRejected);
  EXPECT_EQ(in.accept(make(6, std::numeric_limits<TimeNs>::min()).view(), now),
            InboxResult::kRejected);
  EXPECT_EQ(count(in, PacketError::kFromFuture), 2U);
  EXPECT_EQ(count(in, PacketError::kNotFresh), 2U);
}

TEST(AgentAuth, StatesOutsideThePlausibilityBoundsAreRejected) {
  AgentInbox<StateMessage> in(kSender, policy());
  const TimeNs now = 1000 * kMs;
  StateMessage far = state(10.5);  // position 10.5 m > 10 m
  EXPECT_EQ(in.accept(make(1, now, 1, far).view(), now), InboxResult::kRejected);
  StateMessage fast = state();
  fast.state.pose_rate(1) = -101.0;
  EXPECT_EQ(in.accept(make(2, now, 1, fast).view(), now), InboxResult::kRejected);
  StateMessage bad_quaternion = state();
  bad_quaternion.state.pose(3) = 3.0;
  EXPECT_EQ(in.accept(make(3, now, 1, bad_quaternion).view(), now), InboxResult::kRejected);
  EXPECT_EQ(count(in, PacketError::kImplausible), 3U);
  EXPECT_EQ(in.accept(make(4, now, 1, state(9.9)).view(), now), InboxResult::kAccepted);
  // A rejected packet did not consume its sequence number.
  EXPECT_EQ(in.accept(make(1, now + 1, 1).view(), now), InboxResult::kAccepted);
}

TEST(AgentAuth, TheKeyIdentifiesTheSenderAndTheReceiver) {
  AgentInbox<StateMessage> in(kSender, policy());
  const TimeNs now = 1000 * kMs;
  // A key holder claiming to be another agent, or a packet of this key for another receiver.
  EXPECT_EQ(in.accept(make(1, now, 1, state(), 3).view(), now), InboxResult::kRejected);
  EXPECT_EQ(in.accept(make(2, now, 1, state(), kSender, 6).view(), now), InboxResult::kRejected);
  // Another link's key (the right fields, made by agent 3 with its own key).
  EXPECT_EQ(in.accept(make(3, now, 1, state(), kSender, kReceiver, auth(0x40)).view(), now),
            InboxResult::kRejected);
  EXPECT_EQ(count(in, PacketError::kWrongSender), 1U);
  EXPECT_EQ(count(in, PacketError::kWrongReceiver), 1U);
  EXPECT_EQ(count(in, PacketError::kBadTag), 1U);
  AgentInbox<StateMessage> keyless(kSender);
  EXPECT_EQ(keyless.accept(make(4, now).view(), now), InboxResult::kRejected);
  EXPECT_EQ(keyless.counters().by_error[static_cast<std::size_t>(PacketError::kNoKey)], 1U);
}

// Every single-bit flip anywhere in the packet is rejected, whatever byte it hits.
TEST(AgentAuth, ABitFlipInAnyByteIsRejected) {
  const TimeNs now = 1000 * kMs;
  const Packet good = make(9, now);
  for (std::size_t at = 0; at < good.bytes.size(); ++at) {
    for (unsigned bit = 0; bit < 8; ++bit) {
      AgentInbox<StateMessage> in(kSender, policy());
      Packet p = good;
      p.bytes[at] ^= static_cast<std::uint8_t>(1U << bit);
      ASSERT_EQ(in.accept(p.view(), now), InboxResult::kRejected)
          << "byte " << at << " bit " << bit;
      ASSERT_FALSE(in.has_value());
    }
  }
  AgentInbox<StateMessage> in(kSender, policy());
  EXPECT_EQ(in.accept(good.view(), now), InboxResult::kAccepted);
}

TEST(AgentAuth, ADatagramFromAnotherSourceAddressIsRejected) {
  InboxPolicy p = policy();
  p.source = hal::DatagramSource{0x7F000001U, 40000, true};
  AgentInbox<StateMessage> in(kSender, p);
  const TimeNs now = 1000 * kMs;
  const Packet good = make(1, now);
  hal::Datagram d;
  std::copy(good.bytes.begin(), good.bytes.end(), d.bytes.begin());
  d.size = good.bytes.size();
  d.source = hal::DatagramSource{0x7F000001U, 40001, true};
  EXPECT_EQ(in.accept(d, now), InboxResult::kRejected);
  EXPECT_EQ(count(in, PacketError::kWrongSource), 1U);
  d.source.port = 40000;
  EXPECT_EQ(in.accept(d, now), InboxResult::kAccepted);
}

TEST(AgentAuth, ASilentNeighbourIsHeldOrDroppedPerPolicyAndUsableAgainWhenHeard) {
  for (const SilenceReaction r : {SilenceReaction::kHold, SilenceReaction::kDrop}) {
    InboxPolicy p = policy();
    p.silence_timeout_ns = 50 * kMs;
    p.silence = r;
    AgentInbox<StateMessage> in(kSender, p);
    EXPECT_FALSE(in.usable(0));
    EXPECT_FALSE(in.silent(10 * kMs));  // never heard: not "silent", just not there yet
    ASSERT_EQ(in.accept(make(1, 10 * kMs).view(), 11 * kMs), InboxResult::kAccepted);
    EXPECT_TRUE(in.usable(61 * kMs));
    EXPECT_FALSE(in.silent(61 * kMs));  // exactly T after: not yet
    EXPECT_TRUE(in.silent(61 * kMs + 1));
    EXPECT_EQ(in.usable(61 * kMs + 1), r == SilenceReaction::kHold);
    ASSERT_EQ(in.accept(make(2, 80 * kMs).view(), 81 * kMs), InboxResult::kAccepted);
    EXPECT_FALSE(in.silent(82 * kMs));
    EXPECT_TRUE(in.usable(82 * kMs));
  }
}

}  // namespace test_agent_auth_local
}  // namespace auth_test
}  // namespace antsm::protocol
