// The rule for non-finite numbers (NaN, +-inf) in a finished run. A run breaking it failed:
// its numbers from that time on mean nothing (the tool exits 1, sil/tool/run_scenario.cpp).
//  - the time series: every recorded value is finite, except a link's equivalent delay
//    (columns ending in _age_ms), which is NaN until the link's first packet arrives and
//    finite from then on;
//  - the leader of a consensus run: its pose, rate and acceleration finite at every control
//    period (they come from the scenario's expressions and their derivatives, and reach the
//    followers in packets even where no column records them);
//  - the summary metrics (summary_values, run_report.hpp): every one finite, except those a
//    kind defines as undefined by NaN: teleop.force_error.{mean,max,final} of a scheme without
//    a force channel (p_like), and agents.<name>.transition.settling_s of an agent that never
//    settled.
// A plant whose state becomes non-finite stops at its last finite state and is reported as
// diverged (exit 3); it breaks this rule only if a recorded value becomes non-finite too.
#pragma once

#include "sil/report/csv_table.hpp"
#include "sil/scenario/scenario.hpp"
#include "sil/sim/run_result.hpp"

#include <optional>
#include <stdexcept>
#include <string>

namespace antsm::sil {

// A run that finished against the rule (its outputs may still have been written).
class NonFiniteRun : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What breaks the rule first (the earliest time; the time series before the metrics), e.g.
//   L_x is NaN at t = 0.502 s (leader.q[1] = "sqrt(0.5-t)" is NaN there)
// or nothing for a run that keeps it.
std::optional<std::string> non_finite_finding(const Scenario& sc, const RunResult& r,
                                              const CsvTable& timeseries);

}  // namespace antsm::sil
