// The figures of a consensus run (chapters 4-5) beyond the per-agent and per-link ones: the
// directed graph's properties (§3.4.2).
#pragma once

#include "sil/net/graph.hpp"

namespace antsm::sil {

struct ConsensusResult {
  GraphReport graph;
};

}  // namespace antsm::sil
