// One directed network channel j -> i of the SIL: packets sent at the agent's rate get a
// delay from the channel's DelayProcess and may be dropped by its Gilbert-Elliott chain;
// in-flight packets wait in a bounded queue ordered by arrival time (a full queue drops and
// counts the packet: the SIL is never more forgiving than a real stack). HoldLastReceiver is
// the receiver buffer of Fig. 3.6: it keeps the packet with the newest sender time stamp, so
// a lost packet shows up as extra delay (3.32)-(3.34) and a late, out-of-order packet is
// ignored.
#pragma once

#include "firmware/math/types.hpp"
#include "sil/common/time.hpp"
#include "sil/net/delay_model.hpp"
#include "sil/net/gilbert_elliott.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace antsm::sil {

template <typename Payload>
struct Packet {
  std::uint32_t seq = 0;
  TimeNs sent = 0;
  Payload payload{};
};

struct ChannelStats {
  std::uint64_t sent = 0;
  std::uint64_t lost = 0;
  std::uint64_t overflowed = 0;
  std::uint64_t delivered = 0;
  std::uint64_t bursts = 0;  // maximal runs of consecutive losses
  std::uint64_t longest_burst = 0;
  double delay_sum_s = 0.0;
  double delay_min_s = 0.0;
  double delay_max_s = 0.0;

  double loss_rate() const {
    return sent > 0 ? static_cast<double>(lost) / static_cast<double>(sent) : 0.0;
  }
  double mean_burst() const {
    return bursts > 0 ? static_cast<double>(lost) / static_cast<double>(bursts) : 0.0;
  }
  double mean_delay_s() const {
    const auto n = sent - lost - overflowed;
    return n > 0 ? delay_sum_s / static_cast<double>(n) : 0.0;
  }
};

template <typename Payload>
class HoldLastReceiver {
 public:
  void accept(const Packet<Payload>& p) {
    if (has_ && p.sent <= latest_.sent) {
      ++stale_;  // out of order: an older sample than the one already held
      return;
    }
    latest_ = p;
    has_ = true;
    ++accepted_;
  }
  bool has_value() const { return has_; }
  const Packet<Payload>& latest() const { return latest_; }
  // Equivalent delay (3.34) of the held value: now minus its sender time stamp.
  TimeNs age(TimeNs now) const { return now - latest_.sent; }
  std::uint64_t accepted() const { return accepted_; }
  std::uint64_t stale() const { return stale_; }

 private:
  Packet<Payload> latest_{};
  bool has_ = false;
  std::uint64_t accepted_ = 0;
  std::uint64_t stale_ = 0;
};

enum class SendResult : std::uint8_t { kQueued, kLost, kOverflow };

template <typename Payload>
class Channel {
 public:
  // capacity: most packets in flight at once; size it from the largest delay.
  Channel(const DelaySpec& delay, const GilbertElliottSpec& loss, std::uint64_t seed,
          std::size_t capacity)
      : delay_(delay, stream_seed(seed, 1)),
        loss_(loss, stream_seed(seed, 2)),
        capacity_(capacity),
        ring_(capacity) {}

  SendResult send(TimeNs now, const Payload& payload) {
    ++stats_.sent;
    const bool lost = loss_.next_lost();
    if (lost) {
      ++stats_.lost;
      if (!in_burst_) {
        ++stats_.bursts;
        burst_ = 0;
      }
      in_burst_ = true;
      ++burst_;
      stats_.longest_burst = std::max(stats_.longest_burst, burst_);
      ++seq_;
      return SendResult::kLost;
    }
    in_burst_ = false;
    const double d = delay_.sample(to_seconds(now));
    if (count_ >= capacity_) {
      ++stats_.overflowed;
      ++seq_;
      return SendResult::kOverflow;
    }
    const bool first = stats_.sent - stats_.lost - stats_.overflowed == 1;
    stats_.delay_sum_s += d;
    stats_.delay_min_s = first ? d : std::min(stats_.delay_min_s, d);
    stats_.delay_max_s = first ? d : std::max(stats_.delay_max_s, d);
    const TimeNs arrive = now + to_ns(d);
    // Insert keeping arrival order (a later packet that arrives at the same time stays
    // behind); delays vary little, so this is at or near the back of the ring.
    std::size_t pos = count_;
    while (pos > 0 && at(pos - 1).arrive > arrive) {
      --pos;
    }
    for (std::size_t k = count_; k > pos; --k) {
      at(k) = at(k - 1);
    }
    at(pos) = InFlight{arrive, Packet<Payload>{seq_++, now, payload}};
    ++count_;
    return SendResult::kQueued;
  }

  template <typename Receiver>
  void deliver(TimeNs now, Receiver& receiver) {
    while (count_ > 0 && ring_[head_].arrive <= now) {
      receiver.accept(ring_[head_].packet);
      head_ = head_ + 1 == capacity_ ? 0 : head_ + 1;
      --count_;
      ++stats_.delivered;
    }
  }

  const ChannelStats& stats() const { return stats_; }
  bool in_bad_state() const { return loss_.bad(); }
  std::size_t in_flight() const { return count_; }

 private:
  struct InFlight {
    TimeNs arrive = 0;
    Packet<Payload> packet;
  };

  DelayProcess delay_;
  GilbertElliott loss_;
  // The k-th packet in flight, in arrival order (k < capacity_).
  InFlight& at(std::size_t k) {
    const std::size_t i = head_ + k;
    return ring_[i >= capacity_ ? i - capacity_ : i];
  }

  std::size_t capacity_;
  std::vector<InFlight> ring_;  // fixed at construction: capacity_ slots
  std::size_t head_ = 0;
  std::size_t count_ = 0;
  ChannelStats stats_;
  std::uint32_t seq_ = 0;
  std::uint64_t burst_ = 0;
  bool in_burst_ = false;
};

}  // namespace antsm::sil
