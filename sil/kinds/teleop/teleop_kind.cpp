// The teleoperation kind (chapter 6): its run (teleop_run.hpp), its summary keys "teleop.*",
// its report page with the Table 6.2 row and the force prediction of Fig. 6.7, and its plots.
#include "sil/sim/run_kind.hpp"

#include "sil/kinds/teleop/teleop_run.hpp"
#include "sil/report/plotter.hpp"
#include "sil/report/report_format.hpp"
#include "sil/sim/run_size.hpp"

#include <array>
#include <cmath>
#include <sstream>

namespace antsm::sil {

namespace {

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

void write_setup(std::ostream& m, const Scenario& sc, const TeleopResult& t) {
  const auto& s = spec_of<TeleopSpec>(sc);
  m << "## Set-up\n\n"
    << "- Scheme: " << scheme_label(t.scheme) << ".\n"
    << "- Master " << t.master << ", slave " << t.slave << " (Phantom Omni); delays T1 (master"
    << " to slave) and T2 (slave to master) from [network.delay]; packets every "
    << sc.network.packet_period_s * 1e3 << " ms.\n";
  if (s.scheme != TeleopScheme::kPLike) {
    m << "- Gains: alpha = "
      << fixed(math::NtsmExponent::from_h(s.alpha_h).value().alpha<double>(), 4)
      << ", beta = " << s.beta << ", kappa = " << s.kappa.kappa0 << ", switching layer "
      << s.switching.delta << "; T_bar = " << s.nominal_delay_s << " s; slave feedback "
      << (s.slave_feedback == control::FeedbackType::kNoSelfDelay ? "without self-delay"
                                                                  : "mixed (6.13)")
      << ".\n"
      << "- Impedance (6.9): M_r = diag" << vec(s.inertia) << ", C_r = diag" << vec(s.damping)
      << ", K_r = diag" << vec(s.stiffness) << ", g_r = " << vec(s.bias)
      << ", k_sc1 = " << s.human_scale << ", k_sc2 = " << s.environment_scale << ".\n";
  } else {
    m << "- P-like gains: K_p = " << vec(s.kp) << " N m/rad, K_d = " << vec(s.kd)
      << " N m s/rad.\n";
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

void write_errors(std::ostream& m, const Scenario& sc, const RunResult& r, const TeleopResult& t) {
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
}

void write_force_and_torques(std::ostream& m, const RunResult& r, const TeleopResult& t) {
  m << "## Force feedback on the master (Fig. 6.7)\n\n";
  if (t.force_channel) {
    m << "||f_e fed to (6.9) - f_e at the slave|| over the window: mean " << sci(t.force_error.mean)
      << " N, max " << sci(t.force_error.max) << " N (n = " << t.force_error.n
      << "). At the end: true " << vec(t.force_true_final, 4) << " N, on the master "
      << vec(t.force_master_final, 4) << " N";
    if (t.scheme == "antsm") {
      m << "; the estimated constants c_k of Theta_hat_e " << vec(t.environment_constant_final, 4)
        << " N";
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
    m << "| " << a.name << " | " << vec(a.max_abs_torque, 4) << " | " << fixed(100.0 * ratios[i], 1)
      << "% | " << fixed(100.0 * a.saturated_fraction, 2) << "% |\n";
    write_divergence(m, a);
  }
  if (t.scheme == "antsm") {
    m << "\nCompensatory bounds of the slave over the window: max B_sd (6.15) "
      << sci(t.self_delay_bound_max) << " m/s, max B_a (6.16) " << sci(t.acceleration_bound_max)
      << " m/s^2.\n";
  }
}

}  // namespace

template <>
std::string KindOf<TeleopSpec>::describe(const Scenario& sc) const {
  const auto& t = spec_of<TeleopSpec>(sc);
  return std::string("teleoperation (") + name_of(t.scheme) + "): master " + t.master + ", slave " +
         t.slave;
}

template <>
std::unique_ptr<Run> KindOf<TeleopSpec>::build(const Scenario& sc,
                                               const BusTapFactory& taps) const {
  return std::make_unique<TeleopRun>(sc, taps);
}

template <>
std::size_t KindOf<TeleopSpec>::window_values(const Scenario& sc) const {
  // Per control period: the error and the master's error by component and norm, the force
  // error (teleop_run.cpp).
  return 9 * window_periods(sc);
}

template <>
void KindOf<TeleopSpec>::add_values(const RunResult& r, std::map<std::string, double>& v) const {
  const auto& t = result_of<TeleopResult>(r);
  put_box(v, "teleop.error", t.error);
  if (t.master_error.n > 0) {
    put_box(v, "teleop.master_error", t.master_error);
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

template <>
SummarySection KindOf<TeleopSpec>::summary_section(const RunResult& r) const {
  const auto& t = result_of<TeleopResult>(r);
  SummarySection s;
  s.name = "teleop";
  s.text = {{"scheme", t.scheme}, {"master", t.master}, {"slave", t.slave}};
  std::map<std::string, double> v;
  add_values(r, v);
  for (const auto& [k, value] : v) {
    s.values[k.substr(std::string("teleop.").size())] = value;
  }
  return s;
}

template <>
std::string KindOf<TeleopSpec>::report(const Scenario& sc, const RunResult& r,
                                       bool with_plots) const {
  const auto& t = result_of<TeleopResult>(r);
  std::ostringstream m;
  write_page_head(m, sc, r, t.scheme);
  write_setup(m, sc, t);
  m << thesis_reference_section(sc, r);
  write_errors(m, sc, r, t);
  write_force_and_torques(m, r, t);
  write_bus_section(m, r);
  m << "\n## Network\n\n";
  write_network_table(m, r);
  if (with_plots) {
    m << "\n## Plots\n\n![tracking](tracking.png)\n\n![errors](errors.png)\n\n"
      << "![forces](forces.png)\n\n![torques](torques.png)\n\n![network](network.png)\n";
  }
  m << "\nFiles: `timeseries.csv` (time series; units in `timeseries.schema.json`), `summary.json` "
       "(all figures above), `run.mat` (the time series and the summary for MATLAB / Octave).\n";
  return m.str();
}

template <>
std::vector<PlotFigure> KindOf<TeleopSpec>::plots(
    const Scenario& sc, const std::vector<std::string>& /*columns*/) const {
  const std::string& m = spec_of<TeleopSpec>(sc).master;
  const std::string& s = spec_of<TeleopSpec>(sc).slave;
  std::vector<PlotPanel> tracking;
  std::vector<PlotPanel> forces;
  for (const char* a : {"x", "y", "z"}) {
    const std::string ax(a);
    tracking.push_back({ax + " [m]", {m + "_r_" + ax, m + "_" + ax, s + "_" + ax}});
    forces.push_back({"f_" + ax + " [N]", {"fe_" + ax, "fhat_" + ax}});
  }
  return {
      {"tracking.png",
       sc.name + ": reference x_r (dashed), master x_m and slave x_s (Figs. 6.5-6.6)", tracking},
      {"errors.png",
       sc.name + ": x_s - x_m",
       {{"error [m]", {s + "_e_x", s + "_e_y", s + "_e_z"}}}},
      {"forces.png",
       sc.name + ": environment force at the slave (fe) and on the master (fhat), Fig. 6.7",
       forces},
      {"torques.png",
       sc.name + ": joint torques, dotted: the drives' torque limits",
       {{m + " [N m]",
         {m + "_tau1", m + "_tau2", m + "_tau3"},
         drive_torque_limits(arm_named(sc, m))},
        {s + " [N m]",
         {s + "_tau1", s + "_tau2", s + "_tau3"},
         drive_torque_limits(arm_named(sc, s))}}},
      {"network.png",
       sc.name + ": equivalent delays (3.34) of T1 (master to slave) and T2 (slave to master)",
       {{"equivalent delay [ms]", {"T1_age_ms", "T2_age_ms"}, {}, PanelKind::kDistribution}}},
  };
}

template <>
const RunKind& registered_kind<TeleopSpec>() {
  static const KindOf<TeleopSpec> kind;
  return kind;
}

}  // namespace antsm::sil
