// Lockstep SIL run of a chapter-6 teleoperation scenario ([teleop]): a master and a slave
// Phantom Omni (teleop_stations.hpp) coupled by two delayed channels, T1 master to slave and
// T2 slave to master, both drawn from [network.delay] and [network.loss].
//
// One control period k, t_k = k T:
//   1. both channels deliver the packets due by t_k;
//   2. the master measures its arm and the operator's force f_h(t_k), forms the environment
//      force it feeds the reference (6.9) and runs its law; the slave measures its arm and
//      the environment force and runs its law (and, ours, the estimator (6.5)-(6.6));
//   3. on packet periods both publish their packet at t_k;
//   4. the time series is recorded and the metrics accumulated;
//   5. both plants integrate over [t_k, t_k + T] with the torque held, the master pushed by
//      f_h(t_k), the slave by the environment of its [arm.environment].
// Results: RunResult with the master and the slave as agents (error: ||x_m - x_r|| and
// ||x_s - x_m||), the two links, and RunResult::teleop (Table 6.2, Fig. 6.7, (6.21)).
#pragma once

#include "sil/report/csv_table.hpp"
#include "sil/scenario/scenario.hpp"
#include "sil/sim/simulation.hpp"

#include <functional>
#include <memory>

namespace antsm::sil {

class TeleopSimulation {
 public:
  explicit TeleopSimulation(Scenario scenario);
  TeleopSimulation(const TeleopSimulation&) = delete;
  TeleopSimulation& operator=(const TeleopSimulation&) = delete;
  TeleopSimulation(TeleopSimulation&&) = delete;
  TeleopSimulation& operator=(TeleopSimulation&&) = delete;
  ~TeleopSimulation();

  // Runs to the end; progress(fraction) is called about 20 times a second of wall time.
  void run(const std::function<void(double)>& progress = {});

  const RunResult& result() const { return result_; }
  const CsvTable& timeseries() const { return table_; }
  const Scenario& scenario() const { return sc_; }

 private:
  struct State;
  void period(TimeNs now, bool send, bool record, bool in_window);
  void record_row(double t);
  void accumulate();
  void finish();

  Scenario sc_;
  std::unique_ptr<State> st_;
  CsvTable table_;
  RunResult result_;
};

}  // namespace antsm::sil
