// The limit on the size of a sweep's grid (`antsm sweep`, sweep.hpp): the product of the
// --vary lists' lengths times --repeat, before sharding. Above it a sweep is refused before
// any run is planned: its plan, jobs and table grow with the grid.
#pragma once

#include "sil/tool/sweep_table.hpp"

#include <cstddef>
#include <vector>

namespace antsm::sil {

inline constexpr std::size_t kMaxSweepRuns = 100000;

// The runs of the grid, computed without overflow (saturating just above kMaxSweepRuns).
std::size_t bounded_sweep_run_count(const std::vector<SweepAxis>& axes, int repeat);

// Throws Rejected (exit_codes.hpp) naming --vary, --repeat, the count and the limit if the
// grid holds more than kMaxSweepRuns runs.
void check_sweep_size(const std::vector<SweepAxis>& axes, int repeat);

}  // namespace antsm::sil
