// The receiver's sliding replay window over one sender's packet counter (epoch, sequence),
// read as one 64-bit number epoch * 2^32 + sequence: a sender's restart (a larger epoch) and
// the wrap of its 32-bit sequence (the outbox then moves to the next epoch) both move the
// counter forward, never back. The window remembers the last kWindow counters below the
// newest accepted one, as IPsec's (RFC 4303 §3.4.3): a packet reordered within it is accepted
// once, a duplicate is kReplayed, anything older kBehindWindow (kOldEpoch when it is from an
// earlier epoch). check() is side-effect free; commit() only after the packet is authentic
// and passed every other check, so a forged number never moves the window.
#pragma once

#include "firmware/protocol/agent_packet.hpp"

#include <cstdint>

namespace antsm::protocol {

class ReplayWindow {
 public:
  static constexpr std::uint64_t kWindow = 64;

  static constexpr std::uint64_t counter(std::uint32_t epoch, std::uint32_t sequence) {
    return (static_cast<std::uint64_t>(epoch) << 32U) | sequence;
  }

  PacketError check(std::uint32_t epoch, std::uint32_t sequence) const {
    const std::uint64_t c = counter(epoch, sequence);
    if (!started_ || c > top_) {
      return PacketError::kNone;
    }
    const std::uint64_t back = top_ - c;
    if (back >= kWindow) {
      return epoch < (top_ >> 32U) ? PacketError::kOldEpoch : PacketError::kBehindWindow;
    }
    return ((bits_ >> back) & 1U) != 0 ? PacketError::kReplayed : PacketError::kNone;
  }

  void commit(std::uint32_t epoch, std::uint32_t sequence) {
    const std::uint64_t c = counter(epoch, sequence);
    if (!started_) {
      started_ = true;
      top_ = c;
      bits_ = 1;
    } else if (c > top_) {
      const std::uint64_t shift = c - top_;
      bits_ = shift >= kWindow ? 1U : ((bits_ << shift) | 1U);
      top_ = c;
    } else if (top_ - c < kWindow) {
      bits_ |= std::uint64_t{1} << (top_ - c);
    }
  }

  bool started() const { return started_; }
  std::uint32_t epoch() const { return static_cast<std::uint32_t>(top_ >> 32U); }

 private:
  std::uint64_t top_ = 0;
  std::uint64_t bits_ = 0;  // bit k: counter top_ - k accepted
  bool started_ = false;
};

}  // namespace antsm::protocol
