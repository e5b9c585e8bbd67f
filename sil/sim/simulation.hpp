// Lockstep SIL run of a scenario: the simulation owns virtual time (integer nanoseconds),
// so a run is a pure function of the scenario and its seed, bit for bit.
//
// One control period k, t_k = k T:
//   1. every channel delivers the packets due by t_k to its receiver;
//   2. every follower measures its arm and runs its control law (torque held for the period);
//   3. on packet periods the leader and every follower publish their state at t_k into their
//      outgoing channels (delay and Gilbert-Elliott loss decided per packet);
//   4. the time series is recorded;
//   5. every plant integrates over [t_k, t_k + T] with its held torque.
// A packet sent at t_k with delay d is therefore usable from the first period >= t_k + d.
#pragma once

#include "firmware/control/teleop/teleop_condition.hpp"
#include "sil/net/channel.hpp"
#include "sil/net/graph.hpp"
#include "sil/report/csv_table.hpp"
#include "sil/report/metrics.hpp"
#include "sil/scenario/scenario.hpp"
#include "sil/sim/follower.hpp"
#include "sil/sim/leader.hpp"

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace antsm::sil {

struct AgentResult {
  std::string name;
  std::string model;
  BoxStats error;              // ||p_i - p_0|| over the metrics window, m
  BoxStats orientation_error;  // ||xi_i (x) xi_0* - (+-xi^I)|| (Lemma 3.2), same window
  BoxStats error_x;            // |x_i - x_0|, the x direction the thesis plots in §4.3.5
  double final_error = 0.0;
  // Phase shift (§4.1): the delay tau in [-1, 2] s minimising the RMS of p_i(t) - p_0(t - tau)
  // over the metrics window, on the record grid.
  double lag_s = 0.0;
  // Convergence time: the last time ||e|| exceeded convergence_fraction ||e(0)|| (0 if never).
  double convergence_s = 0.0;
  TransitionMetrics transition{};  // on the transition_axis coordinate, if one is set
  Vec3 max_abs_torque = Vec3::Zero();
  double saturated_fraction = 0.0;
  std::uint64_t rejected_steps = 0;
  bool diverged = false;
  // §4.3, when the controller estimates: the final noise estimates beside the truth, the
  // RMS velocity-estimation error and the energy index over the metrics window.
  bool estimated = false;
  Vec3 measurement_variance_true = Vec3::Zero();
  Vec3 measurement_variance_estimate = Vec3::Zero();
  Vec3 position_intensity_true = Vec3::Zero();
  Vec3 position_intensity_estimate = Vec3::Zero();
  double velocity_error_rms = 0.0;
  std::uint32_t covariance_repairs = 0;
  std::uint32_t covariance_resets = 0;
  BoxStats energy_index;
  double selected_fraction = 0.0;  // mean over the window of (sum Omega_j) / (neighbours)
  // The arm's CAN bus (node wiring): measured load, frames, the nodes' error counters and the
  // arm controller's latched fault.
  std::optional<NodeBusStats> bus;
};

struct LinkResult {
  std::string from;
  std::string to;
  double weight = 0.0;
  ChannelStats stats;
  std::uint64_t stale = 0;     // out-of-order arrivals ignored by the receiver
  std::uint64_t rejected = 0;  // packets the agent-packet decoder refused
  double max_age_s = 0.0;      // largest equivalent delay (3.34) seen by the controller
};

// Chapter 6 (a [teleop] run): the figures of Table 6.2 and Fig. 6.7.
struct TeleopResult {
  std::string scheme;  // antsm, ntsm, p_like
  std::string master;
  std::string slave;
  // Table 6.2: the components of x_s(t) - x_m(t) (true positions, same instant), pooled over
  // x, y and z in the metrics window, m; and per axis.
  BoxStats error;
  Vec3 error_mean_axis = Vec3::Zero();
  Vec3 error_rms_axis = Vec3::Zero();
  // How far the master moved: the standard deviation of x_m about its window mean, pooled
  // over the axes (the P-like pair, coupled joint to joint, moves less for the same operator).
  double master_motion_sd = 0.0;
  // The master's tracking of its impedance reference, x_m - x_r (n = 0 for P-like: none).
  BoxStats master_error;
  // Fig. 6.7: ||f_hat_e(t) - f_e(t)|| of the force the master feeds its reference (the
  // prediction (6.8) for ours, the delayed measurement for NTSM; none for P-like) against the
  // slave's true environment force at the same instant, over the metrics window, N.
  bool force_channel = false;
  BoxStats force_error;
  Vec3 force_true_final = Vec3::Zero();
  Vec3 force_master_final = Vec3::Zero();
  Vec3 environment_constant_final = Vec3::Zero();  // c_k of Theta_hat_e (ours)
  // Largest |tau_k| / tau_max_k of the torque each device received over the whole run.
  double master_torque_ratio = 0.0;
  double slave_torque_ratio = 0.0;
  // Compensatory bounds of the slave (ours) over the metrics window: largest B_sd, B_a.
  double self_delay_bound_max = 0.0;
  double acceleration_bound_max = 0.0;
  control::teleop::TeleopCondition condition{};  // (6.21) for the slave's gains
};

// Chapter 7 (an [smms] run): the figures of §7.3. Windowed values are over the metrics window.
struct SmmsResult {
  std::string master;
  std::string leader;
  std::string follower;
  // Figs. 7.11-7.13: the allocation of Lemma 7.1 on the leader (world axes), mean over the
  // window: the object wrench h_O (7.15), each slave's allocated wrench [f; t], the
  // displacement Delta, the additional torque Delta x f_O and the sum of the allocated torques.
  Vec6 object_wrench_mean = Vec6::Zero();
  Vec6 leader_wrench_mean = Vec6::Zero();
  Vec6 follower_wrench_mean = Vec6::Zero();
  Vec3 displacement = Vec3::Zero();
  Vec3 additional_torque_mean = Vec3::Zero();
  Vec3 allocated_torque_mean = Vec3::Zero();  // t_0 + t_1
  double resultant_error_max = 0.0;           // max ||G h - h_O||, N or N m
  // Figs. 7.7-7.8: the internal wrench of the point contacts (consistent (7.37)), largest
  // |component| over the contacts per axis, window maximum; its norm's statistics; and (7.37)
  // as printed (element-wise squares), window maximum per axis.
  Vec3 internal_force_max = Vec3::Zero();
  Vec3 internal_torque_max = Vec3::Zero();
  BoxStats internal_force;   // max_i ||f_int,i|| per period, N
  BoxStats internal_torque;  // max_i ||t_int,i|| per period, N m
  Vec3 printed_force_max = Vec3::Zero();
  Vec3 printed_torque_max = Vec3::Zero();
  // The grasp squeeze: || (p_1 - p_0) - R(xi_O) (r_1 - r_0) || with the object pose from the
  // leader, window maximum, m; and the same at t = 0.
  double squeeze_max = 0.0;
  double squeeze_initial = 0.0;
  // Figs. 7.5-7.6: the master's end effector against its reference x_r of (7.3): the position
  // components pooled over x, y, z (m) and the orientation error e^a components (rad).
  BoxStats master_position_error;
  BoxStats master_orientation_error;
  // Figs. 7.9-7.10: the object (its pose from the leader's grasp, (7.20)-(7.21)) against its
  // desired pose, the master's pose delayed by T_m0 (Remark 7.2), and the follower's end
  // effector against its grasp of that pose (7.16)-(7.17).
  BoxStats object_position_error;
  BoxStats object_orientation_error;
  BoxStats follower_position_error;
  BoxStats follower_orientation_error;
  double master_convergence_s = 0.0;  // last time ||p_m - p_r|| exceeded 1 mm
  double object_convergence_s = 0.0;  // last time ||p_O - p_O^d|| exceeded 5 mm
  // Fig. 7.4: ||h_hat_0 - h_0|| of the force part the master predicts against the wrench the
  // leader applies at the same instant, over the window, N; and the final values.
  BoxStats force_prediction_error;
  // The same window: mean and standard deviation (pooled over x, y, z about each axis's mean)
  // of the measured force and of the prediction: the predictor smooths (Fig. 7.4).
  Vec3 measured_force_mean = Vec3::Zero();
  Vec3 predicted_force_mean = Vec3::Zero();
  double measured_force_sd = 0.0;
  double predicted_force_sd = 0.0;
  Vec6 leader_wrench_final = Vec6::Zero();
  Vec6 predicted_wrench_final = Vec6::Zero();
  // Largest |tau_k| / tau_max_k over the whole run, with each arm's own limit.
  double master_torque_ratio = 0.0;
  double leader_torque_ratio = 0.0;
  double follower_torque_ratio = 0.0;
  Vec3 slave_torque_limit = Vec3::Zero();  // the slaves' tau_max (N m)
};

struct RunResult {
  double simulated_s = 0.0;
  double wall_s = 0.0;
  std::uint64_t control_steps = 0;
  GraphReport graph;
  std::vector<AgentResult> agents;
  BoxStats pooled_error;  // the errors of all followers together ("agents.all")
  std::vector<LinkResult> links;
  std::optional<TeleopResult> teleop;
  std::optional<SmmsResult> smms;
};

// Node wiring: called once per arm (by name) before its nodes boot; the function it returns
// (may be empty) sees every frame on that arm's bus, stamped with the nodes' clock.
using BusTapFactory = std::function<std::function<void(const hal::Frame&)>(const std::string&)>;

class Simulation {
 public:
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

 private:
  struct Link;
  void build_links();
  void build_columns();
  void add_estimation_columns(std::vector<std::string>& cols, const std::string& p, int n) const;
  void record_estimation(std::size_t i, std::size_t& c);
  void exchange_and_control(TimeNs now, bool send, bool rec);
  void record(double t, const control::AgentState& leader);
  void accumulate(double t, const control::AgentState& leader, bool sample);
  void finish();
  double best_lag(std::size_t agent) const;
  TransitionMetrics transition_of(std::size_t agent) const;

  Scenario sc_;
  Graph graph_;
  LeaderTrajectory leader_;
  std::vector<std::unique_ptr<FollowerBase>> agents_;
  std::vector<std::unique_ptr<Link>> links_;
  CsvTable table_;
  bool sliding_mode_ = false;  // record the NTSM internals
  bool adaptive_ = false;      // and the adaptive ones
  bool estimating_ = false;    // the §4.3 estimator internals
  bool energy_ = false;        // energy indexes
  bool selecting_ = false;     // selection indexes per link
  std::vector<double> row_;
  std::vector<std::vector<double>> errors_;  // per agent, samples in the metrics window
  std::vector<std::vector<double>> orientation_errors_;
  std::vector<std::vector<double>> energy_indexes_;  // per agent, metrics window
  std::vector<std::vector<double>> errors_x_;
  std::vector<double> velocity_error_sq_;  // per agent, sum over the window
  std::vector<double> selected_sum_;
  std::vector<std::size_t> window_samples_;
  std::vector<double> initial_error_;
  RunResult result_;
};

}  // namespace antsm::sil
