// The consensus kind (chapters 4-5): its run (consensus_run.hpp), its report page (tracking
// errors, the §4.3 estimation and selection, the CAN buses, the graph and its links) and its
// plots.
#include "sil/sim/run_kind.hpp"

#include "sil/kinds/consensus/consensus_run.hpp"
#include "sil/report/plotter.hpp"
#include "sil/report/report_format.hpp"
#include "sil/sim/run_size.hpp"

#include <algorithm>
#include <sstream>

namespace antsm::sil {

namespace {

using Columns = std::vector<std::string>;

// §4.3: noise estimates against the truth, velocity estimation, energy index, selection.
void write_estimation_section(std::ostream& m, const RunResult& r) {
  const bool any = std::any_of(r.agents.begin(), r.agents.end(), [](const AgentResult& a) {
    return a.estimated || a.energy_index.n > 0;
  });
  if (!any) {
    return;
  }
  m << "\n## Estimation and neighbour selection (§4.3)\n\n"
    << "| agent | R true (rad^2) | R estimate (rad^2) | V_q true / estimate (rad^2/s) | velocity "
       "error RMS (rad/s) | P repairs / resets | energy index mean / min | neighbours used |\n"
    << "| --- | --- | --- | --- | --- | --- | --- | --- |\n";
  const auto triple = [](const Vec3& v) { return sci(v(0)) + ", " + sci(v(1)) + ", " + sci(v(2)); };
  for (const auto& a : r.agents) {
    m << "| " << a.name << " | ";
    if (a.estimated) {
      m << triple(a.measurement_variance_true) << " | " << triple(a.measurement_variance_estimate)
        << " | " << triple(a.position_intensity_true) << " / "
        << triple(a.position_intensity_estimate) << " | " << sci(a.velocity_error_rms) << " | "
        << a.covariance_repairs << " / " << a.covariance_resets << " | ";
    } else {
      m << "- | - | - | - | - | ";
    }
    if (a.energy_index.n > 0) {
      m << fixed(a.energy_index.mean, 3) << " / " << fixed(a.energy_index.min, 3) << " | "
        << fixed(100.0 * a.selected_fraction, 1) << "% |\n";
    } else {
      m << "- | - |\n";
    }
  }
}

void write_tracking_section(std::ostream& m, const Scenario& sc, const RunResult& r) {
  m << "## Tracking error ||p_i - p_0|| over [" << sc.metrics_from_s << ", " << sc.metrics_to_s
    << "] s\n\n"
    << "| agent | mean (m) | median (m) | IQR (m) | outliers | max (m) | final (m) | max abs "
       "torque (N m) | saturated |\n"
    << "| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const auto& a : r.agents) {
    m << "| " << a.name << " (" << a.model << ") | " << sci(a.error.mean) << " | "
      << sci(a.error.median) << " | [" << sci(a.error.q1) << ", " << sci(a.error.q3) << "] | "
      << a.error.outliers << " | " << sci(a.error.max) << " | " << sci(a.final_error) << " | "
      << fixed(a.max_abs_torque(0)) << ", " << fixed(a.max_abs_torque(1)) << ", "
      << fixed(a.max_abs_torque(2)) << " | " << fixed(100.0 * a.saturated_fraction, 1) << "% |\n";
    write_divergence(m, a);
  }
}

// The columns of the table that end in suffix (and start with prefix).
Columns with_suffix(const Columns& cols, const std::string& suffix,
                    const std::string& prefix = "") {
  Columns out;
  for (const auto& c : cols) {
    if (c.size() > suffix.size() && c.ends_with(suffix) && c.starts_with(prefix)) {
      out.push_back(c);
    }
  }
  return out;
}

// Per arm: the columns that start with <arm>_<stem> (and are longer than that).
std::vector<PlotPanel> per_arm(const Scenario& sc, const Columns& cols, const std::string& stem,
                               const std::string& unit) {
  std::vector<PlotPanel> out;
  for (const auto& a : sc.arms) {
    const std::string head = a.name + "_" + stem;
    Columns c;
    for (const auto& col : cols) {
      if (col.starts_with(head) && col.size() > head.size()) {
        c.push_back(col);
      }
    }
    out.push_back({a.name + " " + unit, c});
  }
  return out;
}

// §4.3: Fig. 4.17, 4.18(a) and 4.21 counterparts.
void add_estimation_plots(const Scenario& sc, const Columns& cols, std::vector<PlotFigure>& out) {
  const ControllerSpec& c = spec_of<ConsensusSpec>(sc).controller;
  if (c.estimator.enabled) {
    std::vector<PlotPanel> est = per_arm(sc, cols, "R", "R [rad^2]");
    est.push_back({"velocity error [rad/s]", with_suffix(cols, "_qd_err")});
    const std::string a0 = sc.arms.front().name;
    est.push_back({a0 + " q1 [rad] (Fig. 4.17)", {a0 + "_qm1", a0 + "_q1", a0 + "_qhat1"}});
    out.push_back({"estimation.png",
                   sc.name + ": measurement-noise estimates (4.33), dashed: true (Fig. 4.18a)",
                   est});
  }
  if (!c.energy.damping.empty()) {
    std::vector<PlotPanel> en{{"energy index", with_suffix(cols, "_varpi")},
                              {"||E|| [J]", with_suffix(cols, "_E")}};
    if (c.selection.enabled) {
      for (const auto& a : sc.arms) {
        const auto sel = with_suffix(cols, "_to_" + a.name + "_omega");
        if (!sel.empty()) {
          en.push_back({"Omega into " + a.name, sel});
        }
      }
    }
    out.push_back(
        {"energy.png", sc.name + ": energy indexes (4.35) and selection indexes (Fig. 4.21)", en});
  }
}

}  // namespace

template <>
std::string KindOf<ConsensusSpec>::describe(const Scenario& sc) const {
  const Graph g(sc.network.adjacency, sc.network.leader_weights);
  const GraphReport& r = g.report();
  return std::string("graph: leader globally reachable, followers ") +
         (r.followers_strongly_connected ? "strongly"
                                         : (r.followers_weakly_connected ? "weakly" : "not")) +
         " connected, " + (r.followers_balanced ? "balanced" : "unbalanced");
}

template <>
std::unique_ptr<Run> KindOf<ConsensusSpec>::build(const Scenario& sc,
                                                  const BusTapFactory& taps) const {
  return std::make_unique<ConsensusRun>(sc, taps);
}

template <>
std::size_t KindOf<ConsensusSpec>::window_values(const Scenario& sc) const {
  // Per follower: the errors, orientation errors, x errors and energy indexes (consensus_run).
  return 4 * sc.arms.size() * window_rows(sc);
}

template <>
void KindOf<ConsensusSpec>::add_values(const RunResult& /*r*/,
                                       std::map<std::string, double>& /*v*/) const {
  // Every figure of a consensus run is an agent's or a link's (the common keys).
}

template <>
SummarySection KindOf<ConsensusSpec>::summary_section(const RunResult& r) const {
  const GraphReport& g = result_of<ConsensusResult>(r).graph;
  SummarySection s;
  s.name = "graph";
  s.flags = {{"leader_globally_reachable", g.leader_globally_reachable},
             {"followers_strongly_connected", g.followers_strongly_connected},
             {"followers_weakly_connected", g.followers_weakly_connected},
             {"followers_balanced", g.followers_balanced}};
  return s;
}

template <>
std::string KindOf<ConsensusSpec>::report(const Scenario& sc, const RunResult& r,
                                          bool with_plots) const {
  const GraphReport& g = result_of<ConsensusResult>(r).graph;
  std::ostringstream m;
  write_page_head(m, sc, r, "");
  m << thesis_reference_section(sc, r);
  write_tracking_section(m, sc, r);
  write_estimation_section(m, r);
  write_bus_section(m, r);
  m << "\n## Network\n\nGraph: leader globally reachable: " << yes(g.leader_globally_reachable)
    << "; followers strongly connected: " << yes(g.followers_strongly_connected)
    << ", weakly connected: " << yes(g.followers_weakly_connected)
    << ", balanced: " << yes(g.followers_balanced) << ".\n\n";
  write_network_table(m, r);
  if (with_plots) {
    const ControllerSpec& c = spec_of<ConsensusSpec>(sc).controller;
    m << "\n## Plots\n\n![tracking](tracking.png)\n\n![errors](errors.png)\n\n"
      << "![torques](torques.png)\n\n![network](network.png)\n";
    if (c.estimator.enabled) {
      m << "\n![estimation](estimation.png)\n";
    }
    if (!c.energy.damping.empty()) {
      m << "\n![energy](energy.png)\n";
    }
  }
  m << "\nFiles: `timeseries.csv` (time series; units in `timeseries.schema.json`), `summary.json` "
       "(all figures above), `run.mat` (the time series and the summary for MATLAB / Octave).\n";
  return m.str();
}

template <>
std::vector<PlotFigure> KindOf<ConsensusSpec>::plots(const Scenario& sc,
                                                     const Columns& cols) const {
  std::vector<PlotPanel> tracking;
  for (const char* axis : {"x", "y", "z"}) {
    const auto c = with_suffix(cols, std::string("_") + axis);  // L_<axis> (leader) first
    tracking.push_back({std::string(axis) + " [m]", c});
  }
  std::vector<PlotPanel> torques = per_arm(sc, cols, "tau", "torque [N m]");
  for (std::size_t i = 0; i < torques.size(); ++i) {
    torques[i].limits = drive_torque_limits(sc.arms[i]);
  }
  std::vector<PlotFigure> out{
      {"tracking.png", sc.name + ": end-effector positions (L: leader, dashed)", tracking},
      {"errors.png",
       sc.name + ": tracking error ||p_i - p_0||",
       {{"error [m]", with_suffix(cols, "_e")}}},
      {"torques.png", sc.name + ": applied joint torques, dotted: the drives' torque limits",
       torques},
      {"network.png",
       sc.name + ": per link, the equivalent delay (3.34) and the lost packets",
       {{"equivalent delay [ms]", with_suffix(cols, "_age_ms"), {}, PanelKind::kDistribution},
        {"lost packets (a run of marks is a burst)",
         with_suffix(cols, "_lost"),
         {},
         PanelKind::kEvents}}}};
  add_estimation_plots(sc, cols, out);
  return out;
}

template <>
const RunKind& registered_kind<ConsensusSpec>() {
  static const KindOf<ConsensusSpec> kind;
  return kind;
}

}  // namespace antsm::sil
