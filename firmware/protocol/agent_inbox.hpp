// The receiving end of one agent link: decodes every datagram that arrives for it, rejects
// and counts what is damaged, of another type or from another sender, and holds the message
// with the newest sender time stamp. That is the receiver buffer of Fig. 3.6: a lost packet
// shows up as extra delay (3.32)-(3.34), a late, out-of-order one is counted and ignored.
// A control law reads latest() and its time stamp; age(now) is the equivalent delay (3.34).
#pragma once

#include "firmware/protocol/agent_packet.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace antsm::protocol {

template <AgentMessage M>
struct Received {
  std::uint32_t sequence = 0;
  TimeNs sent = 0;
  M message{};
};

enum class InboxResult : std::uint8_t { kAccepted, kStale, kRejected };

struct InboxCounters {
  std::uint64_t accepted = 0;
  std::uint64_t stale = 0;  // older than the message held
  std::uint64_t rejected = 0;
  std::array<std::uint32_t, kPacketErrorKinds> by_error{};  // rejected, by PacketError
};

template <AgentMessage M>
class AgentInbox {
 public:
  AgentInbox() = default;
  explicit AgentInbox(std::uint8_t sender) : sender_(sender) {}

  InboxResult accept(std::span<const std::uint8_t> bytes) {
    AgentHeader h;
    M body{};
    PacketError e = decode_agent_message(bytes, h, body);
    if (e == PacketError::kNone && h.sender != sender_) {
      e = PacketError::kWrongSender;
    }
    if (e != PacketError::kNone) {
      ++counters_.rejected;
      ++counters_.by_error[static_cast<std::size_t>(e)];
      return InboxResult::kRejected;
    }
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
  const Received<M>& latest() const { return latest_; }
  const M& message() const { return latest_.message; }
  TimeNs age(TimeNs now) const { return now - latest_.sent; }
  const InboxCounters& counters() const { return counters_; }
  std::uint8_t sender() const { return sender_; }

 private:
  Received<M> latest_{};
  InboxCounters counters_{};
  std::uint8_t sender_ = 0;
  bool has_ = false;
};

// The sending end: numbers the messages of one agent and encodes them with its index.
class AgentOutbox {
 public:
  AgentOutbox() = default;
  explicit AgentOutbox(std::uint8_t sender) : sender_(sender) {}

  template <AgentMessage M>
  std::size_t encode(TimeNs now, const M& m, std::span<std::uint8_t> out) {
    const AgentHeader h{M::kType, sender_, sequence_, now};
    const std::size_t n = encode_agent_message(h, m, out);
    if (n > 0) {
      ++sequence_;
    }
    return n;
  }
  std::uint8_t sender() const { return sender_; }

 private:
  std::uint8_t sender_ = 0;
  std::uint32_t sequence_ = 0;
};

}  // namespace antsm::protocol
