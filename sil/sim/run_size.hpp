// What a run keeps in memory in proportion to its length, and the limit on it, checked
// before anything is simulated (simulation.cpp):
//   the time series     recorded_rows() rows of the kind's columns (sil/report/csv_table.hpp),
//                       one every record_stride() control periods (period_loop.hpp);
//   the metrics window  the kind's samples inside [metrics_from_s, metrics_to_s]
//                       (RunKind::window_values: per recorded row or per control period);
// each value a double (8 B), reserved exactly at set-up (no step allocates, DESIGN.md) and
// committed by the system page by page as the run writes it. A run of more than
// kMaxRecordedBytes is refused with RunTooLarge, naming scenario.duration_s,
// output.record_period_s and the metrics window.
#pragma once

#include "sil/scenario/scenario.hpp"
#include "sil/scenario/toml_reader.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>

namespace antsm::sil {

inline constexpr std::uint64_t kMaxRecordedBytes = std::uint64_t{2} << 30U;  // 2 GiB

// A run refused for its size before it starts (the scenario's values, not a failure).
class RunTooLarge : public ScenarioError {
 public:
  using ScenarioError::ScenarioError;
};

// Control periods from one recorded row to the next (at least 1).
std::uint64_t record_stride(const Scenario& sc);
// Rows of the time series: the periods k = 0 .. duration_s / control_period_s with
// k % record_stride(sc) == 0.
std::size_t recorded_rows(const Scenario& sc);
// Upper bounds of the control periods and of the recorded rows inside the metrics window.
std::size_t window_periods(const Scenario& sc);
std::size_t window_rows(const Scenario& sc);

// Throws RunTooLarge if recorded_rows(sc) x columns plus window_values values exceed
// kMaxRecordedBytes; columns is not known before the kind's Run is built (then nullopt: the
// window alone, and one column).
void check_run_size(const Scenario& sc, std::optional<std::size_t> columns,
                    std::size_t window_values);

}  // namespace antsm::sil
