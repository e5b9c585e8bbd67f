// The one lockstep engine of the SIL: it runs a scenario of any kind (sil/sim/run_kind.hpp,
// the kind table in sil/kinds/kind_table.cpp) period by period on virtual time (integer
// nanoseconds), so a run is a pure function of the scenario and its seed, bit for bit.
//
// One control period k, t_k = k T (period_loop.hpp): the kind's Run delivers the packets due,
// runs every arm's controller, publishes and accumulates its metrics (control), the engine
// records the time-series row on record periods (record), and the plants integrate over
// [t_k, t_k + T] (advance). After the last period the Run turns its window into the result.
#pragma once

#include "sil/report/csv_table.hpp"
#include "sil/scenario/scenario.hpp"
#include "sil/sim/run_kind.hpp"
#include "sil/sim/run_result.hpp"

#include <functional>
#include <memory>
#include <vector>

namespace antsm::sil {

class Simulation {
 public:
  // Builds the run; throws RunTooLarge (run_size.hpp) for a run that would record more than
  // kMaxRecordedBytes, before anything of its length is allocated.
  explicit Simulation(Scenario scenario, const BusTapFactory& taps = {});
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;
  Simulation(Simulation&&) = delete;
  Simulation& operator=(Simulation&&) = delete;
  ~Simulation();

  // Runs to the end; progress(fraction) is called about 20 times a second of wall time.
  void run(const std::function<void(double)>& progress = {});

  const RunResult& result() const { return result_; }
  const CsvTable& timeseries() const { return table_; }
  const Scenario& scenario() const { return sc_; }
  const RunKind& kind() const { return *kind_; }

 private:
  Scenario sc_;
  const RunKind* kind_;
  std::unique_ptr<Run> run_;
  CsvTable table_;
  std::vector<double> row_;
  RunResult result_;
};

}  // namespace antsm::sil
