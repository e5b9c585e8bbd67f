#include "sil/sim/simulation.hpp"

#include "firmware/math/quaternion.hpp"
#include "firmware/model/phantom_omni.hpp"
#include "firmware/model/two_link_planar.hpp"
#include "sil/net/agent_wire.hpp"
#include "sil/scenario/toml_reader.hpp"
#include "sil/sim/period_loop.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace antsm::sil {

struct Simulation::Link {
  int from;  // -1: leader
  int to;
  Channel<WireBytes> channel;  // the encoded agent packets (sil/net/agent_wire.hpp)
  Receiver* receiver;
  DecodingReceiver decoder;
  bool last_lost = false;
  double max_age_s = 0.0;
  int ordinal = -1;  // index among the receiving agent's neighbour links (-1: the leader)
  std::uint32_t sequence = 0;
};

namespace {

// Distance of xi_i (x) xi_0* from the nearer of +-xi^I (Lemma 3.2, (4.10)).
double orientation_error(const Quatd& xi, const Quatd& xi0) {
  return math::alignment_error<double>(math::quaternion_error<double>(xi, xi0)).norm();
}

std::size_t channel_capacity(const Scenario& sc) {
  // Packets in flight at once: the longest delay over the packet period, with margin.
  const double n = sc.network.delay.max_delay_s() / sc.network.packet_period_s;
  return static_cast<std::size_t>(std::ceil(n)) + 8U;
}

std::unique_ptr<FollowerBase> make_follower(const Scenario& sc, const ArmSpec& a,
                                            std::uint64_t seed, const BusTapFactory& taps) {
  BusTap tap = taps ? taps(a.name) : BusTap{};
  if (a.model == ArmKind::kOmni) {
    return std::make_unique<Follower<model::PhantomOmni>>(sc, a, seed, std::move(tap));
  }
  return std::make_unique<Follower<model::TwoLinkPlanar>>(sc, a, seed, std::move(tap));
}

}  // namespace

Simulation::Simulation(Scenario scenario, const BusTapFactory& taps)
    : sc_(std::move(scenario)),
      graph_(sc_.network.adjacency, sc_.network.leader_weights, "network"),
      leader_(sc_.leader),
      table_({}, 0),
      sliding_mode_(sc_.controller.kind == ControllerKind::kNtsm ||
                    sc_.controller.kind == ControllerKind::kAdaptiveNtsm),
      adaptive_(sc_.controller.kind == ControllerKind::kAdaptiveNtsm),
      estimating_(sc_.controller.estimator.enabled),
      energy_(!sc_.controller.energy.damping.empty()),
      selecting_(sc_.controller.selection.enabled) {
  for (std::size_t i = 0; i < sc_.arms.size(); ++i) {
    agents_.push_back(make_follower(sc_, sc_.arms[i], stream_seed(sc_.seed, 100 + i), taps));
  }
  build_links();
  build_columns();
  errors_.resize(agents_.size());
  orientation_errors_.resize(agents_.size());
  energy_indexes_.resize(agents_.size());
  errors_x_.resize(agents_.size());
  velocity_error_sq_.assign(agents_.size(), 0.0);
  selected_sum_.assign(agents_.size(), 0.0);
  window_samples_.assign(agents_.size(), 0);
  const auto window =
      static_cast<std::size_t>((sc_.metrics_to_s - sc_.metrics_from_s) / sc_.control_period_s) + 2;
  for (auto& e : errors_) {
    e.reserve(window);
  }
  for (auto& e : orientation_errors_) {
    e.reserve(window);
  }
  for (auto& e : energy_indexes_) {
    e.reserve(window);
  }
  for (auto& e : errors_x_) {
    e.reserve(window);
  }
  result_.graph = graph_.report();
  result_.agents.resize(agents_.size());
}

Simulation::~Simulation() = default;

void Simulation::build_links() {
  const int n = graph_.followers();
  const std::size_t capacity = channel_capacity(sc_);
  std::uint64_t stream = 1000;
  for (int i = 0; i < n; ++i) {
    auto& in = agents_[static_cast<std::size_t>(i)]->links();
    int count = 0;
    for (int j = -1; j < n; ++j) {
      const double w = j < 0 ? graph_.b(i) : graph_.a(i, j);
      if (w > 0.0) {
        in.push_back(InLink{j, w, Receiver{}});
        if (j >= 0) {
          ++count;
        }
      }
    }
    if (count > control::kMaxNeighbours) {
      throw ScenarioError(sc_.file + ": follower " + sc_.arms[static_cast<std::size_t>(i)].name +
                          " has " + std::to_string(count) +
                          " neighbours; the firmware supports at most " +
                          std::to_string(control::kMaxNeighbours));
    }
  }
  for (int i = 0; i < n; ++i) {
    int ordinal = 0;
    for (auto& l : agents_[static_cast<std::size_t>(i)]->links()) {
      links_.push_back(std::make_unique<Link>(
          Link{l.from, i,
               Channel<WireBytes>(sc_.network.delay, sc_.network.loss,
                                  stream_seed(sc_.seed, stream++), capacity),
               &l.receiver, DecodingReceiver(l.receiver), false, 0.0, l.from < 0 ? -1 : ordinal}));
      if (l.from >= 0) {
        ++ordinal;
      }
    }
  }
}

// The §4.3 columns of one agent (name prefix p, n joints).
void Simulation::add_estimation_columns(std::vector<std::string>& cols, const std::string& p,
                                        int n) const {
  if (energy_) {
    cols.push_back(p + "varpi");
    cols.push_back(p + "E");
  }
  if (!estimating_) {
    return;
  }
  for (int k = 1; k <= n; ++k) {
    cols.push_back(p + "R" + std::to_string(k));
    cols.push_back(p + "R" + std::to_string(k) + "_ref");
  }
  for (int k = 1; k <= n; ++k) {
    cols.push_back(p + "Vq" + std::to_string(k));
  }
  cols.push_back(p + "qd_err");
  for (int k = 1; k <= n; ++k) {
    cols.push_back(p + "qm" + std::to_string(k));
    cols.push_back(p + "qhat" + std::to_string(k));
  }
}

// The §4.3 values of agent i, in the order of add_estimation_columns().
void Simulation::record_estimation(std::size_t i, std::size_t& c) {
  const FollowerBase& a = *agents_[i];
  const LawDiagnostics& d = a.diagnostics();
  if (energy_) {
    row_[c++] = d.energy_index;
    row_[c++] = d.stored_energy;
  }
  if (!estimating_) {
    return;
  }
  for (int k = 0; k < a.dof(); ++k) {
    const double sd = sc_.arms[i].noise_std[static_cast<std::size_t>(k)];
    row_[c++] = d.measurement_variance(k);
    row_[c++] = sd * sd;
  }
  for (int k = 0; k < a.dof(); ++k) {
    row_[c++] = d.position_process_intensity(k);
  }
  row_[c++] = d.velocity_error.norm();
  for (int k = 0; k < a.dof(); ++k) {
    row_[c++] = d.measured_angles(k);
    row_[c++] = d.estimated_angles(k);
  }
}

void Simulation::build_columns() {
  std::vector<std::string> cols{"t_s", "L_x", "L_y", "L_z"};
  for (std::size_t i = 0; i < agents_.size(); ++i) {
    const std::string p = sc_.arms[i].name + "_";
    const int n = agents_[i]->dof();
    for (int k = 1; k <= n; ++k) {
      cols.push_back(p + "q" + std::to_string(k));
    }
    for (const char* c : {"x", "y", "z"}) {
      cols.push_back(p + c);
    }
    cols.push_back(p + "e");
    cols.push_back(p + "eo");
    for (int k = 1; k <= n; ++k) {
      cols.push_back(p + "tau" + std::to_string(k));
    }
    if (sliding_mode_) {
      cols.push_back(p + "s");
      cols.push_back(p + "kappa");
    }
    if (adaptive_) {
      for (const char* c : {"theta", "Bsd", "Bae", "Btv"}) {
        cols.push_back(p + c);
      }
    }
    add_estimation_columns(cols, p, n);
  }
  for (const auto& l : links_) {
    const std::string name =
        (l->from < 0 ? std::string("L") : sc_.arms[static_cast<std::size_t>(l->from)].name) +
        "_to_" + sc_.arms[static_cast<std::size_t>(l->to)].name;
    cols.push_back(name + "_age_ms");
    cols.push_back(name + "_lost");
    if (selecting_ && l->from >= 0) {
      cols.push_back(name + "_omega");
    }
  }
  const auto rows = static_cast<std::size_t>(sc_.duration_s / sc_.record_period_s) + 2;
  table_ = CsvTable(std::move(cols), rows);
  row_.assign(table_.column_count(), 0.0);
}

void Simulation::record(double t, const control::AgentState& l) {
  std::size_t c = 0;
  row_[c++] = t;
  for (int k = 0; k < 3; ++k) {
    row_[c++] = l.pose(k);
  }
  for (const auto& a : agents_) {
    const Vec3 q = a->joint_angles();
    for (int k = 0; k < a->dof(); ++k) {
      row_[c++] = q(k);
    }
    const Vec3 p = a->true_position();
    for (int k = 0; k < 3; ++k) {
      row_[c++] = p(k);
    }
    row_[c++] = (p - l.position()).norm();
    row_[c++] = orientation_error(a->true_orientation(), l.orientation());
    const Vec3 tau = a->applied_torque();
    for (int k = 0; k < a->dof(); ++k) {
      row_[c++] = tau(k);
    }
    const LawDiagnostics& d = a->diagnostics();
    if (sliding_mode_) {
      row_[c++] = d.s_norm;
      row_[c++] = d.kappa;
    }
    if (adaptive_) {
      row_[c++] = d.theta_hat;
      row_[c++] = d.b_sd;
      row_[c++] = d.b_ae;
      row_[c++] = d.b_tv;
    }
    record_estimation(static_cast<std::size_t>(&a - agents_.data()), c);
  }
  const auto now = static_cast<TimeNs>(std::llround(t * 1e9));
  for (const auto& lk : links_) {
    row_[c++] = lk->receiver->has_value() ? 1e3 * to_seconds(lk->receiver->age(now)) : std::nan("");
    row_[c++] = lk->last_lost ? 1.0 : 0.0;
    if (selecting_ && lk->from >= 0) {
      row_[c++] = agents_[static_cast<std::size_t>(lk->to)]
                      ->diagnostics()
                      .omega[static_cast<std::size_t>(lk->ordinal)];
    }
  }
  if (c != row_.size()) {
    throw std::logic_error("time-series row filled with " + std::to_string(c) + " of " +
                           std::to_string(row_.size()) + " values");
  }
  table_.append(row_);
}

// Statistics are taken on the record grid (output.record_period_s), as the thesis's "4000
// data" per dataset; maxima and the convergence time on every control step.
void Simulation::accumulate(double t, const control::AgentState& leader, bool sample) {
  const Vec3 p0 = leader.position();
  if (initial_error_.empty()) {
    for (const auto& a : agents_) {
      initial_error_.push_back((a->true_position() - p0).norm());
    }
  }
  for (std::size_t i = 0; i < agents_.size(); ++i) {
    auto& a = *agents_[i];
    auto& r = result_.agents[i];
    const double e = (a.true_position() - p0).norm();
    if (e > sc_.convergence_fraction * initial_error_[i]) {
      r.convergence_s = t;
    }
    if (sample && t >= sc_.metrics_from_s - 1e-12 && t <= sc_.metrics_to_s + 1e-12) {
      errors_[i].push_back(e);
      orientation_errors_[i].push_back(
          orientation_error(a.true_orientation(), leader.orientation()));
      errors_x_[i].push_back(std::fabs(a.true_position()(0) - p0(0)));
      const LawDiagnostics& d = a.diagnostics();
      energy_indexes_[i].push_back(d.energy_index);
      velocity_error_sq_[i] += d.velocity_error.squaredNorm();
      const auto links = static_cast<double>(std::count_if(
          a.links().begin(), a.links().end(), [](const InLink& l) { return l.from >= 0; }));
      double selected = 0.0;
      for (std::size_t k = 0; k < static_cast<std::size_t>(links); ++k) {
        selected += d.omega[k];
      }
      selected_sum_[i] += links > 0.0 ? selected / links : 0.0;
      ++window_samples_[i];
    }
    r.final_error = e;
    r.max_abs_torque = r.max_abs_torque.cwiseMax(a.applied_torque().cwiseAbs());
    r.saturated_fraction += a.saturated() ? 1.0 : 0.0;
    r.rejected_steps += a.rejected() ? 1U : 0U;
  }
}

// Steps 1-4 of a control period (see simulation.hpp); the plants advance in run().
void Simulation::exchange_and_control(TimeNs now, bool send, bool rec) {
  const double t = to_seconds(now);
  for (auto& link : links_) {
    Link& l = *link;
    l.channel.deliver(now, l.decoder);
    if (l.receiver->has_value()) {
      l.max_age_s = std::max(l.max_age_s, to_seconds(l.receiver->age(now)));
    }
  }
  for (auto& a : agents_) {
    a->control(now, leader_);
  }
  const control::AgentState leader_state = leader_.at(t);
  if (send) {
    for (auto& l : links_) {
      const control::AgentState& s =
          l->from < 0 ? leader_state : agents_[static_cast<std::size_t>(l->from)]->published();
      // Sender 0 is the leader, follower i is i + 1 (the agent packet's sender field).
      const auto sender = static_cast<std::uint8_t>(l->from + 1);
      l->last_lost = l->channel.send(now, encode_for_wire(sender, l->sequence++, now, s)) !=
                     SendResult::kQueued;
    }
  }
  accumulate(t, leader_state, rec);
  if (rec) {
    record(t, leader_state);
  }
}

void Simulation::run(const std::function<void(double)>& progress) {
  run_periods(
      sc_, progress, result_,
      [this](const PeriodTick& p) { exchange_and_control(p.now, p.send, p.record); },
      [this](const PeriodTick& p) {
        for (std::size_t i = 0; i < agents_.size(); ++i) {
          if (!agents_[i]->advance(p.t_s, sc_.control_period_s)) {
            result_.agents[i].diverged = true;
          }
        }
      });
  finish();
  if (progress) {
    progress(1.0);
  }
}

double Simulation::best_lag(std::size_t agent) const {
  const CsvTable& t = table_;
  const std::size_t n = t.row_count();
  if (n < 4) {
    return 0.0;
  }
  const std::string p = sc_.arms[agent].name + "_";
  const std::size_t cx = t.column(p + "x");
  const std::size_t lx = t.column("L_x");
  const double dt = t.at(1, 0) - t.at(0, 0);
  std::size_t first = 0;
  while (first < n && t.at(first, 0) < sc_.metrics_from_s) {
    ++first;
  }
  const auto max_back = static_cast<long>(std::lround(2.0 / dt));
  const auto max_ahead = static_cast<long>(std::lround(1.0 / dt));
  double best = 1e300;
  long best_k = 0;
  for (long k = -max_ahead; k <= max_back; ++k) {
    double sum = 0.0;
    std::size_t count = 0;
    for (std::size_t r = first; r < n; ++r) {
      const long src = static_cast<long>(r) - k;
      if (src < 0 || src >= static_cast<long>(n) || t.at(r, 0) > sc_.metrics_to_s) {
        continue;
      }
      for (std::size_t d = 0; d < 3; ++d) {
        const double e = t.at(r, cx + d) - t.at(static_cast<std::size_t>(src), lx + d);
        sum += e * e;
      }
      ++count;
    }
    if (count > 0 && sum / static_cast<double>(count) < best) {
      best = sum / static_cast<double>(count);
      best_k = k;
    }
  }
  return static_cast<double>(best_k) * dt;
}

TransitionMetrics Simulation::transition_of(std::size_t agent) const {
  const std::size_t n = table_.row_count();
  const auto axis = static_cast<std::size_t>(sc_.transition_axis);
  const std::size_t col = table_.column(sc_.arms[agent].name + "_x") + axis;
  const std::size_t lcol = table_.column("L_x") + axis;
  std::vector<double> t(n);
  std::vector<double> y(n);
  for (std::size_t r = 0; r < n; ++r) {
    t[r] = table_.at(r, 0);
    y[r] = table_.at(r, col);
  }
  // From the arm's initial coordinate to the leader's final one (a step reference).
  return transition_metrics(t, y, y.front(), table_.at(n - 1, lcol), 0.05, sc_.transition_split_s);
}

void Simulation::finish() {
  for (const auto& l : links_) {
    LinkResult lr;
    lr.from = l->from < 0 ? "leader" : sc_.arms[static_cast<std::size_t>(l->from)].name;
    lr.to = sc_.arms[static_cast<std::size_t>(l->to)].name;
    lr.weight = l->from < 0 ? graph_.b(l->to) : graph_.a(l->to, l->from);
    lr.stats = l->channel.stats();
    lr.stale = l->receiver->stale();
    lr.rejected = l->decoder.rejected();
    lr.max_age_s = l->max_age_s;
    result_.links.push_back(lr);
  }
  std::vector<double> pooled;
  for (const auto& e : errors_) {
    pooled.insert(pooled.end(), e.begin(), e.end());
  }
  result_.pooled_error = box_stats(pooled);
  for (std::size_t i = 0; i < agents_.size(); ++i) {
    auto& r = result_.agents[i];
    r.name = sc_.arms[i].name;
    r.model = name_of(sc_.arms[i].model);
    r.error = box_stats(errors_[i]);
    r.orientation_error = box_stats(orientation_errors_[i]);
    r.error_x = box_stats(errors_x_[i]);
    r.lag_s = best_lag(i);
    if (sc_.transition_axis >= 0) {
      r.transition = transition_of(i);
    }
    r.saturated_fraction /= static_cast<double>(result_.control_steps);
    r.bus = agents_[i]->bus_stats();
    const LawDiagnostics& d = agents_[i]->diagnostics();
    const double samples = static_cast<double>(std::max<std::size_t>(1, window_samples_[i]));
    if (energy_) {
      r.energy_index = box_stats(energy_indexes_[i]);
    }
    r.selected_fraction = selected_sum_[i] / samples;
    if (estimating_) {
      r.estimated = true;
      const ArmSpec& arm = sc_.arms[i];
      for (int k = 0; k < agents_[i]->dof(); ++k) {
        const auto uk = static_cast<std::size_t>(k);
        r.measurement_variance_true(k) = arm.noise_std[uk] * arm.noise_std[uk];
        r.position_intensity_true(k) =
            arm.position_diffusion.empty() ? 0.0 : arm.position_diffusion[uk];
      }
      r.measurement_variance_estimate = d.measurement_variance;
      r.position_intensity_estimate = d.position_process_intensity;
      r.velocity_error_rms = std::sqrt(velocity_error_sq_[i] / samples);
      r.covariance_repairs = d.covariance_repairs;
      r.covariance_resets = d.covariance_resets;
    }
  }
}

}  // namespace antsm::sil
