#include "sil/report/teleop_report.hpp"

#include "sil/report/plotter.hpp"
#include "sil/report/run_report.hpp"

#include <array>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace antsm::sil {

namespace {

std::string sci(double v, int digits = 3) {
  if (!std::isfinite(v)) {
    return std::isnan(v) ? "n/a" : (v > 0 ? "inf" : "-inf");
  }
  std::ostringstream s;
  s << std::scientific << std::setprecision(digits) << v;
  return s.str();
}

std::string fixed(double v, int digits = 3) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

std::string mm(double v_m) {
  return fixed(1e3 * v_m, 3);
}

const char* scheme_label(const std::string& scheme) {
  if (scheme == "antsm") {
    return "ours: adaptive NTSM on both sides, mixed-type feedback, force estimation and "
           "prediction (6.5)-(6.19)";
  }
  if (scheme == "ntsm") {
    return "baseline NTSM [108]: model-based, feedback without self-delay, direct force "
           "transmission";
  }
  return "baseline P-like [88]: joint-space, passivity based, positions only";
}

void write_setup(std::ostringstream& m, const Scenario& sc, const TeleopResult& t) {
  const TeleopSpec& s = *sc.teleop;
  m << "## Set-up\n\n"
    << "- Scheme: " << scheme_label(t.scheme) << ".\n"
    << "- Master " << t.master << ", slave " << t.slave << " (Phantom Omni); delays T1 (master"
    << " to slave) and T2 (slave to master) from [network.delay]; packets every "
    << sc.network.packet_period_s * 1e3 << " ms.\n";
  if (s.scheme != TeleopScheme::kPLike) {
    m << "- Gains: alpha = " << fixed(math::NtsmExponent::from_h(s.alpha_h)->alpha<double>(), 4)
      << ", beta = " << s.beta << ", kappa = " << s.kappa.kappa0 << ", switching layer "
      << s.switching.delta << "; T_bar = " << s.nominal_delay_s << " s; slave feedback "
      << (s.slave_feedback == control::FeedbackType::kNoSelfDelay ? "without self-delay"
                                                                  : "mixed (6.13)")
      << ".\n"
      << "- Impedance (6.9): M_r = diag[" << s.inertia.transpose() << "], C_r = diag["
      << s.damping.transpose() << "], K_r = diag[" << s.stiffness.transpose() << "], g_r = ["
      << s.bias.transpose() << "], k_sc1 = " << s.human_scale << ", k_sc2 = " << s.environment_scale
      << ".\n";
  } else {
    m << "- P-like gains: K_p = [" << s.kp.transpose() << "] N m/rad, K_d = [" << s.kd.transpose()
      << "] N m s/rad.\n";
  }
  const auto& c = t.condition;
  m << "- Condition (6.21) with B_v = " << s.velocity_bound << " m/s, T_bar = " << s.nominal_delay_s
    << " s: (4^alpha beta)^(1/(1-alpha)) = " << sci(c.lhs)
    << ", B_v T_bar^(1/(1-alpha)) = " << sci(c.rhs)
    << "; as printed (lhs < rhs): " << (c.holds_as_printed ? "holds" : "fails")
    << "; corrected (lhs > rhs, the direction that "
    << "makes E_p < 0 in (C.17)): " << (c.mixed_feedback_better ? "holds" : "fails")
    << ". Mixed-feedback error bound beta (4 B_v)^alpha = " << sci(c.mixed_error_bound)
    << " m against the phase shift T_bar B_v = " << sci(c.phase_shift_error) << " m.\n\n";
}

void write_results(std::ostringstream& m, const Scenario& sc, const RunResult& r,
                   const TeleopResult& t) {
  m << "## Steady-state errors over [" << sc.metrics_from_s << ", " << sc.metrics_to_s
    << "] s (Table 6.2 layout, x 10^-3 m)\n\n"
    << "The components of x_s(t) - x_m(t), true positions at the same instant, pooled over x, "
       "y and z.\n\n"
    << "| | mean | SD | max | min |\n| --- | --- | --- | --- | --- |\n"
    << "| slave - master | " << mm(t.error.mean) << " | " << mm(t.error.stddev) << " | "
    << mm(t.error.max) << " | " << mm(t.error.min) << " |\n";
  if (t.master_error.n > 0) {
    m << "| master - reference x_r | " << mm(t.master_error.mean) << " | "
      << mm(t.master_error.stddev) << " | " << mm(t.master_error.max) << " | "
      << mm(t.master_error.min) << " |\n";
  }
  m << "\nThe master moved with a standard deviation of " << mm(t.master_motion_sd)
    << " x 10^-3 m about its mean position (pooled over the axes).\n";
  m << "\nPer axis, slave - master: mean [" << mm(t.error_mean_axis(0)) << ", "
    << mm(t.error_mean_axis(1)) << ", " << mm(t.error_mean_axis(2)) << "], RMS ["
    << mm(t.error_rms_axis(0)) << ", " << mm(t.error_rms_axis(1)) << ", " << mm(t.error_rms_axis(2))
    << "] x 10^-3 m. ||x_s - x_m|| converged (2 % of its start) at "
    << fixed(r.agents[1].convergence_s, 2) << " s.\n\n";
  m << "## Force feedback on the master (Fig. 6.7)\n\n";
  if (t.force_channel) {
    m << "||f_e fed to (6.9) - f_e at the slave|| over the window: mean " << sci(t.force_error.mean)
      << " N, max " << sci(t.force_error.max) << " N (n = " << t.force_error.n
      << "). At the end: true [" << t.force_true_final.transpose() << "] N, on the master ["
      << t.force_master_final.transpose() << "] N";
    if (t.scheme == "antsm") {
      m << "; the estimated constants c_k of Theta_hat_e ["
        << t.environment_constant_final.transpose() << "] N";
    }
    m << ".\n\n";
  } else {
    m << "None: the P-like law transmits positions only.\n\n";
  }
  m << "## Torques and bounds\n\n"
    << "| arm | max abs torque (N m) | share of the device limit | saturated in window |\n"
    << "| --- | --- | --- | --- |\n";
  const std::array<double, 2> ratios{t.master_torque_ratio, t.slave_torque_ratio};
  for (std::size_t i = 0; i < 2; ++i) {
    const AgentResult& a = r.agents[i];
    m << "| " << a.name << " | " << a.max_abs_torque.transpose() << " | "
      << fixed(100.0 * ratios[i], 1) << "% | " << fixed(100.0 * a.saturated_fraction, 2) << "% |\n";
    if (a.diverged) {
      m << "\n**" << a.name << " diverged** (non-finite plant state).\n\n";
    }
  }
  if (t.scheme == "antsm") {
    m << "\nCompensatory bounds of the slave over the window: max B_sd (6.15) "
      << sci(t.self_delay_bound_max) << " m/s, max B_a (6.16) " << sci(t.acceleration_bound_max)
      << " m/s^2.\n";
  }
}

}  // namespace

void add_teleop_values(std::map<std::string, double>& v, const TeleopResult& t) {
  const auto box = [&](const std::string& p, const BoxStats& b) {
    v[p + ".mean"] = b.mean;
    v[p + ".stddev"] = b.stddev;
    v[p + ".median"] = b.median;
    v[p + ".max"] = b.max;
    v[p + ".min"] = b.min;
  };
  box("teleop.error", t.error);
  if (t.master_error.n > 0) {
    box("teleop.master_error", t.master_error);
  }
  const std::array<std::string, 3> axes{"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    const std::string& a = axes[static_cast<std::size_t>(k)];
    v["teleop.error_mean." + a] = t.error_mean_axis(k);
    v["teleop.error_rms." + a] = t.error_rms_axis(k);
    v["teleop.environment_constant." + a] = t.environment_constant_final(k);
  }
  // No force channel (P-like): n/a rather than a missing key in the case tables.
  const double none = std::nan("");
  v["teleop.force_error.mean"] = t.force_channel ? t.force_error.mean : none;
  v["teleop.force_error.max"] = t.force_channel ? t.force_error.max : none;
  v["teleop.force_error.final"] =
      t.force_channel ? (t.force_master_final - t.force_true_final).norm() : none;
  v["teleop.master_motion_sd"] = t.master_motion_sd;
  v["teleop.torque_ratio.master"] = t.master_torque_ratio;
  v["teleop.torque_ratio.slave"] = t.slave_torque_ratio;
  v["teleop.bounds.self_delay_max"] = t.self_delay_bound_max;
  v["teleop.bounds.acceleration_max"] = t.acceleration_bound_max;
  v["teleop.condition.lhs"] = t.condition.lhs;
  v["teleop.condition.rhs"] = t.condition.rhs;
  v["teleop.condition.holds_as_printed"] = t.condition.holds_as_printed ? 1.0 : 0.0;
  v["teleop.condition.holds_corrected"] = t.condition.mixed_feedback_better ? 1.0 : 0.0;
}

std::string teleop_report_markdown(const Scenario& sc, const RunResult& r, bool with_plots) {
  const TeleopResult& t = *r.teleop;
  std::ostringstream m;
  m << "# " << sc.name << " (" << t.scheme << ")\n\n";
  if (!sc.description.empty()) {
    m << sc.description << "\n\n";
  }
  if (!sc.thesis_section.empty()) {
    m << "Thesis: " << sc.thesis_section << ". ";
  }
  m << "Scenario file: `" << sc.file << "`, seed " << sc.seed << ".";
  for (const auto& o : sc.overrides) {
    m << " `" << o << "`";
  }
  m << "\n\nSimulated " << fixed(r.simulated_s, 2) << " s in " << fixed(r.wall_s, 2)
    << " s wall; control period " << sc.control_period_s * 1e3 << " ms, physics step "
    << sc.physics_step_s * 1e3 << " ms.\n\n";
  write_setup(m, sc, t);
  m << thesis_reference_section(sc, r);
  write_results(m, sc, r, t);
  m << "\n## Network\n\n| link | sent | loss rate | delay min / mean / max (ms) | max equivalent "
       "delay (ms) | out of order |\n| --- | --- | --- | --- | --- | --- |\n";
  for (const auto& l : r.links) {
    m << "| " << l.from << " -> " << l.to << " | " << l.stats.sent << " | "
      << fixed(100.0 * l.stats.loss_rate(), 2) << "% | " << fixed(1e3 * l.stats.delay_min_s, 2)
      << " / " << fixed(1e3 * l.stats.mean_delay_s(), 2) << " / "
      << fixed(1e3 * l.stats.delay_max_s, 2) << " | " << fixed(1e3 * l.max_age_s, 1) << " | "
      << l.stale << " |\n";
  }
  if (with_plots) {
    m << "\n## Plots\n\n![tracking](tracking.png)\n\n![errors](errors.png)\n\n"
      << "![forces](forces.png)\n\n![torques](torques.png)\n";
  }
  m << "\nFiles: `timeseries.csv` (time series), `summary.json` (all figures above).\n";
  return m.str();
}

void write_teleop_plots(const Scenario& sc, const std::filesystem::path& dir) {
  const std::string m = sc.teleop->master;
  const std::string s = sc.teleop->slave;
  const std::string csv = (dir / "timeseries.csv").string();
  std::vector<PlotPanel> tracking;
  for (const char* a : {"x", "y", "z"}) {
    const std::string ax(a);
    tracking.push_back({ax + " [m]", {m + "_r_" + ax, m + "_" + ax, s + "_" + ax}});
  }
  plot_timeseries(csv, dir / "tracking.png",
                  sc.name + ": reference x_r, master x_m and slave x_s (Figs. 6.5-6.6)", tracking);
  plot_timeseries(csv, dir / "errors.png", sc.name + ": x_s - x_m",
                  {{"error [m]", {s + "_e_x", s + "_e_y", s + "_e_z"}}});
  std::vector<PlotPanel> forces;
  for (const char* a : {"x", "y", "z"}) {
    const std::string ax(a);
    forces.push_back({"f_" + ax + " [N]", {"fe_" + ax, "fhat_" + ax}});
  }
  plot_timeseries(csv, dir / "forces.png",
                  sc.name +
                      ": environment force at the slave (fe) and on the master (fhat), "
                      "Fig. 6.7",
                  forces);
  plot_timeseries(csv, dir / "torques.png", sc.name + ": joint torques",
                  {{m + " [N m]", {m + "_tau1", m + "_tau2", m + "_tau3"}},
                   {s + " [N m]", {s + "_tau1", s + "_tau2", s + "_tau3"}}});
}

}  // namespace antsm::sil
