// One control period of the lockstep loop (period_loop.hpp): k, t_k = k T, and what the
// period is for: a packet period (every network.packet_period_s), a recorded row (every
// output.record_period_s), inside the metrics window [metrics_from_s, metrics_to_s].
#pragma once

#include "firmware/math/types.hpp"

#include <cstdint>

namespace antsm::sil {

struct PeriodTick {
  std::uint64_t k = 0;
  TimeNs now = 0;
  double t_s = 0.0;
  bool send = false;
  bool record = false;
  bool in_window = false;
};

}  // namespace antsm::sil
