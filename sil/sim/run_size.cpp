#include "sil/sim/run_size.hpp"

#include "sil/common/data_file.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

namespace antsm::sil {

namespace {

std::string number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// The control periods k = 0 .. round(seconds / T) (period_loop.hpp), as a double: no
// overflow for any scenario.
double periods(const Scenario& sc, double seconds) {
  return std::round(seconds / sc.control_period_s) + 1.0;
}

std::size_t to_count(double v) {
  return static_cast<std::size_t>(std::min(v, 1e18));
}

}  // namespace

std::uint64_t record_stride(const Scenario& sc) {
  return std::max<std::uint64_t>(
      1, static_cast<std::uint64_t>(std::llround(sc.record_period_s / sc.control_period_s)));
}

std::size_t recorded_rows(const Scenario& sc) {
  const auto stride = static_cast<double>(record_stride(sc));
  return to_count(std::ceil(periods(sc, sc.duration_s) / stride));
}

std::size_t window_periods(const Scenario& sc) {
  return to_count(periods(sc, std::max(0.0, sc.metrics_to_s - sc.metrics_from_s)) + 1.0);
}

std::size_t window_rows(const Scenario& sc) {
  const auto stride = static_cast<double>(record_stride(sc));
  return to_count(std::ceil(static_cast<double>(window_periods(sc)) / stride) + 1.0);
}

void check_run_size(const Scenario& sc, std::optional<std::size_t> columns,
                    std::size_t window_values) {
  const auto rows = static_cast<double>(recorded_rows(sc));
  const double table = rows * static_cast<double>(columns.value_or(1));
  const double bytes = 8.0 * (table + static_cast<double>(window_values));
  if (bytes <= static_cast<double>(kMaxRecordedBytes)) {
    return;
  }
  std::ostringstream what;
  what << sc.file << ": scenario.duration_s = " << number(sc.duration_s)
       << " s recorded every output.record_period_s = "
       << number(static_cast<double>(record_stride(sc)) * sc.control_period_s) << " s is "
       << recorded_rows(sc) << " rows";
  if (columns) {
    what << " of " << *columns << " columns";
  }
  what << ", and the metrics window (output.metrics_from_s = " << number(sc.metrics_from_s)
       << " s to output.metrics_to_s = " << number(sc.metrics_to_s) << " s) holds " << window_values
       << " values: " << byte_size_text(static_cast<std::uintmax_t>(std::min(bytes, 1e18)))
       << " in all (8 B a value); expected at most " << byte_size_text(kMaxRecordedBytes)
       << " per run (a shorter scenario.duration_s, a longer output.record_period_s or a "
          "narrower metrics window)";
  throw RunTooLarge(what.str());
}

}  // namespace antsm::sil
