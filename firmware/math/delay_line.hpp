// DelayLine<Value, Capacity>: a fixed-capacity ring of time-stamped samples with the lookup
// x(t - T) the thesis's feedback signals need: self-delays x_i(t - T) in (4.4)-(4.7), (5.3),
// and the receiver buffers of neighbour data (3.32)-(3.34).
//
// Capacity is a compile-time constant. Overflow is never silent:
//   - pushing past Capacity drops the oldest sample (that is the ring's job);
//   - a lookup older than the oldest retained sample returns kBeforeOldest with the oldest
//     value, and counts it in history_misses(): the buffer was sized too small;
//   - required_capacity() lets the owner static_assert the size for a worst-case delay.
// Time stamps must be strictly increasing; a push that is not is rejected and counted.
#pragma once

#include "firmware/math/types.hpp"

#include <array>
#include <cstddef>
#include <cstdint>

namespace antsm::math {

enum class DelayLookup : std::uint8_t {
  kOk,            // t lies within the retained history
  kAfterNewest,   // t is newer than the newest sample: newest value returned (hold)
  kBeforeOldest,  // t is older than the oldest retained sample: oldest value returned
  kEmpty,         // no sample yet: the value is left unchanged
};

enum class DelayPush : std::uint8_t { kOk, kNonMonotonic };

// Samples needed to look max_delay back at a fixed sample period, plus the newest and one
// more for interpolation.
constexpr std::size_t required_capacity(TimeNs max_delay_ns, TimeNs period_ns) {
  return static_cast<std::size_t>((max_delay_ns + period_ns - 1) / period_ns) + 2U;
}

template <typename Value, std::size_t Capacity>
class DelayLine {
  static_assert(Capacity >= 2, "a delay line needs room for at least two samples");

 public:
  struct Sample {
    TimeNs t;
    Value value;
  };

  static constexpr std::size_t capacity() { return Capacity; }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  std::uint32_t history_misses() const { return history_misses_; }
  std::uint32_t rejected_pushes() const { return rejected_pushes_; }

  void clear() {
    head_ = 0;
    size_ = 0;
  }

  DelayPush push(TimeNs t, const Value& v) {
    if (size_ > 0 && t <= newest().t) {
      ++rejected_pushes_;
      return DelayPush::kNonMonotonic;
    }
    const std::size_t slot = (head_ + size_) % Capacity;
    ring_[slot] = Sample{t, v};
    if (size_ < Capacity) {
      ++size_;
    } else {
      head_ = (head_ + 1) % Capacity;
    }
    return DelayPush::kOk;
  }

  // i = 0 is the oldest retained sample, size()-1 the newest.
  const Sample& at(std::size_t i) const { return ring_[(head_ + i) % Capacity]; }
  const Sample& oldest() const { return at(0); }
  const Sample& newest() const { return at(size_ - 1); }

  // Zero-order hold: the value of the newest sample with time stamp <= t.
  DelayLookup hold(TimeNs t, Value& out) const {
    const DelayLookup edge = edge_case(t, out);
    if (edge != DelayLookup::kOk) {
      return edge;
    }
    out = at(last_not_after(t)).value;
    return DelayLookup::kOk;
  }

  // Linear interpolation between the two samples around t.
  DelayLookup interpolate(TimeNs t, Value& out) const {
    const DelayLookup edge = edge_case(t, out);
    if (edge != DelayLookup::kOk) {
      return edge;
    }
    const std::size_t i = last_not_after(t);
    const Sample& a = at(i);
    if (a.t == t || i + 1 >= size_) {
      out = a.value;
      return DelayLookup::kOk;
    }
    const Sample& b = at(i + 1);
    const double w = static_cast<double>(t - a.t) / static_cast<double>(b.t - a.t);
    out = a.value + (b.value - a.value) * w;
    return DelayLookup::kOk;
  }

 private:
  DelayLookup edge_case(TimeNs t, Value& out) const {
    if (size_ == 0) {
      return DelayLookup::kEmpty;
    }
    if (t < oldest().t) {
      ++history_misses_;
      out = oldest().value;
      return DelayLookup::kBeforeOldest;
    }
    if (t > newest().t) {
      out = newest().value;
      return DelayLookup::kAfterNewest;
    }
    return DelayLookup::kOk;
  }

  // Index of the newest sample with time <= t; precondition oldest().t <= t <= newest().t.
  std::size_t last_not_after(TimeNs t) const {
    std::size_t lo = 0;
    std::size_t hi = size_ - 1;
    while (lo < hi) {
      const std::size_t mid = lo + (hi - lo + 1) / 2;
      if (at(mid).t <= t) {
        lo = mid;
      } else {
        hi = mid - 1;
      }
    }
    return lo;
  }

  std::array<Sample, Capacity> ring_{};
  std::size_t head_ = 0;
  std::size_t size_ = 0;
  mutable std::uint32_t history_misses_ = 0;
  std::uint32_t rejected_pushes_ = 0;
};

}  // namespace antsm::math
