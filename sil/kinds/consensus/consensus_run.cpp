#include "sil/kinds/consensus/consensus_run.hpp"

#include "firmware/math/quaternion.hpp"
#include "firmware/model/phantom_omni.hpp"
#include "firmware/model/two_link_planar.hpp"
#include "sil/kinds/channel_capacity.hpp"
#include "sil/report/phase_lag.hpp"
#include "sil/scenario/toml_reader.hpp"
#include "sil/sim/run_size.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace antsm::sil {

double orientation_error(const Quatd& xi, const Quatd& xi0) {
  return math::alignment_error<double>(math::quaternion_error<double>(xi, xi0)).norm();
}

namespace {

bool finite(const control::AgentState& s) {
  return s.pose.allFinite() && s.pose_rate.allFinite() && s.pose_accel.allFinite();
}

// The links into follower i in the graph's order: the leader, then the neighbours j.
std::vector<InLink> links_into(const Graph& g, int i) {
  std::vector<InLink> in;
  for (int j = -1; j < g.followers(); ++j) {
    const double w = j < 0 ? g.b(i) : g.a(i, j);
    if (w > 0.0) {
      in.push_back(InLink{j, w});
    }
  }
  return in;
}

// The leader 0 and follower j j + 1: the packets' sender and receiver fields.
std::vector<std::uint8_t> consensus_agent_indexes(const Scenario& sc) {
  std::vector<std::uint8_t> a;
  for (std::size_t k = 0; k <= sc.arms.size(); ++k) {
    a.push_back(static_cast<std::uint8_t>(k));
  }
  return a;
}

std::unique_ptr<ConsensusAgentBase> make_agent(const Scenario& sc, const ArmSpec& a,
                                               std::uint64_t seed, std::vector<InLink> links,
                                               const LeaderTrajectory& leader,
                                               const BusTapFactory& taps) {
  BusTap tap = tap_of(taps, a.name);
  if (a.model == ArmKind::kOmni) {
    return std::make_unique<ConsensusAgent<model::PhantomOmni>>(sc, a, seed, std::move(links),
                                                                leader, std::move(tap));
  }
  return std::make_unique<ConsensusAgent<model::TwoLinkPlanar>>(sc, a, seed, std::move(links),
                                                                leader, std::move(tap));
}

}  // namespace

ConsensusRun::ConsensusRun(const Scenario& sc, const BusTapFactory& taps)
    : sc_(sc),
      controller_(spec_of<ConsensusSpec>(sc).controller),
      graph_(sc.network.adjacency, sc.network.leader_weights, "network"),
      leader_(spec_of<ConsensusSpec>(sc).leader),
      sliding_mode_(controller_.kind == ControllerKind::kNtsm ||
                    controller_.kind == ControllerKind::kAdaptiveNtsm),
      adaptive_(controller_.kind == ControllerKind::kAdaptiveNtsm),
      estimating_(controller_.estimator.enabled),
      energy_(!controller_.energy.damping.empty()),
      selecting_(controller_.selection.enabled),
      auth_(sc, consensus_agent_indexes(sc)) {
  for (std::size_t i = 0; i < sc.arms.size(); ++i) {
    std::vector<InLink> in = links_into(graph_, static_cast<int>(i));
    const auto neighbours =
        std::count_if(in.begin(), in.end(), [](const InLink& l) { return l.from >= 0; });
    if (neighbours > control::kMaxNeighbours) {
      throw ScenarioError(
          sc.file + ": follower " + sc.arms[i].name + " has " + std::to_string(neighbours) +
          " neighbours; the firmware supports at most " + std::to_string(control::kMaxNeighbours));
    }
    agents_.push_back(
        make_agent(sc, sc.arms[i], stream_seed(sc.seed, 100 + i), std::move(in), leader_, taps));
  }
  for (std::size_t a = 0; a <= agents_.size(); ++a) {
    outboxes_.emplace_back(static_cast<std::uint8_t>(a));
  }
  messages_.resize(outboxes_.size());
  build_links();
  Window& w = window_;
  const std::size_t n = agents_.size();
  w.errors.resize(n);
  w.orientation_errors.resize(n);
  w.energy_indexes.resize(n);
  w.errors_x.resize(n);
  w.velocity_error_sq.assign(n, 0.0);
  w.selected_sum.assign(n, 0.0);
  w.samples.assign(n, 0);
  // The window is sampled on the record grid (accumulate).
  const std::size_t samples = window_rows(sc);
  for (auto* v : {&w.errors, &w.orientation_errors, &w.energy_indexes, &w.errors_x}) {
    for (auto& e : *v) {
      e.reserve(samples);
    }
  }
  agent_results_.resize(n);
}

void ConsensusRun::build_links() {
  const std::size_t capacity = channel_capacity(sc_);
  std::uint64_t stream = 1000;
  for (std::size_t i = 0; i < agents_.size(); ++i) {
    int ordinal = 0;
    const auto& in = agents_[i]->links();
    for (std::size_t k = 0; k < in.size(); ++k) {
      // Agent indexes: the leader 0, follower j j + 1 (the packets' sender and receiver).
      const auto from = static_cast<std::uint8_t>(in[k].from + 1);
      const auto to = static_cast<std::uint8_t>(i + 1);
      agents_[i]->inbox(k).set_policy(auth_.inbox(from, to, sc_.network.delay));
      links_.push_back(std::make_unique<Link>(
          Link{in[k].from, static_cast<int>(i), k,
               Channel<WireBytes>(sc_.network.delay, sc_.network.loss,
                                  stream_seed(sc_.seed, stream++), capacity),
               false, 0.0, in[k].from < 0 ? -1 : ordinal, auth_.out(from, to), SilenceLog{}}));
      if (in[k].from >= 0) {
        ++ordinal;
      }
    }
  }
}

// Steps 1-4 of a control period (consensus_run.hpp); the plants advance in advance().
void ConsensusRun::control(const PeriodTick& tick, std::span<double> row) {
  now_ = tick.now;
  for (auto& link : links_) {
    Link& l = *link;
    auto& inbox = agents_[static_cast<std::size_t>(l.to)]->inbox(l.inbox);
    InboxDelivery<protocol::StateMessage> rx(inbox, tick.now);
    l.channel.deliver(tick.now, rx);
    l.silence.observe(inbox, tick.now);
    if (inbox.has_value()) {
      l.max_age_s = std::max(l.max_age_s, to_seconds(inbox.age(tick.now)));
    }
  }
  for (auto& a : agents_) {
    a->control(tick.now);
  }
  leader_state_ = leader_.at(tick.t_s);
  if (!leader_non_finite_s_ && !finite(leader_state_)) {
    leader_non_finite_s_ = tick.t_s;
  }
  if (tick.send) {
    // One message per agent and period, signed for each of its outgoing links.
    for (std::size_t a = 0; a < outboxes_.size(); ++a) {
      messages_[a] = protocol::StateMessage{a == 0 ? leader_state_ : agents_[a - 1]->published()};
    }
    for (auto& l : links_) {
      const std::size_t outbox = l->from < 0 ? 0 : static_cast<std::size_t>(l->from) + 1;
      l->last_lost =
          l->channel.send(tick.now, encode_for_wire(outboxes_[outbox], tick.now, messages_[outbox],
                                                    l->out)) != SendResult::kQueued;
    }
  }
  accumulate(tick.t_s, tick.record);
  if (!row.empty()) {
    record(row);
  }
}

void ConsensusRun::advance(const PeriodTick& tick) {
  for (std::size_t i = 0; i < agents_.size(); ++i) {
    if (!agents_[i]->advance(tick.t_s, sc_.control_period_s)) {
      agent_results_[i].diverged = true;
    }
  }
}

// Statistics are taken on the record grid (output.record_period_s), as the thesis's "4000
// data" per dataset; maxima and the convergence time on every control step.
void ConsensusRun::accumulate(double t, bool sample) {
  Window& w = window_;
  const Vec3 p0 = leader_state_.position();
  if (w.initial_error.empty()) {
    for (const auto& a : agents_) {
      w.initial_error.push_back((a->true_position() - p0).norm());
    }
  }
  for (std::size_t i = 0; i < agents_.size(); ++i) {
    const ConsensusAgentBase& a = *agents_[i];
    AgentResult& r = agent_results_[i];
    const double e = (a.true_position() - p0).norm();
    if (e > sc_.convergence_fraction * w.initial_error[i]) {
      r.convergence_s = t;
    }
    if (sample && t >= sc_.metrics_from_s - 1e-12 && t <= sc_.metrics_to_s + 1e-12) {
      w.errors[i].push_back(e);
      w.orientation_errors[i].push_back(
          orientation_error(a.true_orientation(), leader_state_.orientation()));
      w.errors_x[i].push_back(std::fabs(a.true_position()(0) - p0(0)));
      const node::ConsensusDiagnostics<3>& d = a.diagnostics();
      w.energy_indexes[i].push_back(d.energy_index);
      w.velocity_error_sq[i] += a.velocity_error().squaredNorm();
      const int links = d.neighbour_links;
      double selected = 0.0;
      for (std::size_t k = 0; k < static_cast<std::size_t>(links); ++k) {
        selected += d.omega[k];
      }
      w.selected_sum[i] += links > 0 ? selected / static_cast<double>(links) : 0.0;
      ++w.samples[i];
    }
    r.final_error = e;
    r.max_abs_torque = r.max_abs_torque.cwiseMax(a.applied_torque().cwiseAbs());
    r.saturated_fraction += a.law().status == control::StepStatus::kSaturated ? 1.0 : 0.0;
    r.rejected_steps += a.law().status == control::StepStatus::kRejectedNonFinite ? 1U : 0U;
  }
}

void ConsensusRun::finish(const CsvTable& timeseries, RunResult& result) {
  for (const auto& l : links_) {
    result.links.push_back(link_result(
        l->from < 0 ? "leader" : sc_.arms[static_cast<std::size_t>(l->from)].name,
        sc_.arms[static_cast<std::size_t>(l->to)].name,
        l->from < 0 ? graph_.b(l->to) : graph_.a(l->to, l->from), l->channel.stats(),
        agents_[static_cast<std::size_t>(l->to)]->inbox(l->inbox), l->max_age_s, l->silence));
  }
  std::vector<double> pooled;
  for (const auto& e : window_.errors) {
    pooled.insert(pooled.end(), e.begin(), e.end());
  }
  result.pooled_error = box_stats(pooled);
  result.agents = agent_results_;
  for (std::size_t i = 0; i < agents_.size(); ++i) {
    finish_agent(i, timeseries, result);
  }
  result.detail = ConsensusResult{graph_.report(), leader_non_finite_s_};
}

void ConsensusRun::finish_agent(std::size_t i, const CsvTable& table, RunResult& result) const {
  const Window& w = window_;
  AgentResult& r = result.agents[i];
  const ConsensusAgentBase& a = *agents_[i];
  r.name = sc_.arms[i].name;
  r.model = name_of(sc_.arms[i].model);
  r.error = box_stats(w.errors[i]);
  r.orientation_error = box_stats(w.orientation_errors[i]);
  r.error_x = box_stats(w.errors_x[i]);
  r.lag_s = best_lag(table, i);
  if (sc_.transition_axis >= 0) {
    r.transition = transition_of(table, i);
  }
  r.saturated_fraction /= static_cast<double>(result.control_steps);
  r.bus = a.bus_stats();
  const double samples = static_cast<double>(std::max<std::size_t>(1, w.samples[i]));
  if (energy_) {
    r.energy_index = box_stats(w.energy_indexes[i]);
  }
  r.selected_fraction = w.selected_sum[i] / samples;
  if (estimating_) {
    r.estimated = true;
    const ArmSpec& arm = sc_.arms[i];
    for (int k = 0; k < a.dof(); ++k) {
      const auto uk = static_cast<std::size_t>(k);
      r.measurement_variance_true(k) = arm.noise_std[uk] * arm.noise_std[uk];
      r.position_intensity_true(k) =
          arm.position_diffusion.empty() ? 0.0 : arm.position_diffusion[uk];
    }
    r.measurement_variance_estimate = a.measurement_variance();
    r.position_intensity_estimate = a.position_intensity();
    r.velocity_error_rms = std::sqrt(w.velocity_error_sq[i] / samples);
    r.covariance_repairs = a.covariance_repairs();
    r.covariance_resets = a.covariance_resets();
  }
}

// The best-fit lag of an agent behind the leader over the metrics window, on the record grid
// (sil/report/phase_lag.hpp), searched from 1 s ahead to 2 s behind.
double ConsensusRun::best_lag(const CsvTable& t, std::size_t agent) const {
  const std::size_t n = t.row_count();
  if (n < 4) {
    return 0.0;
  }
  const std::size_t cx = t.column(sc_.arms[agent].name + "_x");
  const std::size_t lx = t.column("L_x");
  const double dt = t.at(1, 0) - t.at(0, 0);
  LagWindow w;
  while (w.first < n && t.at(w.first, 0) < sc_.metrics_from_s) {
    ++w.first;
  }
  w.last = w.first;  // the time column increases
  while (w.last < n && t.at(w.last, 0) <= sc_.metrics_to_s) {
    ++w.last;
  }
  w.max_ahead = std::lround(1.0 / dt);
  w.max_back = std::lround(2.0 / dt);
  PathColumns x;
  PathColumns l;
  for (std::size_t d = 0; d < 3; ++d) {
    x[d].resize(n);
    l[d].resize(n);
    for (std::size_t r = 0; r < n; ++r) {
      x[d][r] = t.at(r, cx + d);
      l[d][r] = t.at(r, lx + d);
    }
  }
  return static_cast<double>(best_lag_samples(x, l, w)) * dt;
}

TransitionMetrics ConsensusRun::transition_of(const CsvTable& table, std::size_t agent) const {
  const std::size_t n = table.row_count();
  const auto axis = static_cast<std::size_t>(sc_.transition_axis);
  const std::size_t col = table.column(sc_.arms[agent].name + "_x") + axis;
  const std::size_t lcol = table.column("L_x") + axis;
  std::vector<double> t(n);
  std::vector<double> y(n);
  for (std::size_t r = 0; r < n; ++r) {
    t[r] = table.at(r, 0);
    y[r] = table.at(r, col);
  }
  // From the arm's initial coordinate to the leader's final one (a step reference).
  return transition_metrics(t, y, y.front(), table.at(n - 1, lcol), 0.05, sc_.transition_split_s);
}

}  // namespace antsm::sil
