// Lockstep SIL run of a chapter-7 single-master-multiple-slave scenario ([smms]): a master
// Phantom Omni moved by the operator and two cooperating Omni slaves, a leader and a follower,
// holding one object (smms_stations.hpp). Four delayed channels: T_m0 master to leader and
// T_0m leader to master ([network.delay]), T_i0 leader to follower ([smms.cooperation_delay]).
//
// One control period k, t_k = k T:
//   1. the channels deliver the packets due by t_k;
//   2. the master measures its arm and the operator's wrench h_h(t_k), predicts the leader's
//      wrench (7.7) from the newest leader packet, steps the impedance (7.3) and its law
//      (7.11)-(7.12); the leader takes the delayed master motion as the object's (Remark 7.2),
//      allocates the object wrench (7.15) by Lemma 7.1, runs its law (7.27)-(7.31) and its
//      estimator (7.4)-(7.6); the follower runs its law (7.32)-(7.36) on the leader's motion
//      mapped by (7.22)-(7.23) and the forwarded target and wrench;
//   3. on packet periods all publish at t_k;
//   4. the time series is recorded and the metrics accumulated;
//   5. the plants integrate over [t_k, t_k + T] with the torques held: the master pushed by the
//      operator, each slave loaded by its share of the object's wrench (smms_stations.hpp).
// Time series columns (role prefixes m_ master, l_ leader, f_ follower, obj_ object):
//   t; m_x m_y m_z, m_r_x m_r_y m_r_z (reference (7.3)), m_ea_x m_ea_y m_ea_z (e^a of the
//   master against x_r); obj_x obj_y obj_z (object from the leader's grasp), obj_ea_x..z (e^a of
//   the object against its desired pose, the delayed master's); l_x l_y l_z, f_x f_y f_z (end
//   effectors, world); hO_fx hO_fy hO_fz hO_tx hO_ty hO_tz (object wrench (7.15)), hL_* and hF_*
//   (allocated wrenches, same six suffixes), tadd_x..z (Delta x f_O); fint_x..z, tint_x..z
//   (internal wrench at the leader's contact, consistent (7.37)); h0_fx..fz (the force the leader
//   applies), hhat_fx..fz (the master's prediction (7.7)); m_tau1..3, l_tau1..3, f_tau1..3 (N m);
//   m_theta l_theta f_theta (Theta_hat); l_Bsd f_Bsd (B_sd); Tm0_age_ms T0m_age_ms Ti0_age_ms.
// Results: RunResult with the three arms as agents (error: ||p_m - p_r||, the object's
// ||p_O - p_O^d||, the follower's ||p_1 - p_1^d||), the links, and RunResult::smms.
#pragma once

#include "sil/report/csv_table.hpp"
#include "sil/scenario/scenario.hpp"
#include "sil/sim/simulation.hpp"

#include <functional>
#include <memory>

namespace antsm::sil {

class SmmsSimulation {
 public:
  explicit SmmsSimulation(Scenario scenario);
  SmmsSimulation(const SmmsSimulation&) = delete;
  SmmsSimulation& operator=(const SmmsSimulation&) = delete;
  SmmsSimulation(SmmsSimulation&&) = delete;
  SmmsSimulation& operator=(SmmsSimulation&&) = delete;
  ~SmmsSimulation();

  // Runs to the end; progress(fraction) is called about 20 times a second of wall time.
  void run(const std::function<void(double)>& progress = {});

  const RunResult& result() const { return result_; }
  const CsvTable& timeseries() const { return table_; }
  const Scenario& scenario() const { return sc_; }

 private:
  struct State;
  void build_columns();
  void period(TimeNs now, bool send, bool record, bool in_window);
  void record_row(double t);
  void accumulate(bool in_window);
  void finish();

  Scenario sc_;
  std::unique_ptr<State> st_;
  CsvTable table_;
  RunResult result_;
};

}  // namespace antsm::sil
