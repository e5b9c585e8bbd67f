#include "sil/sim/teleop_simulation.hpp"

#include "sil/common/random.hpp"
#include "sil/sim/period_loop.hpp"
#include "sil/sim/teleop_stations.hpp"

#include <algorithm>
#include <cmath>

namespace antsm::sil {

namespace {

const ArmSpec& arm_named(const Scenario& sc, const std::string& name) {
  return *std::find_if(sc.arms.begin(), sc.arms.end(),
                       [&](const ArmSpec& a) { return a.name == name; });
}

std::size_t channel_capacity(const Scenario& sc) {
  const double n = sc.network.delay.max_delay_s() / sc.network.packet_period_s;
  return static_cast<std::size_t>(std::ceil(n)) + 8U;
}

}  // namespace

struct TeleopSimulation::State {
  State(const Scenario& sc, const ArmSpec& m, const ArmSpec& s)
      : master(sc, m, stream_seed(sc.seed, 100),
               Vec3(m.human_force[0](0.0), m.human_force[1](0.0), m.human_force[2](0.0))),
        slave(sc, s, stream_seed(sc.seed, 101)),
        to_slave(sc.network.delay, sc.network.loss, stream_seed(sc.seed, 1000),
                 channel_capacity(sc)),
        to_master(sc.network.delay, sc.network.loss, stream_seed(sc.seed, 1001),
                  channel_capacity(sc)),
        human(m.human_force) {}

  MasterStation master;
  SlaveStation slave;
  Channel<MasterPacket> to_slave;  // T1
  Channel<SlavePacket> to_master;  // T2
  HoldLastReceiver<MasterPacket> at_slave;
  HoldLastReceiver<SlavePacket> at_master;
  std::vector<Expression> human;
  std::vector<double> row;  // the time-series row being recorded
  Vec3 f_h = Vec3::Zero();
  TimeNs now = 0;
  // Metrics window accumulators.
  std::vector<double> error_components;   // x_s - x_m, pooled over x, y, z
  std::vector<double> master_components;  // x_m - x_r
  std::vector<double> error_norms;
  std::vector<double> master_norms;
  std::vector<double> force_errors;
  Vec3 motion_sum = Vec3::Zero();  // x_m
  Vec3 motion_sq = Vec3::Zero();
  Vec3 error_sum = Vec3::Zero();
  Vec3 error_sq = Vec3::Zero();
  std::size_t window = 0;
  double saturated_master = 0.0;
  double saturated_slave = 0.0;
  std::uint64_t rejected_master = 0;
  std::uint64_t rejected_slave = 0;
  Vec3 max_tau_master = Vec3::Zero();
  Vec3 max_tau_slave = Vec3::Zero();
  double max_age_t1 = 0.0;
  double max_age_t2 = 0.0;
  double b_sd_max = 0.0;
  double b_a_max = 0.0;
};

TeleopSimulation::TeleopSimulation(Scenario scenario)
    : sc_(std::move(scenario)),
      st_(std::make_unique<State>(sc_, arm_named(sc_, sc_.teleop->master),
                                  arm_named(sc_, sc_.teleop->slave))),
      table_({}, 0) {
  const std::string m = sc_.teleop->master;
  const std::string s = sc_.teleop->slave;
  std::vector<std::string> cols{"t"};
  const auto add3 = [&](const std::string& p) {
    for (const char* a : {"x", "y", "z"}) {
      cols.push_back(p + a);
    }
  };
  add3(m + "_");
  add3(m + "_r_");
  add3(s + "_");
  add3(s + "_e_");
  for (const std::string& who : {m, s}) {
    for (const char* j : {"1", "2", "3"}) {
      cols.push_back(who + "_tau" + j);
    }
    cols.push_back(who + "_s_norm");
    cols.push_back(who + "_theta");
  }
  cols.push_back(s + "_Bsd");
  cols.push_back(s + "_Ba");
  add3("fe_");
  add3("fhat_");
  add3("fh_");
  cols.emplace_back("T1_age_ms");
  cols.emplace_back("T2_age_ms");
  const auto rows = static_cast<std::size_t>(sc_.duration_s / sc_.record_period_s) + 2;
  table_ = CsvTable(cols, rows);
  st_->row.reserve(cols.size());
  const auto window =
      static_cast<std::size_t>((sc_.metrics_to_s - sc_.metrics_from_s) / sc_.control_period_s) + 2;
  st_->error_components.reserve(3 * window);
  st_->master_components.reserve(3 * window);
  st_->error_norms.reserve(window);
  st_->master_norms.reserve(window);
  st_->force_errors.reserve(window);
  result_.agents.resize(2);
  result_.agents[0].name = m;
  result_.agents[1].name = s;
  for (auto& a : result_.agents) {
    a.model = "omni";
  }
}

TeleopSimulation::~TeleopSimulation() = default;

void TeleopSimulation::period(TimeNs now, bool send, bool record, bool in_window) {
  State& st = *st_;
  st.now = now;
  st.to_slave.deliver(now, st.at_slave);
  st.to_master.deliver(now, st.at_master);
  const double t = to_seconds(now);
  st.f_h = Vec3(st.human[0](t), st.human[1](t), st.human[2](t));
  st.master.control(now, st.f_h, st.at_master);
  st.slave.control(now, st.at_slave);
  if (send) {
    st.to_slave.send(now, st.master.packet());
    st.to_master.send(now, st.slave.packet());
  }
  if (st.at_slave.has_value()) {
    st.max_age_t1 = std::max(st.max_age_t1, to_seconds(st.at_slave.age(now)));
  }
  if (st.at_master.has_value()) {
    st.max_age_t2 = std::max(st.max_age_t2, to_seconds(st.at_master.age(now)));
  }
  st.rejected_master += st.master.last().rejected ? 1U : 0U;
  st.rejected_slave += st.slave.last().rejected ? 1U : 0U;
  if (in_window) {
    accumulate();
  }
  if (record) {
    record_row(t);
  }
}

void TeleopSimulation::accumulate() {
  State& st = *st_;
  const Vec3 xm = st.master.arm().true_position();
  const Vec3 e = st.slave.arm().true_position() - xm;
  for (int k = 0; k < 3; ++k) {
    st.error_components.push_back(e(k));
  }
  st.error_norms.push_back(e.norm());
  st.motion_sum += xm;
  st.motion_sq += xm.cwiseProduct(xm);
  st.error_sum += e;
  st.error_sq += e.cwiseProduct(e);
  ++st.window;
  if (st.master.has_reference()) {
    const Vec3 em = xm - st.master.reference().x;
    for (int k = 0; k < 3; ++k) {
      st.master_components.push_back(em(k));
    }
    st.master_norms.push_back(em.norm());
  }
  if (st.master.force_valid()) {
    st.force_errors.push_back((st.master.force_used() - st.slave.arm().environment_force()).norm());
  }
  st.saturated_master += st.master.last().saturated ? 1.0 : 0.0;
  st.saturated_slave += st.slave.last().saturated ? 1.0 : 0.0;
  st.b_sd_max = std::max(st.b_sd_max, st.slave.bounds().self_delay);
  st.b_a_max = std::max(st.b_a_max, st.slave.bounds().acceleration);
}

void TeleopSimulation::record_row(double t) {
  State& st = *st_;
  std::vector<double>& row = st.row;  // reserved once: recording allocates nothing
  row.clear();
  const auto put3 = [&](const Vec3& v) { row.insert(row.end(), {v(0), v(1), v(2)}); };
  row.push_back(t);
  const Vec3 xm = st.master.arm().true_position();
  const Vec3 xs = st.slave.arm().true_position();
  put3(xm);
  put3(st.master.has_reference() ? st.master.reference().x : xm);
  put3(xs);
  put3(xs - xm);
  for (const SideStep* side : {&st.master.last(), &st.slave.last()}) {
    put3(side->tau);
    row.push_back(side->s.norm());
    row.push_back(side->theta_hat);
  }
  row.push_back(st.slave.bounds().self_delay);
  row.push_back(st.slave.bounds().acceleration);
  put3(st.slave.arm().environment_force());
  put3(st.master.force_used());
  put3(st.f_h);
  row.push_back(st.at_slave.has_value() ? 1e3 * to_seconds(st.at_slave.age(st.now)) : 0.0);
  row.push_back(st.at_master.has_value() ? 1e3 * to_seconds(st.at_master.age(st.now)) : 0.0);
  table_.append(row);
}

void TeleopSimulation::run(const std::function<void(double)>& progress) {
  State& st = *st_;
  const double dt = sc_.control_period_s;
  run_periods(
      sc_, progress, result_,
      [this](const PeriodTick& p) { period(p.now, p.send, p.record, p.in_window); },
      [&](const PeriodTick& p) {
        result_.agents[0].diverged =
            !st.master.arm().advance(p.t_s, dt, st.master.last().tau, st.f_h) ||
            result_.agents[0].diverged;
        result_.agents[1].diverged =
            !st.slave.arm().advance(p.t_s, dt, st.slave.last().tau, Vec3::Zero()) ||
            result_.agents[1].diverged;
        st.max_tau_master = st.max_tau_master.cwiseMax(st.master.arm().applied_torque().cwiseAbs());
        st.max_tau_slave = st.max_tau_slave.cwiseMax(st.slave.arm().applied_torque().cwiseAbs());
      });
  finish();
  if (progress) {
    progress(1.0);
  }
}

void TeleopSimulation::finish() {
  State& st = *st_;
  const TeleopSpec& spec = *sc_.teleop;
  TeleopResult tr;
  tr.scheme = name_of(spec.scheme);
  tr.master = spec.master;
  tr.slave = spec.slave;
  tr.error = box_stats(st.error_components);
  tr.master_error = box_stats(st.master_components);
  if (st.window > 0) {
    const auto n = static_cast<double>(st.window);
    tr.error_mean_axis = st.error_sum / n;
    tr.error_rms_axis = (st.error_sq / n).cwiseSqrt();
    const Vec3 mean = st.motion_sum / n;
    const Vec3 var = (st.motion_sq / n - mean.cwiseProduct(mean)).cwiseMax(0.0);
    tr.master_motion_sd = std::sqrt(var.mean());
  }
  tr.force_channel = spec.scheme != TeleopScheme::kPLike;
  tr.force_error = box_stats(st.force_errors);
  tr.force_true_final = st.slave.arm().environment_force();
  tr.force_master_final = st.master.force_used();
  tr.environment_constant_final = st.slave.packet().environment.theta.col(2);
  const Vec3 limit = model::PhantomOmni::limits().torque_max;
  tr.master_torque_ratio = st.max_tau_master.cwiseQuotient(limit).maxCoeff();
  tr.slave_torque_ratio = st.max_tau_slave.cwiseQuotient(limit).maxCoeff();
  tr.self_delay_bound_max = st.b_sd_max;
  tr.acceleration_bound_max = st.b_a_max;
  tr.condition =
      control::teleop::teleop_condition(*math::NtsmExponent::from_h(spec.alpha_h), spec.beta,
                                        spec.velocity_bound, spec.nominal_delay_s);
  const double w = std::max<double>(1.0, static_cast<double>(st.window));
  AgentResult& m = result_.agents[0];
  AgentResult& s = result_.agents[1];
  m.error = box_stats(st.master_norms);
  s.error = box_stats(st.error_norms);
  const std::size_t last = table_.row_count() - 1;
  m.final_error = (Vec3(table_.at(last, 1), table_.at(last, 2), table_.at(last, 3)) -
                   Vec3(table_.at(last, 4), table_.at(last, 5), table_.at(last, 6)))
                      .norm();
  s.final_error = Vec3(table_.at(last, 10), table_.at(last, 11), table_.at(last, 12)).norm();
  m.max_abs_torque = st.max_tau_master;
  s.max_abs_torque = st.max_tau_slave;
  m.saturated_fraction = st.saturated_master / w;
  s.saturated_fraction = st.saturated_slave / w;
  m.rejected_steps = st.rejected_master;
  s.rejected_steps = st.rejected_slave;
  // The slave's error norm ||x_s - x_m|| from its recorded components.
  std::vector<double> norms;
  norms.reserve(table_.row_count());
  for (std::size_t r = 0; r < table_.row_count(); ++r) {
    norms.push_back(Vec3(table_.at(r, 10), table_.at(r, 11), table_.at(r, 12)).norm());
  }
  if (!norms.empty() && norms.front() > 0.0) {
    double last_t = 0.0;
    for (std::size_t r = 0; r < norms.size(); ++r) {
      if (norms[r] > sc_.convergence_fraction * norms.front()) {
        last_t = table_.at(r, 0);
      }
    }
    s.convergence_s = last_t;
  }
  LinkResult to_slave;
  to_slave.from = spec.master;
  to_slave.to = spec.slave;
  to_slave.weight = 1.0;
  to_slave.stats = st.to_slave.stats();
  to_slave.stale = st.at_slave.stale();
  to_slave.max_age_s = st.max_age_t1;
  LinkResult to_master;
  to_master.from = spec.slave;
  to_master.to = spec.master;
  to_master.weight = 1.0;
  to_master.stats = st.to_master.stats();
  to_master.stale = st.at_master.stale();
  to_master.max_age_s = st.max_age_t2;
  result_.links = {to_slave, to_master};
  result_.pooled_error = s.error;
  result_.teleop = tr;
}

}  // namespace antsm::sil
