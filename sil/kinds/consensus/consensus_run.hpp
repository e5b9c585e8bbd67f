// A consensus run (chapters 4-5): the virtual leader (agent 0) and the followers of the
// scenario's [[arm]] tables on the directed graph of [network], each follower a simulated arm
// whose controller runs the firmware's consensus role (consensus_agent.hpp).
//
// One control period k, t_k = k T:
//   1. every link delivers the packets due by t_k to the receiving role's inbox;
//   2. every follower's arm controller runs its role on the joint state (torque held for the
//      period);
//   3. on packet periods the leader and every follower publish their state at t_k, one
//      encoded agent packet each, into their outgoing links (delay and Gilbert-Elliott loss
//      decided per packet);
//   4. the metrics are accumulated and, on record periods, the time series recorded;
//   5. every plant integrates over [t_k, t_k + T].
// A packet sent at t_k with delay d is therefore usable from the first period >= t_k + d.
#pragma once

#include "sil/kinds/consensus/consensus_agent.hpp"
#include "sil/kinds/link_auth.hpp"
#include "sil/net/agent_wire.hpp"
#include "sil/net/graph.hpp"
#include "sil/sim/leader.hpp"
#include "sil/sim/run_kind.hpp"

#include <memory>
#include <optional>
#include <vector>

namespace antsm::sil {

// Distance of xi_i (x) xi_0* from the nearer of +-xi^I (Lemma 3.2, (4.10)): the orientation
// error of the report and the time series.
double orientation_error(const Quatd& xi, const Quatd& xi0);

class ConsensusRun final : public Run {
 public:
  ConsensusRun(const Scenario& sc, const BusTapFactory& taps);

  std::vector<std::string> columns() const override;
  void control(const PeriodTick& tick, std::span<double> row) override;
  void advance(const PeriodTick& tick) override;
  void finish(const CsvTable& timeseries, RunResult& result) override;

 private:
  struct Link {
    int from = -1;  // -1: leader
    int to = 0;
    std::size_t inbox = 0;  // the link's index among the receiver's links
    Channel<WireBytes> channel;
    bool last_lost = false;
    double max_age_s = 0.0;
    int ordinal = -1;         // index among the receiving agent's neighbour links (-1: the leader)
    protocol::OutLink out{};  // the sender's side of the link: receiver and key
    SilenceLog silence{};
  };
  // The metrics window's samples.
  struct Window {
    std::vector<std::vector<double>> errors;  // per agent, samples in the metrics window
    std::vector<std::vector<double>> orientation_errors;
    std::vector<std::vector<double>> energy_indexes;
    std::vector<std::vector<double>> errors_x;
    std::vector<double> velocity_error_sq;  // per agent, sum over the window
    std::vector<double> selected_sum;
    std::vector<std::size_t> samples;
    std::vector<double> initial_error;
  };

  void record(std::span<double> row) const;

  void build_links();
  void add_estimation_columns(std::vector<std::string>& cols, const std::string& p, int n) const;
  void record_estimation(std::size_t i, std::span<double> row, std::size_t& c) const;
  void accumulate(double t, bool sample);
  void finish_agent(std::size_t i, const CsvTable& table, RunResult& result) const;
  double best_lag(const CsvTable& t, std::size_t agent) const;
  TransitionMetrics transition_of(const CsvTable& t, std::size_t agent) const;

  const Scenario& sc_;
  const ControllerSpec& controller_;
  Graph graph_;
  LeaderTrajectory leader_;
  std::vector<std::unique_ptr<ConsensusAgentBase>> agents_;
  std::vector<std::unique_ptr<Link>> links_;
  std::vector<protocol::AgentOutbox> outboxes_;   // [0] the leader, [i + 1] follower i
  std::vector<protocol::StateMessage> messages_;  // this period's, per outbox
  control::AgentState leader_state_{};
  std::optional<double> leader_non_finite_s_;
  TimeNs now_ = 0;
  bool sliding_mode_ = false;  // record the NTSM internals
  bool adaptive_ = false;      // and the adaptive ones
  bool estimating_ = false;    // the §4.3 estimator internals
  bool energy_ = false;        // energy indexes
  bool selecting_ = false;     // selection indexes per link
  Window window_;
  std::vector<AgentResult> agent_results_;
  RunAuth auth_;  // the agent indexes: the leader 0, follower j j + 1
};

}  // namespace antsm::sil
