// The measurements of a chapter-7 run: the metrics window, the time series and the figures of
// SmmsResult (smms_run.hpp lists the columns).
#include "firmware/control/smms/pose_error.hpp"
#include "sil/kinds/smms/smms_run.hpp"
#include "sil/sim/run_size.hpp"

#include <algorithm>
#include <initializer_list>

namespace antsm::sil {

namespace cs = control::smms;

namespace {

double ratio(const Vec3& tau_abs_max, const Vec3& limit) {
  return tau_abs_max.cwiseQuotient(limit).maxCoeff();
}

}  // namespace

SmmsWindow::SmmsWindow(const Scenario& sc) {
  // The window's samples are reserved here: the control periods allocate nothing.
  const std::size_t n = window_periods(sc);
  for (Samples* s : {&master_p, &master_o, &object_p, &object_o, &follower_p, &follower_o}) {
    s->values.reserve(3 * n);
  }
  for (Samples* s :
       {&internal_f, &internal_t, &prediction, &master_norm, &object_norm, &follower_norm}) {
    s->values.reserve(n);
  }
}

void SmmsRun::accumulate(bool in_window) {
  SmmsWindow& w = window_;
  const auto age = [&](const auto& inbox, double& worst) {
    if (inbox.has_value()) {
      worst = std::max(worst, to_seconds(inbox.age(now_)));
    }
  };
  age(leader_.inbox(), w.max_age_m0);
  age(master_.inbox(), w.max_age_0m);
  age(follower_.inbox(), w.max_age_i0);
  const std::array<const node::SmmsStep*, 3> steps{&master_.last(), &leader_.last(),
                                                   &follower_.last()};
  for (std::size_t i = 0; i < steps.size(); ++i) {
    w.rejected[i] += steps[i]->status == control::StepStatus::kRejectedNonFinite ? 1U : 0U;
    if (in_window) {
      w.saturated[i] += steps[i]->status == control::StepStatus::kSaturated ? 1.0 : 0.0;
    }
  }
  const double t = to_seconds(now_);
  const cs::TaskMotion xm = true_motion(master_arm_, -1);
  const cs::TaskMotion x0 = true_motion(leader_arm_, 0);
  const cs::TaskMotion x1 = true_motion(follower_arm_, 1);
  const cs::TaskMotion& target = leader_.object_target();
  const cs::TaskMotion g0 = cs::grasp_motion<kSlaves>(cooperation_.grasp, 0, target);
  const cs::TaskMotion g1 = cs::grasp_motion<kSlaves>(cooperation_.grasp, 1, target);
  internal_ =
      cs::internal_wrench<kSlaves>(stiffness_, {x0.pose, x1.pose}, {g0.pose, g1.pose});  // (7.37)
  const Mat3 r = math::rotation_matrix<double>(object_.orientation());
  squeeze_ = ((x1.position() - x0.position()) -
              r * (cooperation_.grasp.offset(1) - cooperation_.grasp.offset(0)))
                 .norm();
  if (now_ == 0) {
    w.squeeze_initial = squeeze_;
  }
  const Vec6 em = cs::pose_error(xm.pose, master_.reference().pose);
  const Vec6 eo = cs::pose_error(object_.pose, target.pose);
  const Vec6 ef = cs::pose_error(x1.pose, g1.pose);
  if (em.head<3>().norm() > 1e-3) {
    w.master_converged = t;
  }
  if (eo.head<3>().norm() > 5e-3) {
    w.object_converged = t;
  }
  if (!in_window) {
    return;
  }
  ++w.samples;
  w.master_p.add3(em.head<3>());
  w.master_o.add3(em.tail<3>());
  w.object_p.add3(eo.head<3>());
  w.object_o.add3(eo.tail<3>());
  w.follower_p.add3(ef.head<3>());
  w.follower_o.add3(ef.tail<3>());
  w.master_norm.add(em.head<3>().norm());
  w.object_norm.add(eo.head<3>().norm());
  w.follower_norm.add(ef.head<3>().norm());
  const Vec6& h_int = internal_.wrench[0];
  w.internal_f.add(h_int.head<3>().norm());
  w.internal_t.add(h_int.tail<3>().norm());
  w.internal_f_max = w.internal_f_max.cwiseMax(internal_.magnitude.head<3>());
  w.internal_t_max = w.internal_t_max.cwiseMax(internal_.magnitude.tail<3>());
  w.printed_f_max = w.printed_f_max.cwiseMax(internal_.printed.head<3>());
  w.printed_t_max = w.printed_t_max.cwiseMax(internal_.printed.tail<3>());
  w.squeeze_max = std::max(w.squeeze_max, squeeze_);
  const cs::AllocationOutput<kSlaves>& a = leader_.allocation();
  w.sum_object += leader_.object_wrench();
  w.sum_leader += a.wrench[0];
  w.sum_follower += a.wrench[1];
  w.sum_additional += a.additional_torque;
  w.sum_allocated += a.wrench[0].tail<3>() + a.wrench[1].tail<3>();
  w.resultant_max = std::max(w.resultant_max, (a.resultant - leader_.object_wrench()).norm());
  if (master_.prediction_valid()) {
    w.prediction.add((master_.prediction().head<3>() - load_[0].head<3>()).norm());
    w.measured.add(Vec3(load_[0].head<3>()));
    w.predicted.add(Vec3(master_.prediction().head<3>()));
  }
}

std::vector<std::string> SmmsRun::columns() const {
  std::vector<std::string> cols{"t"};
  const auto add = [&](const std::string& p, std::initializer_list<const char*> suffixes) {
    for (const char* s : suffixes) {
      cols.push_back(p + s);
    }
  };
  for (const char* p : {"m_", "m_r_", "m_ea_", "obj_", "obj_ea_", "l_", "f_"}) {
    add(p, {"x", "y", "z"});
  }
  for (const char* p : {"hO_", "hL_", "hF_"}) {
    add(p, {"fx", "fy", "fz", "tx", "ty", "tz"});
  }
  for (const char* p : {"tadd_", "fint_", "tint_"}) {
    add(p, {"x", "y", "z"});
  }
  for (const char* p : {"h0_", "hhat_"}) {
    add(p, {"fx", "fy", "fz"});
  }
  for (const char* p : {"m_tau", "l_tau", "f_tau"}) {
    add(p, {"1", "2", "3"});
  }
  add("", {"m_theta", "l_theta", "f_theta", "l_Bsd", "f_Bsd", "Tm0_age_ms", "T0m_age_ms",
           "Ti0_age_ms"});
  return cols;
}

void SmmsRun::record(std::span<double> row) const {
  std::size_t c = 0;
  const auto put = [&](const auto& v) {
    for (int k = 0; k < v.size(); ++k) {
      row[c++] = v(k);
    }
  };
  row[c++] = to_seconds(now_);
  const cs::TaskMotion xm = true_motion(master_arm_, -1);
  put(xm.position());
  put(master_.reference().position());
  put(Vec3(cs::pose_error(xm.pose, master_.reference().pose).tail<3>()));
  put(object_.position());
  put(Vec3(cs::pose_error(object_.pose, leader_.object_target().pose).tail<3>()));
  put(true_motion(leader_arm_, 0).position());
  put(true_motion(follower_arm_, 1).position());
  const cs::AllocationOutput<kSlaves>& a = leader_.allocation();
  put(leader_.object_wrench());
  put(a.wrench[0]);
  put(a.wrench[1]);
  put(a.additional_torque);
  put(Vec3(internal_.wrench[0].head<3>()));
  put(Vec3(internal_.wrench[0].tail<3>()));
  put(Vec3(load_[0].head<3>()));
  put(Vec3(master_.prediction().head<3>()));
  for (const node::SmmsStep* s : {&master_.last(), &leader_.last(), &follower_.last()}) {
    put(s->tau);
  }
  for (const double v :
       {master_.last().theta_hat, leader_.last().theta_hat, follower_.last().theta_hat,
        leader_.last().self_delay_bound, follower_.last().self_delay_bound}) {
    row[c++] = v;
  }
  const auto age_ms = [&](const auto& inbox) {
    return inbox.has_value() ? 1e3 * to_seconds(inbox.age(now_)) : 0.0;
  };
  row[c++] = age_ms(leader_.inbox());
  row[c++] = age_ms(master_.inbox());
  row[c++] = age_ms(follower_.inbox());
}

void SmmsRun::finish(const CsvTable& /*timeseries*/, RunResult& result) {
  const SmmsWindow& w = window_;
  SmmsResult s;
  s.master = spec_.master;
  s.leader = spec_.leader;
  s.follower = spec_.follower;
  const double n = std::max<double>(1.0, static_cast<double>(w.samples));
  s.object_wrench_mean = w.sum_object / n;
  s.leader_wrench_mean = w.sum_leader / n;
  s.follower_wrench_mean = w.sum_follower / n;
  s.displacement = leader_.allocation().displacement;
  s.additional_torque_mean = w.sum_additional / n;
  s.allocated_torque_mean = w.sum_allocated / n;
  s.resultant_error_max = w.resultant_max;
  s.internal_force_max = w.internal_f_max;
  s.internal_torque_max = w.internal_t_max;
  s.internal_force = box_stats(w.internal_f.values);
  s.internal_torque = box_stats(w.internal_t.values);
  s.printed_force_max = w.printed_f_max;
  s.printed_torque_max = w.printed_t_max;
  s.squeeze_max = w.squeeze_max;
  s.squeeze_initial = w.squeeze_initial;
  s.master_position_error = box_stats(w.master_p.values);
  s.master_orientation_error = box_stats(w.master_o.values);
  s.object_position_error = box_stats(w.object_p.values);
  s.object_orientation_error = box_stats(w.object_o.values);
  s.follower_position_error = box_stats(w.follower_p.values);
  s.follower_orientation_error = box_stats(w.follower_o.values);
  s.master_convergence_s = w.master_converged;
  s.object_convergence_s = w.object_converged;
  s.force_prediction_error = box_stats(w.prediction.values);
  s.measured_force_mean = w.measured.mean();
  s.predicted_force_mean = w.predicted.mean();
  s.measured_force_sd = w.measured.pooled_sd();
  s.predicted_force_sd = w.predicted.pooled_sd();
  s.leader_wrench_final = load_[0];
  s.predicted_wrench_final = master_.prediction();
  const Vec3 slave_limit = slave_torque_max(spec_);
  s.master_torque_ratio = ratio(w.tau_max[0], model::PhantomOmni::limits().torque_max);
  s.leader_torque_ratio = ratio(w.tau_max[1], slave_limit);
  s.follower_torque_ratio = ratio(w.tau_max[2], slave_limit);
  s.slave_torque_limit = slave_limit;
  const std::array<const Samples*, 3> norms{&w.master_norm, &w.object_norm, &w.follower_norm};
  const std::array<const std::string*, 3> names{&spec_.master, &spec_.leader, &spec_.follower};
  const std::array<const Arm*, 3> arms{&master_arm_, &leader_arm_, &follower_arm_};
  result.agents.resize(3);
  for (std::size_t i = 0; i < 3; ++i) {
    AgentResult& a = result.agents[i];
    a.name = *names[i];
    a.model = "omni";
    a.error = box_stats(norms[i]->values);
    a.final_error = norms[i]->values.empty() ? 0.0 : norms[i]->values.back();
    a.max_abs_torque = w.tau_max[i];
    a.saturated_fraction = w.saturated[i] / n;
    a.rejected_steps = w.rejected[i];
    a.diverged = w.diverged[i];
    a.bus = arms[i]->bus_stats();
  }
  result.agents[0].convergence_s = w.master_converged;
  result.agents[1].convergence_s = w.object_converged;
  result.links = {link_result(s.master, s.leader, 1.0, to_leader_.stats(), leader_.inbox(),
                              w.max_age_m0, silence_[0]),
                  link_result(s.leader, s.master, 1.0, to_master_.stats(), master_.inbox(),
                              w.max_age_0m, silence_[1]),
                  link_result(s.leader, s.follower, 1.0, to_follower_.stats(), follower_.inbox(),
                              w.max_age_i0, silence_[2])};
  result.pooled_error = result.agents[1].error;
  result.detail = s;
}

}  // namespace antsm::sil
