// An agent's own recent poses and pose rates, for the self-delayed terms x_i(t - T) of the
// feedback signals (4.4)-(4.7), (5.3) and (5.6). One sample per control period; Capacity
// periods of history (a lookup further back is reported by the delay line and counted).
#pragma once

#include "firmware/math/delay_line.hpp"
#include "firmware/math/types.hpp"

#include <cstddef>

namespace antsm::control {

using PoseAndRate = Vec<double, 14>;  // [pose (7); pose_rate (7)]

template <std::size_t Capacity>
class PoseHistory {
 public:
  // Returns false if t did not increase (the sample is then ignored and counted).
  bool record(TimeNs t, const Vec7& pose, const Vec7& rate) {
    PoseAndRate s;
    s << pose, rate;
    return line_.push(t, s) == math::DelayPush::kOk;
  }

  // Linearly interpolated [pose; rate] at time t; false when t lies outside the history
  // (the nearest sample is returned then: the oldest, or the newest for a future t).
  bool at(TimeNs t, Vec7& pose, Vec7& rate) const {
    PoseAndRate s = PoseAndRate::Zero();
    const math::DelayLookup r = line_.interpolate(t, s);
    pose = s.head<7>();
    rate = s.tail<7>();
    return r == math::DelayLookup::kOk || r == math::DelayLookup::kAfterNewest;
  }

  bool empty() const { return line_.empty(); }
  std::uint32_t misses() const { return line_.history_misses(); }
  static constexpr std::size_t capacity() { return Capacity; }

 private:
  math::DelayLine<PoseAndRate, Capacity> line_;
};

}  // namespace antsm::control
