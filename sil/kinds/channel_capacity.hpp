// The slots of a network channel (sil/net): the packets in flight at once, the longest delay
// over the packet period, with a margin. One definition for every run kind that sizes its
// links from the scenario's [network].
#pragma once

#include "sil/scenario/scenario.hpp"

#include <cmath>
#include <cstddef>

namespace antsm::sil {

inline std::size_t channel_capacity(const Scenario& sc) {
  const double n = sc.network.delay.max_delay_s() / sc.network.packet_period_s;
  return static_cast<std::size_t>(std::ceil(n)) + 8U;
}

}  // namespace antsm::sil
