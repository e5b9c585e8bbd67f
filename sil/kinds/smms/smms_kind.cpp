// The single-master-multiple-slave kind (chapter 7): its run (smms_run.hpp), its summary keys
// "smms.*", its report page (smms_report.cpp) and the plots of Figs. 7.4-7.13.
#include "sil/sim/run_kind.hpp"

#include "sil/kinds/smms/smms_report.hpp"
#include "sil/kinds/smms/smms_run.hpp"
#include "sil/report/plotter.hpp"
#include "sil/report/report_format.hpp"
#include "sil/sim/run_size.hpp"

#include <array>
#include <cstddef>
#include <sstream>
#include <utility>
#include <vector>

namespace antsm::sil {

namespace {

constexpr std::array<const char*, 3> kAxes{"x", "y", "z"};

template <typename V, std::size_t K>
void put_components(std::map<std::string, double>& v, const std::string& p, const V& x,
                    const std::array<const char*, K>& names) {
  for (std::size_t k = 0; k < K; ++k) {
    v[p + "." + names[k]] = x(static_cast<Eigen::Index>(k));
  }
}

std::vector<std::string> suffixed(const std::string& stem, const std::array<const char*, 3>& s) {
  return {stem + s[0], stem + s[1], stem + s[2]};
}

std::vector<std::string> axes_of(const std::string& stem) {
  return suffixed(stem, kAxes);
}

std::vector<std::string> joints_of(const std::string& stem) {
  return suffixed(stem, {"1", "2", "3"});
}

// One panel per axis a, holding the columns stem + a of every stem.
std::vector<PlotPanel> per_axis(const std::string& name, const std::string& unit,
                                const std::vector<std::string>& stems) {
  std::vector<PlotPanel> out;
  for (const char* a : kAxes) {
    std::vector<std::string> cols;
    cols.reserve(stems.size());
    for (const auto& s : stems) {
      cols.push_back(s + a);
    }
    out.push_back({name + a + " [" + unit + "]", cols});
  }
  return out;
}

// The drive torque limits of the arm called name; none when the scenario has no such arm (a
// report built from a result alone, as the report tests do).
std::vector<double> limits_of(const Scenario& sc, const std::string& name) {
  for (const auto& a : sc.arms) {
    if (a.name == name) {
      return drive_torque_limits(a);
    }
  }
  return {};
}

std::vector<PlotFigure> plot_specs(const Scenario& sc) {
  const std::string& n = sc.name;
  const auto& smms = spec_of<SmmsSpec>(sc);
  std::vector<PlotPanel> object = per_axis("", "m", {"m_", "obj_"});
  object.push_back({"e^a object - desired", axes_of("obj_ea_")});
  return {
      {"master_tracking.png", n + ": master x_m and its reference x_r (7.3), Fig. 7.5",
       per_axis("", "m", {"m_r_", "m_"})},
      {"master_orientation.png",
       n + ": orientation error e^a of the master against x_r, Fig. 7.6",
       {{"e^a", axes_of("m_ea_")}}},
      {"object.png", n + ": object (from the leader's grasp) against the master, Figs. 7.9-7.10",
       object},
      {"forces.png",
       n + ": allocated forces, leader hL, follower hF, object hO (Figs. 7.11-7.12; ours: on "
           "the object)",
       per_axis("f_", "N", {"hL_f", "hF_f", "hO_f"})},
      {"allocated_torques.png",
       n + ": allocated torques hL, hF and the additional torque Delta x f_O, Fig. 7.13",
       per_axis("t_", "N m", {"hL_t", "hF_t", "tadd_"})},
      {"internal.png",
       n + ": internal wrench at the leader's contact (7.37), Figs. 7.7-7.8",
       {{"f_int [N]", axes_of("fint_")}, {"t_int [N m]", axes_of("tint_")}}},
      {"prediction.png", n + ": leader's force h0 and the master's prediction hhat (7.7), Fig. 7.4",
       per_axis("f_", "N", {"h0_f", "hhat_f"})},
      {"torques.png",
       n + ": joint torques, dotted: the drives' torque limits",
       {{"master [N m]", joints_of("m_tau"), limits_of(sc, smms.master)},
        {"leader [N m]", joints_of("l_tau"), limits_of(sc, smms.leader)},
        {"follower [N m]", joints_of("f_tau"), limits_of(sc, smms.follower)}}},
      {"network.png",
       n + ": equivalent delays (3.34) of the channels",
       {{"equivalent delay [ms]",
         {"Tm0_age_ms", "T0m_age_ms", "Ti0_age_ms"},
         {},
         PanelKind::kDistribution}}},
  };
}

}  // namespace

template <>
std::string KindOf<SmmsSpec>::describe(const Scenario& sc) const {
  const auto& s = spec_of<SmmsSpec>(sc);
  return "single master, cooperating slaves: master " + s.master + ", leader " + s.leader +
         ", follower " + s.follower;
}

template <>
std::unique_ptr<Run> KindOf<SmmsSpec>::build(const Scenario& sc, const BusTapFactory& taps) const {
  return std::make_unique<SmmsRun>(sc, taps);
}

template <>
std::size_t KindOf<SmmsSpec>::window_values(const Scenario& sc) const {
  // Per control period: six series by component, six by norm (SmmsWindow, smms_metrics.cpp).
  return 24 * window_periods(sc);
}

template <>
void KindOf<SmmsSpec>::add_values(const RunResult& r, std::map<std::string, double>& v) const {
  const auto& s = result_of<SmmsResult>(r);
  put_components(v, "smms.object_wrench", s.object_wrench_mean, kWrenchComponents);
  put_components(v, "smms.leader_wrench", s.leader_wrench_mean, kWrenchComponents);
  put_components(v, "smms.follower_wrench", s.follower_wrench_mean, kWrenchComponents);
  put_components(v, "smms.leader_wrench_final", s.leader_wrench_final, kWrenchComponents);
  put_components(v, "smms.predicted_wrench_final", s.predicted_wrench_final, kWrenchComponents);
  const std::array<std::pair<const char*, const Vec3*>, 10> vectors{{
      {"smms.measured_force_mean", &s.measured_force_mean},
      {"smms.predicted_force_mean", &s.predicted_force_mean},
      {"smms.displacement", &s.displacement},
      {"smms.additional_torque", &s.additional_torque_mean},
      {"smms.allocated_torque", &s.allocated_torque_mean},
      {"smms.internal_force_max", &s.internal_force_max},
      {"smms.internal_torque_max", &s.internal_torque_max},
      {"smms.printed_force_max", &s.printed_force_max},
      {"smms.printed_torque_max", &s.printed_torque_max},
      {"smms.slave_torque_limit", &s.slave_torque_limit},
  }};
  for (const auto& [key, x] : vectors) {
    put_components(v, key, *x, kAxes);
  }
  v["smms.internal_force_max.max"] = s.internal_force_max.maxCoeff();
  v["smms.internal_torque_max.max"] = s.internal_torque_max.maxCoeff();
  v["smms.resultant_error_max"] = s.resultant_error_max;
  v["smms.squeeze_max"] = s.squeeze_max;
  v["smms.squeeze_initial"] = s.squeeze_initial;
  v["smms.measured_force_sd"] = s.measured_force_sd;
  v["smms.predicted_force_sd"] = s.predicted_force_sd;
  v["smms.master_convergence_s"] = s.master_convergence_s;
  v["smms.object_convergence_s"] = s.object_convergence_s;
  v["smms.torque_ratio.master"] = s.master_torque_ratio;
  v["smms.torque_ratio.leader"] = s.leader_torque_ratio;
  v["smms.torque_ratio.follower"] = s.follower_torque_ratio;
  const std::array<std::pair<const char*, const BoxStats*>, 9> boxes{{
      {"smms.internal_force", &s.internal_force},
      {"smms.internal_torque", &s.internal_torque},
      {"smms.master_position_error", &s.master_position_error},
      {"smms.master_orientation_error", &s.master_orientation_error},
      {"smms.object_position_error", &s.object_position_error},
      {"smms.object_orientation_error", &s.object_orientation_error},
      {"smms.follower_position_error", &s.follower_position_error},
      {"smms.follower_orientation_error", &s.follower_orientation_error},
      {"smms.force_prediction_error", &s.force_prediction_error},
  }};
  for (const auto& [key, b] : boxes) {
    put_box(v, key, *b);
  }
}

template <>
SummarySection KindOf<SmmsSpec>::summary_section(const RunResult& r) const {
  const auto& t = result_of<SmmsResult>(r);
  SummarySection s;
  s.name = "smms";
  s.text = {{"master", t.master}, {"leader", t.leader}, {"follower", t.follower}};
  std::map<std::string, double> v;
  add_values(r, v);
  for (const auto& [k, value] : v) {
    s.values[k.substr(std::string("smms.").size())] = value;
  }
  return s;
}

template <>
std::string KindOf<SmmsSpec>::report(const Scenario& sc, const RunResult& r,
                                     bool with_plots) const {
  std::ostringstream m;
  write_page_head(m, sc, r, "single master, two cooperating slaves");
  write_smms_sections(m, sc, r);
  m << "\n" << thesis_reference_section(sc, r);
  write_bus_section(m, r);
  m << "\n## Network\n\n";
  write_network_table(m, r);
  if (with_plots) {
    m << "\n## Plots\n";
    for (const auto& p : plot_specs(sc)) {
      m << "\n![" << p.file.substr(0, p.file.size() - 4) << "](" << p.file << ")\n";
    }
  }
  m << "\nFiles: `timeseries.csv` (time series; units in `timeseries.schema.json`), `summary.json` "
       "(all figures above), `run.mat` (the time series and the summary for MATLAB / Octave).\n";
  return m.str();
}

template <>
std::vector<PlotFigure> KindOf<SmmsSpec>::plots(const Scenario& sc,
                                                const std::vector<std::string>& /*columns*/) const {
  return plot_specs(sc);
}

template <>
const RunKind& registered_kind<SmmsSpec>() {
  static const KindOf<SmmsSpec> kind;
  return kind;
}

}  // namespace antsm::sil
