// The one small interface per kind of run (consensus of chapters 4-5, teleoperation of
// chapter 6, single master and cooperating slaves of chapter 7) that the one engine drives
// (simulation.hpp). A kind builds a Run from a scenario and knows how to show its results:
// its summary keys, its section of summary.json, its report and its plots. The kinds are
// registered by name in one table (sil/kinds/kind_table.cpp); no caller branches on a kind.
// Adding a kind: a spec in RunSpec (scenario.hpp), a result in KindResult (run_result.hpp),
// a Run, the members of KindOf<Spec>, and a row in the table.
#pragma once

#include "sil/report/csv_table.hpp"
#include "sil/report/plotter.hpp"
#include "sil/scenario/scenario.hpp"
#include "sil/sim/period_tick.hpp"
#include "sil/sim/run_result.hpp"

#include <cstddef>
#include <filesystem>
#include <map>
#include <memory>
#include <ostream>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace antsm::sil {

// One run of a kind, period by period (the engine's loop, simulation.cpp):
//   control(tick, row)  deliver the packets due, run every arm's controller, publish,
//                       accumulate the metrics window; on record periods (row not empty) the
//                       time-series row of this instant, in the order of columns();
//   advance(tick)       the plants over [t_k, t_k + T];
//   finish(...)         the figures, once, after the last period.
class Run {
 public:
  Run() = default;
  Run(const Run&) = delete;
  Run& operator=(const Run&) = delete;
  Run(Run&&) = delete;
  Run& operator=(Run&&) = delete;
  virtual ~Run() = default;

  virtual std::vector<std::string> columns() const = 0;
  virtual void control(const PeriodTick& tick, std::span<double> row) = 0;
  virtual void advance(const PeriodTick& tick) = 0;
  virtual void finish(const CsvTable& timeseries, RunResult& result) = 0;
};

// A kind's section of summary.json: text attributes, flags and numbers (without the prefix
// the kind's summary keys carry).
struct SummarySection {
  std::string name;
  std::vector<std::pair<std::string, std::string>> text;
  std::vector<std::pair<std::string, bool>> flags;
  std::map<std::string, double> values;
};

class RunKind {
 public:
  RunKind() = default;
  RunKind(const RunKind&) = delete;
  RunKind& operator=(const RunKind&) = delete;
  RunKind(RunKind&&) = delete;
  RunKind& operator=(RunKind&&) = delete;
  virtual ~RunKind() = default;

  virtual const char* name() const = 0;
  // One line of what the scenario runs, for `antsm check`.
  virtual std::string describe(const Scenario& sc) const = 0;
  virtual std::unique_ptr<Run> build(const Scenario& sc, const BusTapFactory& taps) const = 0;
  // The values its Run's metrics window holds by the end of sc (reserved when it is built;
  // sil/sim/run_size.hpp), known before it is built.
  virtual std::size_t window_values(const Scenario& sc) const = 0;
  // The kind's summary keys ("teleop.error.mean" -> value), beside the common ones.
  virtual void add_values(const RunResult& r, std::map<std::string, double>& v) const = 0;
  virtual SummarySection summary_section(const RunResult& r) const = 0;
  virtual std::string report(const Scenario& sc, const RunResult& r, bool with_plots) const = 0;
  // The run's figures over its time-series columns (drawn by draw_figures, plotter.hpp).
  virtual std::vector<PlotFigure> plots(const Scenario& sc,
                                        const std::vector<std::string>& columns) const = 0;
};

// The kind of run of a RunSpec alternative: each kind (sil/kinds/<kind>/<kind>_kind.cpp)
// defines these members for its Spec; the kind table instantiates one of each.
template <typename Spec>
class KindOf final : public RunKind {
 public:
  const char* name() const override { return Spec::kKind; }
  std::string describe(const Scenario& sc) const override;
  std::unique_ptr<Run> build(const Scenario& sc, const BusTapFactory& taps) const override;
  std::size_t window_values(const Scenario& sc) const override;
  void add_values(const RunResult& r, std::map<std::string, double>& v) const override;
  SummarySection summary_section(const RunResult& r) const override;
  std::string report(const Scenario& sc, const RunResult& r, bool with_plots) const override;
  std::vector<PlotFigure> plots(const Scenario& sc,
                                const std::vector<std::string>& columns) const override;
};

// The kind object of each Spec, defined in its kind's file after the members above.
template <typename Spec>
const RunKind& registered_kind();
template <>
const RunKind& registered_kind<ConsensusSpec>();
template <>
const RunKind& registered_kind<TeleopSpec>();
template <>
const RunKind& registered_kind<SmmsSpec>();

// The kind table: the kind of sc (by kind_name(sc)), or the one registered as name.
const RunKind& kind_of(const Scenario& sc);
const RunKind* find_kind(const std::string& name);

}  // namespace antsm::sil
