// Seconds of a scenario file to the firmware's nanosecond clock, rounded to the nearest
// nanosecond (a period of 1e-3 s is exactly 1'000'000 ns, not 999'999).
#pragma once

#include "firmware/math/types.hpp"

#include <cmath>

namespace antsm::sil {

inline TimeNs to_ns(double seconds) {
  return static_cast<TimeNs>(std::llround(seconds * 1e9));
}

}  // namespace antsm::sil
