// Heartbeat producer (object 0x1017, producer heartbeat time in ms, 0 = off) and consumer
// (object 0x1016: up to kMaxConsumed entries of node-ID and consumer heartbeat time in ms)
// of CiA 301 §7.2.8.3.2. The consumer starts monitoring a node when its first heartbeat
// arrives (CiA 301: "the monitoring starts after the reception of the first heartbeat")
// and reports it lost when no heartbeat came within its consumer time; a boot-up from a
// monitored node is reported as well (the node restarted behind the master's back).
#pragma once

#include "firmware/math/types.hpp"
#include "firmware/protocol/nmt.hpp"

#include <array>
#include <cstddef>
#include <cstdint>

namespace antsm::protocol {

inline constexpr TimeNs kNsPerMs = 1'000'000;

class HeartbeatProducer {
 public:
  void set_period_ms(std::uint16_t ms) { period_ms_ = ms; }
  std::uint16_t period_ms() const { return period_ms_; }

  // True when a heartbeat is due at `now` (then the next one is scheduled one period on).
  bool due(TimeNs now) {
    if (period_ms_ == 0) {
      return false;
    }
    if (!started_ || now >= next_) {
      started_ = true;
      next_ = now + static_cast<TimeNs>(period_ms_) * kNsPerMs;
      return true;
    }
    return false;
  }

 private:
  std::uint16_t period_ms_ = 0;
  TimeNs next_ = 0;
  bool started_ = false;
};

enum class PeerStatus : std::uint8_t {
  kUnmonitored,  // no entry
  kWaiting,      // entry configured, first heartbeat not yet received
  kAlive,
  kLost,  // consumer time exceeded since the last heartbeat
};

struct PeerEvent {
  bool lost = false;      // became lost at this check
  bool rebooted = false;  // a boot-up arrived from a monitored node
};

template <std::size_t kMaxConsumed = 8>
class HeartbeatConsumer {
 public:
  // 0x1016 sub-index k+1: bits 16-23 node-ID, bits 0-15 time in ms (0 or node 0: unused).
  bool configure(std::size_t k, std::uint32_t entry) {
    if (k >= kMaxConsumed) {
      return false;
    }
    const auto node = static_cast<std::uint8_t>((entry >> 16U) & 0xFFU);
    const auto ms = static_cast<std::uint16_t>(entry & 0xFFFFU);
    if (node != 0 && !valid_node_id(node)) {
      return false;
    }
    for (std::size_t j = 0; j < kMaxConsumed; ++j) {  // CiA 301: one entry per node
      if (j != k && node != 0 && ms != 0 && peers_[j].node == node && peers_[j].time_ms != 0) {
        return false;
      }
    }
    peers_[k] = Peer{node, ms, 0, NmtState::kInitialising, false, false};
    return true;
  }

  std::uint32_t entry(std::size_t k) const {
    return k < kMaxConsumed
               ? (static_cast<std::uint32_t>(peers_[k].node) << 16U) | peers_[k].time_ms
               : 0U;
  }

  // A heartbeat frame from the bus; returns the event for its node (if monitored).
  PeerEvent on_heartbeat(const Heartbeat& h, TimeNs now) {
    PeerEvent ev;
    for (auto& p : peers_) {
      if (!active(p) || p.node != h.node) {
        continue;
      }
      ev.rebooted = h.state == NmtState::kInitialising && p.seen;
      p.seen = true;
      p.lost = false;
      p.last = now;
      p.state = h.state;
    }
    return ev;
  }

  // Checks the deadlines; returns true if any node became lost at this call.
  bool check(TimeNs now) {
    bool newly_lost = false;
    for (auto& p : peers_) {
      if (!active(p) || !p.seen || p.lost) {
        continue;
      }
      if (now - p.last > static_cast<TimeNs>(p.time_ms) * kNsPerMs) {
        p.lost = true;
        newly_lost = true;
      }
    }
    return newly_lost;
  }

  PeerStatus status(std::uint8_t node) const {
    for (const auto& p : peers_) {
      if (active(p) && p.node == node) {
        return !p.seen ? PeerStatus::kWaiting : (p.lost ? PeerStatus::kLost : PeerStatus::kAlive);
      }
    }
    return PeerStatus::kUnmonitored;
  }

  NmtState last_state(std::uint8_t node) const {
    for (const auto& p : peers_) {
      if (active(p) && p.node == node) {
        return p.state;
      }
    }
    return NmtState::kInitialising;
  }

 private:
  struct Peer {
    std::uint8_t node = 0;
    std::uint16_t time_ms = 0;
    TimeNs last = 0;
    NmtState state = NmtState::kInitialising;
    bool seen = false;
    bool lost = false;
  };
  static bool active(const Peer& p) { return p.node != 0 && p.time_ms != 0; }

  std::array<Peer, kMaxConsumed> peers_{};
};

}  // namespace antsm::protocol
