// Time for a node: a monotonic count of nanoseconds from the node's epoch. In the SIL the
// simulation owns it (lockstep virtual time); on Linux it is CLOCK_MONOTONIC; on the target
// a hardware timer.
#pragma once

#include <concepts>
#include <cstdint>

namespace antsm::hal {

template <typename C>
concept Clock = requires(const C& c) {
  { c.now_ns() } -> std::same_as<std::int64_t>;
};

}  // namespace antsm::hal
