// The report page of a chapter-7 run: the set-up, the wrench allocation of Figs. 7.11-7.13,
// the internal wrench of Figs. 7.7-7.8, the tracking of Figs. 7.5-7.6 and 7.9-7.10, the wrench
// prediction of Fig. 7.4 and the torques (smms_kind.cpp assembles it).
#include "sil/kinds/smms/smms_report.hpp"

#include "firmware/math/ntsm_power.hpp"
#include "sil/report/report_format.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <optional>
#include <ostream>
#include <utility>

namespace antsm::sil {

namespace {

// The thesis's allocation of §7.3 for the two distributions it shows, as printed.
struct ThesisAllocation {
  const char* label;
  const char* object_fz;
  const char* leader_fz;
  const char* follower_fz;
  const char* additional_torque;
  bool equal;  // zeta_0 = zeta_1: the thesis quotes sizes
};

std::optional<ThesisAllocation> thesis_allocation(const SmmsSpec& s) {
  const auto zeta_is = [&](double z0, double z1) {
    return s.zeta.size() == 2 && std::abs(s.zeta[0] - z0) < 1e-9 && std::abs(s.zeta[1] - z1) < 1e-9;
  };
  if (zeta_is(0.5, 0.5)) {
    return ThesisAllocation{"zeta = lambda = 0.5", "about 4.4", "2.2", "2.2", "0", true};
  }
  if (zeta_is(0.3, 0.7)) {
    return ThesisAllocation{"zeta = lambda = [0.3, 0.7]", "-", "-1.232", "-2.864", "0.016", false};
  }
  return std::nullopt;
}

void write_law_setup(std::ostream& m, const Scenario& sc, const SmmsSpec& s) {
  const auto e = math::NtsmExponent::from_h(s.alpha_h);
  m << "- Delays: T_m0 (master to leader) and T_0m (leader to master) from [network.delay], "
    << "mean " << fixed(1e3 * sc.network.delay.mean_s, 1) << " ms (the leader's nominal "
    << "self-delay T1 = " << s.teleop_delay_s << " s); T_i0 (leader to follower) from "
    << "[smms.cooperation_delay], mean " << fixed(1e3 * s.cooperation_delay.mean_s, 1)
    << " ms (nominal T2 = " << s.cooperation_delay_s << " s); packets every "
    << sc.network.packet_period_s * 1e3 << " ms.\n"
    << "- Sliding-mode laws (7.11), (7.30), (7.35), the same for all agents: alpha = "
    << (e ? fixed(e->alpha<double>(), 4) : "invalid h") << ", beta = " << s.beta
    << ", kappa = " << s.kappa.kappa0 << ", switching layer " << s.switching.delta
    << ", Theta_hat(0) = " << s.theta0 << ", D = " << s.delay_rate_bound << ".\n"
    << "- Impedance (7.3): M_r = diag" << vec(s.rate_gain, 2) << " 1/s, C_r = diag"
    << vec(s.admittance, 2) << ".\n"
    << "- Wrench estimator (7.5)-(7.6): h0 = " << s.h0 << ", forgetting rate " << s.forgetting_rate
    << " 1/s.\n";
}

void write_object_setup(std::ostream& m, const SmmsSpec& s) {
  m << "- Object (7.13)-(7.14): m_O = " << s.object_mass_kg
    << " kg (m_O g = " << fixed(s.object_mass_kg * s.gravity, 2) << " N), I_O = diag"
    << vec(s.object_inertia) << " kg m^2, g = " << s.gravity << " m/s^2; "
    << (s.object_torque ? "torque from the object dynamics included"
                        : "no torque produced from the object dynamics (§7.3)")
    << ".\n"
    << "- Grasp offsets, world axes for the object at the placement pose q = "
    << vec(s.placement_joints, 2)
    << " rad of the master (the slaves' bases sit there): r_0 = " << vec(s.leader_offset, 4)
    << " m (leader), r_1 = " << vec(s.follower_offset, 4) << " m (follower).\n"
    << "- Lemma 7.1: zeta = " << list(s.zeta) << ", lambda = " << list(s.lambda) << ".\n"
    << "- Point contacts with friction (7.37): K_stiff^f = " << s.contact_force_stiffness
    << " N/m, K_stiff^t = " << s.contact_torque_stiffness << " N m/rad.\n";
  if (s.slave_torque_limit_nm > 0) {
    m << "- **Deviation from Table 3.4:** slave_torque_limit_nm = " << s.slave_torque_limit_nm
      << " N m lifts the slaves' drive limit (|tau_k| <= that on every joint).\n";
  } else {
    m << "- Slave drives: the limits of Table 3.4.\n";
  }
}

void write_setup(std::ostream& m, const Scenario& sc, const SmmsSpec& s, const SmmsResult& t) {
  m << "## Set-up\n\n"
    << "- Master " << t.master << ", leader " << t.leader << ", follower " << t.follower
    << " (Phantom Omni). The master's motion, delayed by T_m0, is the object's desired motion "
    << "(Remark 7.2).\n";
  write_law_setup(m, sc, s);
  write_object_setup(m, s);
  m << "\n";
}

void write_allocation_table(std::ostream& m, const SmmsResult& t,
                            const std::optional<ThesisAllocation>& th) {
  m << "| component | leader h_0 | follower h_1 | object h_O |";
  if (th) {
    m << " thesis leader | thesis follower | thesis object |";
  }
  m << "\n| --- | --- | --- | --- |" << (th ? " --- | --- | --- |" : "") << "\n";
  for (std::size_t k = 0; k < kWrenchComponents.size(); ++k) {
    const auto i = static_cast<Eigen::Index>(k);
    const bool force = k < 3;
    const int digits = force ? 3 : 5;
    m << "| " << kWrenchComponents[k] << (force ? " (N)" : " (N m)") << " | "
      << fixed(t.leader_wrench_mean(i), digits) << " | " << fixed(t.follower_wrench_mean(i), digits)
      << " | " << fixed(t.object_wrench_mean(i), digits) << " |";
    if (th && k == 2) {
      m << " " << th->leader_fz << " | " << th->follower_fz << " | " << th->object_fz << " |";
    } else if (th) {
      m << " | | |";
    }
    m << "\n";
  }
}

// A 3-vector as a table row: its components, a summary of them (norm or max) and the thesis.
void vec_row(std::ostream& m, const char* label, const Vec3& v, double summary,
             const char* thesis) {
  m << "| " << label << " | " << sci(v(0)) << " | " << sci(v(1)) << " | " << sci(v(2)) << " | "
    << sci(summary) << " | " << thesis << " |\n";
}

void write_torque_balance(std::ostream& m, const SmmsResult& t,
                          const std::optional<ThesisAllocation>& th) {
  m << "\n| | x | y | z | norm | thesis |\n| --- | --- | --- | --- | --- | --- |\n";
  vec_row(m, "displacement Delta (m)", t.displacement, t.displacement.norm(), "");
  vec_row(m, "additional torque Delta x f_O (N m)", t.additional_torque_mean,
          t.additional_torque_mean.norm(), th ? th->additional_torque : "");
  vec_row(m, "allocated torques t_0 + t_1 (N m)", t.allocated_torque_mean,
          t.allocated_torque_mean.norm(), "");
  m << "\nResultant check (7.25), h_O = G h: max ||G h - h_O|| over the window = "
    << sci(t.resultant_error_max) << " (N or N m).\n\n";
}

void write_allocation(std::ostream& m, const SmmsSpec& s, const SmmsResult& t) {
  const auto th = thesis_allocation(s);
  m << "## Wrench allocation (Figs. 7.11-7.13)\n\n"
    << "Lemma 7.1 on the leader, world axes, mean over the window. ";
  if (th) {
    m << "The thesis column is the case " << th->label << ", as printed.";
  } else {
    m << "The thesis shows zeta = [0.5, 0.5] and [0.3, 0.7] only; no thesis column for zeta = "
      << list(s.zeta) << ".";
  }
  m << "\n\n";
  write_allocation_table(m, t, th);
  const double lifted = t.leader_wrench_mean(2) + t.follower_wrench_mean(2);
  m << "\nSign: our h_i is the wrench arm i applies to the object, so the z-forces that hold "
    << "the weight up are positive (+z); the thesis plots the force the object exerts on the "
    << "arms, of the opposite sign (negative in Figs. 7.11-7.12), so compare magnitudes. ";
  if (th && th->equal) {
    m << "For equal zeta the thesis quotes sizes: \"around 4 N\" on the object (m_O g = "
      << fixed(s.object_mass_kg * s.gravity, 2) << " N) split 2.2 / 2.2 N. ";
  }
  m << "Leader + follower f_z = " << fixed(lifted)
    << " N against m_O g = " << fixed(s.object_mass_kg * s.gravity) << " N.";
  if (th && s.lambda != s.zeta) {
    m << " Note: lambda = " << list(s.lambda) << " differs from the thesis's lambda = zeta.";
  }
  m << "\n";
  write_torque_balance(m, t, th);
}

void write_internal(std::ostream& m, const SmmsResult& t) {
  m << "## Internal wrench (Figs. 7.7-7.8)\n\n"
    << "The internal wrench of the point contacts (7.37), largest |component| over the contacts, "
    << "window maximum per axis: the consistent form and (7.37) as printed (element-wise "
    << "squares).\n\n| | x | y | z | max | thesis |\n| --- | --- | --- | --- | --- | --- |\n";
  vec_row(m, "f_int, consistent (N)", t.internal_force_max, t.internal_force_max.maxCoeff(),
          "at most 0.02");
  vec_row(m, "f_int, as printed (N)", t.printed_force_max, t.printed_force_max.maxCoeff(), "");
  vec_row(m, "t_int, consistent (N m)", t.internal_torque_max, t.internal_torque_max.maxCoeff(),
          "almost none");
  vec_row(m, "t_int, as printed (N m)", t.printed_torque_max, t.printed_torque_max.maxCoeff(), "");
  m << "\nNorms per period (largest over the contacts), x 10^-3:\n\n|" << kBoxHeader;
  box_row(m, "norm of f_int (x 10^-3 N)", t.internal_force, 1e3, "");
  box_row(m, "norm of t_int (x 10^-3 N m)", t.internal_torque, 1e3, "");
  m << "\nGrasp squeeze ||(p_1 - p_0) - R(xi_O)(r_1 - r_0)||: max " << milli(t.squeeze_max)
    << " x 10^-3 m over the window, " << milli(t.squeeze_initial) << " x 10^-3 m at t = 0.\n\n";
}

void write_tracking(std::ostream& m, const SmmsResult& t) {
  m << "## Tracking (Figs. 7.5-7.6, 7.9-7.10)\n\n"
    << "Components pooled over x, y and z, x 10^-3 m (positions) and x 10^-3 (orientation "
    << "error e^a); the thesis column gives its bounds [min, max].\n\n|" << kBoxHeader;
  box_row(m, "master - reference x_r, position", t.master_position_error, 1e3, "[-3.179, -0.105]");
  box_row(m, "master - reference x_r, orientation", t.master_orientation_error, 1e3,
          "[-3.684, 4.167]");
  box_row(m, "object - desired (the delayed master), position", t.object_position_error, 1e3, "");
  box_row(m, "object - desired (the delayed master), orientation", t.object_orientation_error, 1e3,
          "");
  box_row(m, "follower - its target, position", t.follower_position_error, 1e3, "");
  box_row(m, "follower - its target, orientation", t.follower_orientation_error, 1e3, "");
  m << "\nConvergence: the master (||p_m - p_r|| last above 1 mm) at "
    << fixed(t.master_convergence_s, 2) << " s (thesis: about 3 s); the object (||p_O - p_O^d|| "
    << "last above 5 mm) at " << fixed(t.object_convergence_s, 2)
    << " s (thesis: the slaves in about 5 s). The thesis's master bounds are the figures it "
    << "also prints for chapter 6 (§6.3.2, Cases 1 and 2).\n\n";
}

void wrench_row(std::ostream& m, const char* label, const Vec6& h) {
  m << "| " << label << " |";
  for (Eigen::Index k = 0; k < 6; ++k) {
    m << " " << fixed(h(k), k < 3 ? 3 : 5) << " |";
  }
  m << "\n";
}

void write_prediction(std::ostream& m, const SmmsResult& t) {
  m << "## Wrench prediction (Fig. 7.4)\n\n"
    << "||h_hat_0 - h_0||, force part, of the master's prediction (7.7) against the wrench the "
    << "leader applies at the same instant (N, n = " << t.force_prediction_error.n << "):\n\n|"
    << kBoxHeader;
  box_row(m, "prediction error (N)", t.force_prediction_error, 1.0, "");
  m << "\nThe measured force carries the leader's accelerations (its payload share m (g - "
       "p_ddot)); "
    << "the prediction is smooth (thesis: \"smooth estimations\"). Force part over the window:\n\n"
    << "| | mean fx (N) | mean fy (N) | mean fz (N) | SD, pooled (N) |\n| --- | --- | --- | --- | "
       "--- |\n"
    << "| measured h_0 | " << fixed(t.measured_force_mean.x()) << " | "
    << fixed(t.measured_force_mean.y()) << " | " << fixed(t.measured_force_mean.z()) << " | "
    << fixed(t.measured_force_sd, 4) << " |\n"
    << "| predicted h_hat_0 | " << fixed(t.predicted_force_mean.x()) << " | "
    << fixed(t.predicted_force_mean.y()) << " | " << fixed(t.predicted_force_mean.z()) << " | "
    << fixed(t.predicted_force_sd, 4) << " |\n";
  m << "\nAt the end:\n\n| | fx (N) | fy (N) | fz (N) | tx (N m) | ty (N m) | tz (N m) |\n"
    << "| --- | --- | --- | --- | --- | --- | --- |\n";
  wrench_row(m, "leader h_0", t.leader_wrench_final);
  wrench_row(m, "master's prediction h_hat_0", t.predicted_wrench_final);
  m << "\n";
}

const AgentResult* agent(const RunResult& r, const std::string& name) {
  const auto it = std::find_if(r.agents.begin(), r.agents.end(),
                               [&](const AgentResult& a) { return a.name == name; });
  return it != r.agents.end() ? &*it : nullptr;
}

void write_torques(std::ostream& m, const RunResult& r, const SmmsResult& t) {
  m << "## Torques\n\n| arm | role | limit tau_max (N m) | largest abs(tau_k) / tau_max_k | max "
       "abs torque (N m) | saturated in window |\n| --- | --- | --- | --- | --- | --- |\n";
  const std::string slave_limit = vec(t.slave_torque_limit);
  const std::array<std::pair<const std::string*, double>, 3> arms{
      {{&t.master, t.master_torque_ratio},
       {&t.leader, t.leader_torque_ratio},
       {&t.follower, t.follower_torque_ratio}}};
  const std::array<const char*, 3> roles{"master", "leader", "follower"};
  for (std::size_t i = 0; i < arms.size(); ++i) {
    const auto& [name, ratio] = arms[i];
    const AgentResult* a = agent(r, *name);
    m << "| " << *name << " | " << roles[i] << " | " << (i == 0 ? "Table 3.4" : slave_limit)
      << " | " << fixed(100.0 * ratio, 1) << "% | " << (a != nullptr ? vec(a->max_abs_torque) : "-")
      << " | " << (a != nullptr ? fixed(100.0 * a->saturated_fraction, 2) + "%" : "-") << " |\n";
    if (a != nullptr && a->diverged) {
      m << "\n**" << a->name << " diverged** (non-finite plant state).\n\n";
    }
  }
}

}  // namespace

void write_smms_sections(std::ostream& m, const Scenario& sc, const RunResult& r) {
  const auto& s = spec_of<SmmsSpec>(sc);
  const auto& t = result_of<SmmsResult>(r);
  write_setup(m, sc, s, t);
  write_allocation(m, s, t);
  write_internal(m, t);
  write_tracking(m, t);
  write_prediction(m, t);
  write_torques(m, r, t);
}

}  // namespace antsm::sil
