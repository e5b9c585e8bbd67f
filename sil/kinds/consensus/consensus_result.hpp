// The figures of a consensus run (chapters 4-5) beyond the per-agent and per-link ones: the
// directed graph's properties (§3.4.2), and the first control period whose leader state (its
// pose, rate or acceleration, from the leader's expressions) was not finite, if one was.
#pragma once

#include "sil/net/graph.hpp"

#include <optional>

namespace antsm::sil {

struct ConsensusResult {
  GraphReport graph;
  std::optional<double> leader_non_finite_s;
};

}  // namespace antsm::sil
