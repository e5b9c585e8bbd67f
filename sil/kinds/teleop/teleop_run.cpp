#include "sil/kinds/teleop/teleop_run.hpp"

#include "sil/common/random.hpp"
#include "sil/kinds/channel_capacity.hpp"
#include "sil/sim/run_size.hpp"

#include <algorithm>
#include <cmath>

namespace antsm::sil {

using model::PhantomOmni;

namespace {

// The device is Table 3.3 itself; the laws' nominal model is (1 - fraction) of it (scenario.hpp).
ArmPlant<PhantomOmni>::Config device_config(const Scenario& sc, const ArmSpec& arm) {
  auto c = plant_config<PhantomOmni>(sc, arm);
  c.true_scale = model::DynamicsScale{};
  return c;
}

Vec3 true_position(const SimArm<PhantomOmni>& a) {
  return a.plant().true_model().forward_kinematics(a.q()).p;
}

Vec3 human_force(const std::vector<Expression>& h, double t) {
  return {h[0](t), h[1](t), h[2](t)};
}

}  // namespace

TeleopRun::TeleopRun(const Scenario& sc, const BusTapFactory& taps)
    : sc_(sc),
      spec_(spec_of<TeleopSpec>(sc)),
      master_spec_(arm_named(sc, spec_.master)),
      slave_spec_(arm_named(sc, spec_.slave)),
      master_arm_(sc, master_spec_, stream_seed(sc.seed, 100), device_config(sc, master_spec_),
                  tap_of(taps, spec_.master)),
      slave_arm_(sc, slave_spec_, stream_seed(sc.seed, 101), device_config(sc, slave_spec_),
                 tap_of(taps, spec_.slave)),
      master_(sc, master_spec_, human_force(master_spec_.human_force, 0.0)),
      slave_(sc, slave_spec_),
      to_slave_(sc.network.delay, sc.network.loss, stream_seed(sc.seed, 1000),
                channel_capacity(sc)),
      to_master_(sc.network.delay, sc.network.loss, stream_seed(sc.seed, 1001),
                 channel_capacity(sc)),
      human_(master_spec_.human_force),
      auth_(sc, {kTeleopMasterAgent, kTeleopSlaveAgent}),
      master_to_slave_(auth_.out(kTeleopMasterAgent, kTeleopSlaveAgent)),
      slave_to_master_(auth_.out(kTeleopSlaveAgent, kTeleopMasterAgent)) {
  slave_.inbox().set_policy(auth_.inbox(kTeleopMasterAgent, kTeleopSlaveAgent, sc.network.delay));
  master_.inbox().set_policy(auth_.inbox(kTeleopSlaveAgent, kTeleopMasterAgent, sc.network.delay));
  const std::size_t samples = window_periods(sc);  // every control period of the window
  Window& w = window_;
  w.error_components.reserve(3 * samples);
  w.master_components.reserve(3 * samples);
  w.error_norms.reserve(samples);
  w.master_norms.reserve(samples);
  w.force_errors.reserve(samples);
}

std::vector<std::string> TeleopRun::columns() const {
  const std::string& m = spec_.master;
  const std::string& s = spec_.slave;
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
  return cols;
}

void TeleopRun::control(const PeriodTick& tick, std::span<double> row) {
  Window& w = window_;
  now_ = tick.now;
  InboxDelivery<protocol::TeleopMasterMessage> at_slave(slave_.inbox(), tick.now);
  InboxDelivery<protocol::TeleopSlaveMessage> at_master(master_.inbox(), tick.now);
  to_slave_.deliver(tick.now, at_slave);
  to_master_.deliver(tick.now, at_master);
  slave_hears_master_.observe(slave_.inbox(), tick.now);
  master_hears_slave_.observe(master_.inbox(), tick.now);
  f_h_ = human_force(human_, tick.t_s);
  master_.set_operator_force(f_h_);
  master_arm_.control(tick.now, master_);
  // The slave's force sensor (§6.1: f_e measurable).
  slave_.set_environment_force(slave_arm_.plant().environment_force_now());
  slave_arm_.control(tick.now, slave_);
  if (tick.send) {
    to_slave_.send(tick.now,
                   encode_for_wire(master_out_, tick.now, master_.message(), master_to_slave_));
    to_master_.send(tick.now,
                    encode_for_wire(slave_out_, tick.now, slave_.message(), slave_to_master_));
  }
  if (slave_.inbox().has_value()) {
    w.max_age_t1 = std::max(w.max_age_t1, to_seconds(slave_.inbox().age(tick.now)));
  }
  if (master_.inbox().has_value()) {
    w.max_age_t2 = std::max(w.max_age_t2, to_seconds(master_.inbox().age(tick.now)));
  }
  const auto rejected = [](const node::TeleopStep& s) {
    return s.status == control::StepStatus::kRejectedNonFinite ? 1U : 0U;
  };
  w.rejected_master += rejected(master_.last());
  w.rejected_slave += rejected(slave_.last());
  if (tick.in_window) {
    accumulate();
  }
  if (!row.empty()) {
    record(row);
  }
}

void TeleopRun::accumulate() {
  Window& w = window_;
  const Vec3 xm = true_position(master_arm_);
  const Vec3 e = true_position(slave_arm_) - xm;
  for (int k = 0; k < 3; ++k) {
    w.error_components.push_back(e(k));
  }
  w.error_norms.push_back(e.norm());
  w.motion_sum += xm;
  w.motion_sq += xm.cwiseProduct(xm);
  w.error_sum += e;
  w.error_sq += e.cwiseProduct(e);
  ++w.samples;
  if (master_.has_reference()) {
    const Vec3 em = xm - master_.reference().x;
    for (int k = 0; k < 3; ++k) {
      w.master_components.push_back(em(k));
    }
    w.master_norms.push_back(em.norm());
  }
  if (master_.force_valid()) {
    w.force_errors.push_back(
        (master_.force_used() - slave_arm_.plant().environment_force_now()).norm());
  }
  const auto saturated = [](const node::TeleopStep& s) {
    return s.status == control::StepStatus::kSaturated ? 1.0 : 0.0;
  };
  w.saturated_master += saturated(master_.last());
  w.saturated_slave += saturated(slave_.last());
  w.b_sd_max = std::max(w.b_sd_max, slave_.bounds().self_delay);
  w.b_a_max = std::max(w.b_a_max, slave_.bounds().acceleration);
}

void TeleopRun::record(std::span<double> row) const {
  std::size_t c = 0;
  const auto put3 = [&](const Vec3& v) {
    for (int k = 0; k < 3; ++k) {
      row[c++] = v(k);
    }
  };
  row[c++] = to_seconds(now_);
  const Vec3 xm = true_position(master_arm_);
  const Vec3 xs = true_position(slave_arm_);
  put3(xm);
  put3(master_.has_reference() ? master_.reference().x : xm);
  put3(xs);
  put3(xs - xm);
  for (const node::TeleopStep* side : {&master_.last(), &slave_.last()}) {
    put3(side->tau);
    row[c++] = side->s.norm();
    row[c++] = side->theta_hat;
  }
  row[c++] = slave_.bounds().self_delay;
  row[c++] = slave_.bounds().acceleration;
  put3(slave_arm_.plant().environment_force_now());
  put3(master_.force_used());
  put3(f_h_);
  const auto age_ms = [&](const auto& inbox) {
    return inbox.has_value() ? 1e3 * to_seconds(inbox.age(now_)) : 0.0;
  };
  row[c++] = age_ms(slave_.inbox());
  row[c++] = age_ms(master_.inbox());
}

void TeleopRun::advance(const PeriodTick& tick) {
  Window& w = window_;
  const double dt = sc_.control_period_s;
  master_arm_.set_external_wrench(f_h_, Vec3::Zero());
  w.master_diverged = !master_arm_.advance(tick.t_s, dt) || w.master_diverged;
  w.slave_diverged = !slave_arm_.advance(tick.t_s, dt) || w.slave_diverged;
  w.max_tau_master = w.max_tau_master.cwiseMax(master_arm_.applied_torque().cwiseAbs());
  w.max_tau_slave = w.max_tau_slave.cwiseMax(slave_arm_.applied_torque().cwiseAbs());
}

void TeleopRun::finish(const CsvTable& table, RunResult& result) {
  const Window& w = window_;
  TeleopResult tr;
  tr.scheme = name_of(spec_.scheme);
  tr.master = spec_.master;
  tr.slave = spec_.slave;
  tr.error = box_stats(w.error_components);
  tr.master_error = box_stats(w.master_components);
  if (w.samples > 0) {
    const auto n = static_cast<double>(w.samples);
    tr.error_mean_axis = w.error_sum / n;
    tr.error_rms_axis = (w.error_sq / n).cwiseSqrt();
    const Vec3 mean = w.motion_sum / n;
    const Vec3 var = (w.motion_sq / n - mean.cwiseProduct(mean)).cwiseMax(0.0);
    tr.master_motion_sd = std::sqrt(var.mean());
  }
  tr.force_channel = spec_.scheme != TeleopScheme::kPLike;
  tr.force_error = box_stats(w.force_errors);
  tr.force_true_final = slave_arm_.plant().environment_force_now();
  tr.force_master_final = master_.force_used();
  tr.environment_constant_final = slave_.message().environment.theta.col(2);
  const Vec3 limit = PhantomOmni::limits().torque_max;
  tr.master_torque_ratio = w.max_tau_master.cwiseQuotient(limit).maxCoeff();
  tr.slave_torque_ratio = w.max_tau_slave.cwiseQuotient(limit).maxCoeff();
  tr.self_delay_bound_max = w.b_sd_max;
  tr.acceleration_bound_max = w.b_a_max;
  tr.condition =
      control::teleop::teleop_condition(math::NtsmExponent::from_h(spec_.alpha_h).value(),
                                        spec_.beta, spec_.velocity_bound, spec_.nominal_delay_s);
  const double n = std::max<double>(1.0, static_cast<double>(w.samples));
  result.agents.resize(2);
  AgentResult& m = result.agents[0];
  AgentResult& s = result.agents[1];
  m.name = spec_.master;
  s.name = spec_.slave;
  m.model = "omni";
  s.model = "omni";
  m.error = box_stats(w.master_norms);
  s.error = box_stats(w.error_norms);
  const std::size_t last = table.row_count() - 1;
  m.final_error = (Vec3(table.at(last, 1), table.at(last, 2), table.at(last, 3)) -
                   Vec3(table.at(last, 4), table.at(last, 5), table.at(last, 6)))
                      .norm();
  s.final_error = Vec3(table.at(last, 10), table.at(last, 11), table.at(last, 12)).norm();
  m.max_abs_torque = w.max_tau_master;
  s.max_abs_torque = w.max_tau_slave;
  m.saturated_fraction = w.saturated_master / n;
  s.saturated_fraction = w.saturated_slave / n;
  m.rejected_steps = w.rejected_master;
  s.rejected_steps = w.rejected_slave;
  m.diverged = w.master_diverged;
  s.diverged = w.slave_diverged;
  m.bus = master_arm_.bus_stats();
  s.bus = slave_arm_.bus_stats();
  // The slave's convergence: the last recorded time ||x_s - x_m|| exceeded its share of the
  // start.
  const auto norm_at = [&](std::size_t r) {
    return Vec3(table.at(r, 10), table.at(r, 11), table.at(r, 12)).norm();
  };
  if (table.row_count() > 0 && norm_at(0) > 0.0) {
    for (std::size_t r = 0; r < table.row_count(); ++r) {
      if (norm_at(r) > sc_.convergence_fraction * norm_at(0)) {
        s.convergence_s = table.at(r, 0);
      }
    }
  }
  result.links = {link_result(spec_.master, spec_.slave, 1.0, to_slave_.stats(), slave_.inbox(),
                              w.max_age_t1, slave_hears_master_),
                  link_result(spec_.slave, spec_.master, 1.0, to_master_.stats(), master_.inbox(),
                              w.max_age_t2, master_hears_slave_)};
  result.pooled_error = s.error;
  result.detail = tr;
}

}  // namespace antsm::sil
