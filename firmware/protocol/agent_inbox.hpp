// The receiving end of one authenticated agent link (sender -> this receiver): decodes every
// datagram that arrives for it, rejects and counts by reason what is not authentic, not for
// it, replayed, not fresh or not plausible, and holds the message with the newest sender time
// stamp. That is the receiver buffer of Fig. 3.6: a lost packet shows up as extra delay
// (3.32)-(3.34), a late, out-of-order one is counted and ignored. A control law reads latest()
// and its time stamp; age(now) is the equivalent delay (3.34).
//
// Checks after the decoder's (agent_packet.hpp), in order: the datagram's source address
// (where the transport has one), sender field (the key identifies the sender; the field must
// agree), receiver field, session start, freshness, replay window, plausibility.
// Session and restarts (docs: firmware/protocol/README.md): the sender's epoch grows on each
// of its restarts, so its counter (epoch, sequence) only grows; the receiver accepts nothing
// sent before its own session began (session_start_ns, its clock at boot), so a packet
// captured before a receiver restart is rejected (kBeforeSession) although the restarted
// receiver's replay window is empty. This assumes the agents' clocks are synchronised to
// within max_lead_ns, which the time-stamped delay measurement (3.32)-(3.34) assumes anyway.
//
// Silence: with silence_timeout_ns > 0, a sender heard from before and not since for longer
// than that is silent(now); the reaction is kHold (the law keeps using the last state, as the
// thesis's buffer does) or kDrop (usable(now) turns false: the law drops the term, as before
// the first packet).
#pragma once

#include "firmware/protocol/agent_packet.hpp"
#include "firmware/protocol/agent_plausibility.hpp"
#include "firmware/protocol/agent_replay.hpp"
#include "hal/agent_link.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>

namespace antsm::protocol {

template <AgentMessage M>
struct Received {
  std::uint32_t sequence = 0;
  TimeNs sent = 0;
  M message{};
};

enum class InboxResult : std::uint8_t { kAccepted, kStale, kRejected };

enum class SilenceReaction : std::uint8_t {
  kHold,  // keep using the last state (its age grows: the law sees the extra delay)
  kDrop,  // stop using it: the law runs as if the neighbour had never been heard
};

struct InboxPolicy {
  LinkAuth auth{};
  std::uint8_t receiver = 0;  // this agent's index
  TimeNs session_start_ns = std::numeric_limits<TimeNs>::min();
  TimeNs max_age_ns = 1'000'000'000;  // freshness: now - sent at most this
  TimeNs max_lead_ns = 50'000'000;    // clock skew: sent - now at most this
  PlausibilityBounds bounds{};
  TimeNs silence_timeout_ns = 0;  // 0: never silent
  SilenceReaction silence = SilenceReaction::kHold;
  hal::DatagramSource source{};  // known: datagrams must come from exactly this address
};

struct InboxCounters {
  std::uint64_t accepted = 0;
  std::uint64_t stale = 0;  // authentic, but older than the message held
  std::uint64_t rejected = 0;
  std::array<std::uint32_t, kPacketErrorKinds> by_error{};  // rejected, by PacketError
};

template <AgentMessage M>
class AgentInbox {
 public:
  AgentInbox() = default;
  explicit AgentInbox(std::uint8_t sender) : sender_(sender) {}
  AgentInbox(std::uint8_t sender, const InboxPolicy& policy) : sender_(sender), policy_(policy) {}

  // Keys and bounds are set at composition time, before the first packet.
  void set_policy(const InboxPolicy& policy) { policy_ = policy; }
  const InboxPolicy& policy() const { return policy_; }

  // A datagram from a transport with addresses: its source is checked first.
  InboxResult accept(const hal::Datagram& d, TimeNs now) {
    if (policy_.source.known && !(d.source == policy_.source)) {
      return reject(PacketError::kWrongSource);
    }
    const std::size_t n = d.size < d.bytes.size() ? d.size : d.bytes.size();
    return accept(std::span<const std::uint8_t>(d.bytes.data(), n), now);
  }

  // now: the receiver's clock when the bytes arrived.
  InboxResult accept(std::span<const std::uint8_t> bytes, TimeNs now) {
    AgentHeader h;
    M body{};
    const PacketError e = check(bytes, now, h, body);
    if (e != PacketError::kNone) {
      return reject(e);
    }
    window_.commit(h.epoch, h.sequence);
    heard_ = true;
    last_heard_ = now;
    if (has_ && h.sent <= latest_.sent) {
      ++counters_.stale;
      return InboxResult::kStale;
    }
    latest_ = Received<M>{h.sequence, h.sent, body};
    has_ = true;
    ++counters_.accepted;
    return InboxResult::kAccepted;
  }

  bool has_value() const { return has_; }
  // Whether the law may use the held state at now (see Silence above).
  bool usable(TimeNs now) const {
    return has_ && !(policy_.silence == SilenceReaction::kDrop && silent(now));
  }
  bool silent(TimeNs now) const {
    return policy_.silence_timeout_ns > 0 && heard_ &&
           now - last_heard_ > policy_.silence_timeout_ns;
  }
  TimeNs last_heard() const { return last_heard_; }
  const Received<M>& latest() const { return latest_; }
  const M& message() const { return latest_.message; }
  TimeNs age(TimeNs now) const { return now - latest_.sent; }
  const InboxCounters& counters() const { return counters_; }
  std::uint8_t sender() const { return sender_; }

 private:
  PacketError check(std::span<const std::uint8_t> bytes, TimeNs now, AgentHeader& h,
                    M& body) const {
    if (const PacketError e = decode_agent_message(bytes, policy_.auth, h, body);
        e != PacketError::kNone) {
      return e;
    }
    if (h.sender != sender_) {
      return PacketError::kWrongSender;
    }
    if (h.receiver != policy_.receiver) {
      return PacketError::kWrongReceiver;
    }
    if (h.sent < policy_.session_start_ns) {
      return PacketError::kBeforeSession;
    }
    // Differences in unsigned arithmetic: any two int64 stamps, no overflow.
    const auto ahead = static_cast<std::uint64_t>(h.sent) - static_cast<std::uint64_t>(now);
    if (h.sent > now && ahead > static_cast<std::uint64_t>(policy_.max_lead_ns)) {
      return PacketError::kFromFuture;
    }
    const auto behind = static_cast<std::uint64_t>(now) - static_cast<std::uint64_t>(h.sent);
    if (h.sent < now && behind > static_cast<std::uint64_t>(policy_.max_age_ns)) {
      return PacketError::kNotFresh;
    }
    if (const PacketError e = window_.check(h.epoch, h.sequence); e != PacketError::kNone) {
      return e;
    }
    if (!plausible(body, policy_.bounds)) {
      return PacketError::kImplausible;
    }
    return PacketError::kNone;
  }

  InboxResult reject(PacketError e) {
    ++counters_.rejected;
    ++counters_.by_error[static_cast<std::size_t>(e)];
    return InboxResult::kRejected;
  }

  Received<M> latest_{};
  InboxCounters counters_{};
  ReplayWindow window_{};
  std::uint8_t sender_ = 0;
  InboxPolicy policy_{};
  TimeNs last_heard_ = 0;
  bool has_ = false;
  bool heard_ = false;
};

// One outgoing directed link: the receiver's index and the link's key.
struct OutLink {
  std::uint8_t receiver = 0;
  LinkAuth auth{};
};

// The sending end: numbers the messages of one agent (one counter for all its links; a
// receiver sees gaps, which its window allows) and encodes and signs them per link. epoch:
// this session's, larger than any earlier session's (e.g. a boot counter, or the synchronised
// clock's seconds at start); a wrap of the sequence moves to the next epoch.
class AgentOutbox {
 public:
  AgentOutbox() = default;
  explicit AgentOutbox(std::uint8_t sender, std::uint32_t epoch = 1)
      : sender_(sender), epoch_(epoch) {}

  template <AgentMessage M>
  std::size_t encode(TimeNs now, const M& m, const OutLink& link, std::span<std::uint8_t> out) {
    const AgentHeader h{M::kType, sender_, link.receiver, epoch_, sequence_, now};
    const std::size_t n = encode_agent_message(h, m, link.auth, out);
    if (n > 0) {
      if (sequence_ == std::numeric_limits<std::uint32_t>::max()) {
        ++epoch_;
      }
      ++sequence_;
    }
    return n;
  }
  std::uint8_t sender() const { return sender_; }
  std::uint32_t epoch() const { return epoch_; }
  // Tests: continue numbering from (epoch, sequence).
  void resume_at(std::uint32_t epoch, std::uint32_t sequence) {
    epoch_ = epoch;
    sequence_ = sequence;
  }

 private:
  std::uint8_t sender_ = 0;
  std::uint32_t epoch_ = 1;
  std::uint32_t sequence_ = 0;
};

}  // namespace antsm::protocol
