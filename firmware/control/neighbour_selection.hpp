// Energy-index neighbour selection of Theorem 4.2. With W_i = [a_ij varpi_j] over the
// neighbours whose packets have arrived and varpi_d the desired index of agent i:
//   if max(W_i) >= varpi_d:  Omega_j = 1/2 [1 + sgn(a_ij varpi_j - varpi_d)]
//   otherwise:               Omega_j = (1 - b_i) [1 - sgn(max(W_i) - a_ij varpi_j)]
// i.e. keep the neighbours at or above the desired index; when none is, fall back to the
// leader alone (b_i = 1) or to the "least-worst" neighbour(s) (b_i = 0) (Remark 4.10).
// Omega_j = 1/2 at a_ij varpi_j = varpi_d (Remark 4.11); full_weight_at_threshold doubles
// it. Seed typo corrected here: the first branch prints sgn(varpi_d - a_ij varpi_j), which
// would keep exactly the neighbours below the desired index, against Remark 4.9 (high index
// = little stored energy) and the text of §4.3.5 (agent 3 disconnects neighbours whose index
// falls below 0.85). Omega_j replaces a_ij in (4.36)-(4.37); for a weighted graph the
// effective weight is a_ij Omega_j (the thesis's graphs are 0/1). b_i > 0 counts as b_i = 1.
// The selection is re-evaluated every T_ns (t_p a multiple of t_k) and held in between.
#pragma once

#include "firmware/control/agent_state.hpp"

#include <array>

namespace antsm::control {

struct SelectionConfig {
  double desired_index = 0.85;  // varpi_d,i
  TimeNs period = 100'000'000;  // T_ns
  bool full_weight_at_threshold = false;
};

using SelectionIndexes = std::array<double, kMaxNeighbours>;

// Theorem 4.2 for one evaluation; entries beyond `count` and neighbours without data are 0.
inline SelectionIndexes selection_indexes(const std::array<NeighbourSample, kMaxNeighbours>& n,
                                          int count, double leader_weight,
                                          const SelectionConfig& c) {
  SelectionIndexes omega{};
  const auto sgn = [](double v) { return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0); };
  const auto offered = [&](int j) {
    const NeighbourSample& s = n[static_cast<std::size_t>(j)];
    return s.weight * s.state.energy_index;  // a_ij varpi_j
  };
  const int m = count < kMaxNeighbours ? count : kMaxNeighbours;
  bool any = false;
  double best = 0.0;
  for (int j = 0; j < m; ++j) {
    const NeighbourSample& s = n[static_cast<std::size_t>(j)];
    if (s.valid && s.weight > 0.0) {
      best = any ? (offered(j) > best ? offered(j) : best) : offered(j);
      any = true;
    }
  }
  if (!any) {
    return omega;
  }
  const double one_minus_b = leader_weight > 0.0 ? 0.0 : 1.0;
  for (int j = 0; j < m; ++j) {
    const NeighbourSample& s = n[static_cast<std::size_t>(j)];
    if (!s.valid || !(s.weight > 0.0)) {
      continue;
    }
    double o = best >= c.desired_index ? 0.5 * (1.0 + sgn(offered(j) - c.desired_index))
                                       : one_minus_b * (1.0 - sgn(best - offered(j)));
    if (c.full_weight_at_threshold && o == 0.5) {
      o = 1.0;
    }
    omega[static_cast<std::size_t>(j)] = o;
  }
  return omega;
}

// Holds the selection between the t_p instants and applies it to a follower's input.
class NeighbourSelector {
 public:
  explicit NeighbourSelector(const SelectionConfig& c) : config_(c) { omega_.fill(1.0); }

  // Re-evaluates at t_p = t_0 + k T_ns, then scales each neighbour weight by Omega_j.
  template <int N>
  void apply(FollowerInput<N>& in) {
    if (!started_ || in.now - last_ >= config_.period) {
      omega_ = selection_indexes(in.neighbours, in.neighbour_count, in.leader.weight, config_);
      last_ = in.now;
      // Latch only once some neighbour has reported, so a late first packet is not ignored
      // for a whole T_ns.
      started_ = has_data(in);
    }
    for (int j = 0; j < in.neighbour_count && j < kMaxNeighbours; ++j) {
      in.neighbours[static_cast<std::size_t>(j)].weight *= omega_[static_cast<std::size_t>(j)];
    }
  }

  const SelectionIndexes& indexes() const { return omega_; }

 private:
  template <int N>
  static bool has_data(const FollowerInput<N>& in) {
    for (int j = 0; j < in.neighbour_count && j < kMaxNeighbours; ++j) {
      if (in.neighbours[static_cast<std::size_t>(j)].valid) {
        return true;
      }
    }
    return false;
  }

  SelectionConfig config_;
  SelectionIndexes omega_{};
  TimeNs last_ = 0;
  bool started_ = false;
};

}  // namespace antsm::control
