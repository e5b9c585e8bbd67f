#include "sil/report/run_report.hpp"

#include "sil/report/atomic_file.hpp"
#include "sil/report/plotter.hpp"
#include "sil/report/smms_report.hpp"
#include "sil/report/teleop_report.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace antsm::sil {

namespace {

std::string sci(double v, int digits = 3) {
  if (!std::isfinite(v)) {
    return "n/a";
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

const char* yes(bool b) {
  return b ? "yes" : "no";
}

toml::table box_table(const BoxStats& b) {
  return toml::table{{"n", static_cast<std::int64_t>(b.n)},
                     {"mean", b.mean},
                     {"stddev", b.stddev},
                     {"median", b.median},
                     {"q1", b.q1},
                     {"q3", b.q3},
                     {"iqr", b.iqr},
                     {"min", b.min},
                     {"max", b.max},
                     {"outliers", static_cast<std::int64_t>(b.outliers)}};
}

}  // namespace

namespace {

// The per-link figures and, for a teleoperation or cooperation run, the "teleop.*" or
// "smms.*" keys.
void add_run_level_values(std::map<std::string, double>& v, const RunResult& r) {
  for (const auto& l : r.links) {
    const std::string p = "links." + l.from + "_to_" + l.to + ".";
    v[p + "loss_rate"] = l.stats.loss_rate();
    v[p + "mean_burst"] = l.stats.mean_burst();
    v[p + "mean_delay_s"] = l.stats.mean_delay_s();
    v[p + "max_age_s"] = l.max_age_s;
  }
  if (r.teleop) {
    add_teleop_values(v, *r.teleop);
  }
  if (r.smms) {
    add_smms_values(v, *r.smms);
  }
}

}  // namespace

std::map<std::string, double> summary_values(const Scenario& sc, const RunResult& r) {
  std::map<std::string, double> v;
  v["run.wall_s"] = r.wall_s;
  v["run.realtime_factor"] = r.wall_s > 0 ? r.simulated_s / r.wall_s : 0.0;
  for (const auto& a : r.agents) {
    const std::string p = "agents." + a.name + ".";
    v[p + "error.mean"] = a.error.mean;
    v[p + "error.stddev"] = a.error.stddev;
    v[p + "error.median"] = a.error.median;
    v[p + "error.q1"] = a.error.q1;
    v[p + "error.q3"] = a.error.q3;
    v[p + "error.iqr"] = a.error.iqr;
    v[p + "error.min"] = a.error.min;
    v[p + "error.max"] = a.error.max;
    v[p + "error.outliers"] = static_cast<double>(a.error.outliers);
    v[p + "error.final"] = a.final_error;
    v[p + "error_x.mean"] = a.error_x.mean;
    v[p + "error_x.stddev"] = a.error_x.stddev;
    v[p + "error_x.median"] = a.error_x.median;
    v[p + "error_x.max"] = a.error_x.max;
    v[p + "lag_s"] = a.lag_s;
    v[p + "convergence_s"] = a.convergence_s;
    if (sc.transition_axis >= 0) {
      v[p + "transition.overshoot_pre_pct"] = a.transition.overshoot_pre_pct;
      v[p + "transition.undershoot_pre_pct"] = a.transition.undershoot_pre_pct;
      v[p + "transition.overshoot_post_pct"] = a.transition.overshoot_post_pct;
      v[p + "transition.undershoot_post_pct"] = a.transition.undershoot_post_pct;
      v[p + "transition.transition_s"] = a.transition.transition_s;
      v[p + "transition.settling_s"] =
          a.transition.settled ? a.transition.settling_s : std::nan("");
    }
    v[p + "orientation_error.mean"] = a.orientation_error.mean;
    v[p + "orientation_error.median"] = a.orientation_error.median;
    v[p + "orientation_error.iqr"] = a.orientation_error.iqr;
    v[p + "orientation_error.max"] = a.orientation_error.max;
    v[p + "saturated_fraction"] = a.saturated_fraction;
    if (a.bus) {
      v[p + "bus.load"] = a.bus->load;
      v[p + "bus.faulted"] = a.bus->fault == node::ArmFault::kNone ? 0.0 : 1.0;
      v[p + "bus.stale_steps"] = a.bus->stale_steps;
      v[p + "bus.errors"] = a.bus->tx_failures + a.bus->rx_overruns + a.bus->watchdog_expiries +
                            a.bus->rejected_frames + a.bus->overruns;
    }
    for (int k = 0; k < 3; ++k) {
      v[p + "max_abs_torque." + std::to_string(k + 1)] = a.max_abs_torque(k);
    }
    if (a.energy_index.n > 0) {
      v[p + "energy_index.mean"] = a.energy_index.mean;
      v[p + "energy_index.min"] = a.energy_index.min;
      v[p + "selected_fraction"] = a.selected_fraction;
    }
    if (a.estimated) {
      for (int k = 0; k < 3; ++k) {
        const std::string j = std::to_string(k + 1);
        v[p + "noise.R" + j + ".true"] = a.measurement_variance_true(k);
        v[p + "noise.R" + j + ".estimate"] = a.measurement_variance_estimate(k);
        v[p + "noise.Vq" + j + ".true"] = a.position_intensity_true(k);
        v[p + "noise.Vq" + j + ".estimate"] = a.position_intensity_estimate(k);
      }
      v[p + "ukf.velocity_error_rms"] = a.velocity_error_rms;
      v[p + "ukf.covariance_repairs"] = a.covariance_repairs;
      v[p + "ukf.covariance_resets"] = a.covariance_resets;
    }
  }
  v["agents.all.error.mean"] = r.pooled_error.mean;
  v["agents.all.error.median"] = r.pooled_error.median;
  v["agents.all.error.q1"] = r.pooled_error.q1;
  v["agents.all.error.q3"] = r.pooled_error.q3;
  v["agents.all.error.iqr"] = r.pooled_error.iqr;
  v["agents.all.error.max"] = r.pooled_error.max;
  v["agents.all.error.outliers"] = static_cast<double>(r.pooled_error.outliers);
  add_run_level_values(v, r);
  return v;
}

namespace {

// One agent's entry of summary.json.
toml::table agent_table(const AgentResult& a) {
  toml::array tau;
  for (int k = 0; k < 3; ++k) {
    tau.push_back(a.max_abs_torque(k));
  }
  toml::table t{{"model", a.model},
                {"error_m", box_table(a.error)},
                {"orientation_error", box_table(a.orientation_error)},
                {"lag_s", a.lag_s},
                {"convergence_s", a.convergence_s},
                {"final_error_m", a.final_error},
                {"max_abs_torque_nm", tau},
                {"saturated_fraction", a.saturated_fraction},
                {"rejected_steps", static_cast<std::int64_t>(a.rejected_steps)},
                {"diverged", a.diverged}};
  if (a.bus) {
    const NodeBusStats& b = *a.bus;
    const auto i64 = [](auto x) { return static_cast<std::int64_t>(x); };
    t.insert("can_bus", toml::table{{"load", b.load},
                                    {"frames", i64(b.frames)},
                                    {"arm_fault", name_of(b.fault)},
                                    {"loop_overruns", i64(b.overruns)},
                                    {"stale_steps", i64(b.stale_steps)},
                                    {"tx_failures", i64(b.tx_failures)},
                                    {"rx_overruns", i64(b.rx_overruns)},
                                    {"watchdog_expiries", i64(b.watchdog_expiries)},
                                    {"rejected_frames", i64(b.rejected_frames)}});
  }
  return t;
}

// A run-level section of summary.json: head plus the values with their prefix dropped.
toml::table prefixed_table(toml::table head, const std::map<std::string, double>& values,
                           const std::string& prefix) {
  for (const auto& [k, value] : values) {
    head.insert(k.substr(prefix.size()), value);
  }
  return head;
}

}  // namespace

std::string summary_json(const Scenario& sc, const RunResult& r) {
  toml::table root;
  root.insert("scenario", toml::table{{"name", sc.name},
                                      {"file", sc.file},
                                      {"thesis", sc.thesis_section},
                                      {"seed", static_cast<std::int64_t>(sc.seed)},
                                      {"duration_s", sc.duration_s},
                                      {"control_period_s", sc.control_period_s},
                                      {"physics_step_s", sc.physics_step_s},
                                      {"metrics_from_s", sc.metrics_from_s},
                                      {"metrics_to_s", sc.metrics_to_s}});
  toml::array overrides;
  for (const auto& o : sc.overrides) {
    overrides.push_back(o);
  }
  root["scenario"].as_table()->insert("overrides", overrides);
  root.insert("run", toml::table{{"simulated_s", r.simulated_s},
                                 {"wall_s", r.wall_s},
                                 {"realtime_factor", r.wall_s > 0 ? r.simulated_s / r.wall_s : 0.0},
                                 {"control_steps", static_cast<std::int64_t>(r.control_steps)}});
  if (r.teleop) {  // the fixed master-slave pair: no graph; the chapter-6 figures instead
    std::map<std::string, double> t;
    add_teleop_values(t, *r.teleop);
    root.insert("teleop", prefixed_table(toml::table{{"scheme", r.teleop->scheme},
                                                     {"master", r.teleop->master},
                                                     {"slave", r.teleop->slave}},
                                         t, "teleop."));
  } else if (r.smms) {  // one master, two slaves holding an object: the chapter-7 figures
    std::map<std::string, double> s;
    add_smms_values(s, *r.smms);
    root.insert("smms", prefixed_table(toml::table{{"master", r.smms->master},
                                                   {"leader", r.smms->leader},
                                                   {"follower", r.smms->follower}},
                                       s, "smms."));
  } else {
    root.insert("graph",
                toml::table{{"leader_globally_reachable", r.graph.leader_globally_reachable},
                            {"followers_strongly_connected", r.graph.followers_strongly_connected},
                            {"followers_weakly_connected", r.graph.followers_weakly_connected},
                            {"followers_balanced", r.graph.followers_balanced}});
  }
  toml::table agents;
  for (const auto& a : r.agents) {
    agents.insert(a.name, agent_table(a));
  }
  root.insert("agents", agents);
  toml::table links;
  for (const auto& l : r.links) {
    links.insert(l.from + "_to_" + l.to,
                 toml::table{{"weight", l.weight},
                             {"sent", static_cast<std::int64_t>(l.stats.sent)},
                             {"lost", static_cast<std::int64_t>(l.stats.lost)},
                             {"overflowed", static_cast<std::int64_t>(l.stats.overflowed)},
                             {"rejected", static_cast<std::int64_t>(l.rejected)},
                             {"loss_rate", l.stats.loss_rate()},
                             {"bursts", static_cast<std::int64_t>(l.stats.bursts)},
                             {"mean_burst", l.stats.mean_burst()},
                             {"longest_burst", static_cast<std::int64_t>(l.stats.longest_burst)},
                             {"delay_min_s", l.stats.delay_min_s},
                             {"delay_mean_s", l.stats.mean_delay_s()},
                             {"delay_max_s", l.stats.delay_max_s},
                             {"stale_arrivals", static_cast<std::int64_t>(l.stale)},
                             {"max_equivalent_delay_s", l.max_age_s}});
  }
  root.insert("links", links);
  toml::array refs;
  const auto values = summary_values(sc, r);
  for (const auto& ref : sc.references) {
    const auto it = values.find(ref.metric);
    refs.push_back(toml::table{{"label", ref.label},
                               {"metric", ref.metric},
                               {"thesis", ref.value},
                               {"ours", it != values.end() ? it->second : std::nan("")},
                               {"unit", ref.unit}});
  }
  root.insert("thesis_reference", refs);
  std::ostringstream s;
  s << toml::json_formatter{root} << "\n";
  return s.str();
}

namespace {

// Each arm's CAN bus when the controllers ran inside the nodes.
void write_bus_section(std::ostream& m, const RunResult& r) {
  if (r.agents.empty() || !r.agents.front().bus) {
    m << "\n## CAN buses\n\nDirect wiring: the laws were called without the CAN nodes.\n";
    return;
  }
  m << "\n## CAN buses\n\nEach arm's controller ran in its arm-controller node; joint state "
       "and torques crossed the arm's bus (1 SYNC, one feedback PDO per joint and one shared "
       "command PDO per period).\n\n"
    << "| agent | bus load | frames | arm fault | loop overruns | stale steps | tx refused | "
       "rx overruns | watchdog expiries | rejected frames |\n"
    << "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const auto& a : r.agents) {
    if (!a.bus) {
      continue;
    }
    const NodeBusStats& b = *a.bus;
    m << "| " << a.name << " | " << fixed(100.0 * b.load, 1) << "% | " << b.frames << " | "
      << name_of(b.fault) << " | " << b.overruns << " | " << b.stale_steps << " | " << b.tx_failures
      << " | " << b.rx_overruns << " | " << b.watchdog_expiries << " | " << b.rejected_frames
      << " |\n";
  }
}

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

}  // namespace

std::string thesis_reference_section(const Scenario& sc, const RunResult& r) {
  if (sc.references.empty()) {
    return "";
  }
  std::ostringstream m;
  m << "## Against the thesis\n\n| quantity | thesis | ours | unit |\n| --- | --- | --- | --- |\n";
  const auto values = summary_values(sc, r);
  for (const auto& ref : sc.references) {
    const auto it = values.find(ref.metric);
    m << "| " << ref.label << " | " << sci(ref.value) << " | "
      << (it != values.end() ? sci(it->second) : "missing: " + ref.metric) << " | " << ref.unit
      << " |\n";
  }
  m << "\n";
  return m.str();
}

std::string report_markdown(const Scenario& sc, const RunResult& r, bool with_plots) {
  if (r.teleop) {
    return teleop_report_markdown(sc, r, with_plots);
  }
  if (r.smms) {
    return smms_report_markdown(sc, r, with_plots);
  }
  std::ostringstream m;
  m << "# " << sc.name << "\n\n";
  if (!sc.description.empty()) {
    m << sc.description << "\n\n";
  }
  if (!sc.thesis_section.empty()) {
    m << "Thesis: " << sc.thesis_section << ". ";
  }
  m << "Scenario file: `" << sc.file << "`, seed " << sc.seed << ".";
  if (!sc.overrides.empty()) {
    m << " Overrides:";
    for (const auto& o : sc.overrides) {
      m << " `" << o << "`";
    }
  }
  m << "\n\n";
  m << "Simulated " << fixed(r.simulated_s, 2) << " s in " << fixed(r.wall_s, 2) << " s wall ("
    << fixed(r.wall_s > 0 ? r.simulated_s / r.wall_s : 0.0, 0) << "x real time); control period "
    << sc.control_period_s * 1e3 << " ms, physics step " << sc.physics_step_s * 1e3 << " ms.\n\n";
  m << thesis_reference_section(sc, r);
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
    if (a.diverged) {
      m << "\n**" << a.name << " diverged** (non-finite plant state).\n\n";
    }
  }
  write_estimation_section(m, r);
  write_bus_section(m, r);
  m << "\n## Network\n\nGraph: leader globally reachable: "
    << yes(r.graph.leader_globally_reachable)
    << "; followers strongly connected: " << yes(r.graph.followers_strongly_connected)
    << ", weakly connected: " << yes(r.graph.followers_weakly_connected)
    << ", balanced: " << yes(r.graph.followers_balanced) << ".\n\n"
    << "| link | weight | sent | loss rate | mean burst | delay min / mean / max (ms) | max "
       "equivalent delay (ms) | out of order |\n"
    << "| --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const auto& l : r.links) {
    m << "| " << l.from << " -> " << l.to << " | " << l.weight << " | " << l.stats.sent << " | "
      << fixed(100.0 * l.stats.loss_rate(), 2) << "% | " << fixed(l.stats.mean_burst(), 2) << " | "
      << fixed(1e3 * l.stats.delay_min_s, 2) << " / " << fixed(1e3 * l.stats.mean_delay_s(), 2)
      << " / " << fixed(1e3 * l.stats.delay_max_s, 2) << " | " << fixed(1e3 * l.max_age_s, 1)
      << " | " << l.stale << " |\n";
  }
  if (with_plots) {
    m << "\n## Plots\n\n![tracking](tracking.png)\n\n![errors](errors.png)\n\n"
      << "![torques](torques.png)\n\n![network](network.png)\n";
    if (sc.controller.estimator.enabled) {
      m << "\n![estimation](estimation.png)\n";
    }
    if (!sc.controller.energy.damping.empty()) {
      m << "\n![energy](energy.png)\n";
    }
  }
  m << "\nFiles: `timeseries.csv` (time series), `summary.json` (all figures above).\n";
  return m.str();
}

namespace {

using Columns = std::vector<std::string>;

// The columns of the table that end in suffix (and start with prefix).
Columns with_suffix(const Columns& cols, const std::string& suffix,
                    const std::string& prefix = "") {
  Columns out;
  for (const auto& c : cols) {
    if (c.size() > suffix.size() &&
        c.compare(c.size() - suffix.size(), suffix.size(), suffix) == 0 &&
        c.rfind(prefix, 0) == 0) {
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
      if (col.rfind(head, 0) == 0 && col.size() > head.size()) {
        c.push_back(col);
      }
    }
    out.push_back({a.name + " " + unit, c});
  }
  return out;
}

// §4.3: Fig. 4.17, 4.18(a) and 4.21 counterparts.
void write_estimation_plots(const Scenario& sc, const Columns& cols, const std::string& csv,
                            const std::filesystem::path& dir) {
  if (sc.controller.estimator.enabled) {
    std::vector<PlotPanel> est = per_arm(sc, cols, "R", "R [rad^2]");
    est.push_back({"velocity error [rad/s]", with_suffix(cols, "_qd_err")});
    const std::string a0 = sc.arms.front().name;
    est.push_back({a0 + " q1 [rad] (Fig. 4.17)", {a0 + "_qm1", a0 + "_q1", a0 + "_qhat1"}});
    plot_timeseries(csv, dir / "estimation.png",
                    sc.name + ": measurement-noise estimates (4.33), dashed: true (Fig. 4.18a)",
                    est);
  }
  if (!sc.controller.energy.damping.empty()) {
    std::vector<PlotPanel> en{{"energy index", with_suffix(cols, "_varpi")},
                              {"||E|| [J]", with_suffix(cols, "_E")}};
    if (sc.controller.selection.enabled) {
      for (const auto& a : sc.arms) {
        const auto c = with_suffix(cols, "_to_" + a.name + "_omega");
        if (!c.empty()) {
          en.push_back({"Omega into " + a.name, c});
        }
      }
    }
    plot_timeseries(csv, dir / "energy.png",
                    sc.name + ": energy indexes (4.35) and selection indexes (Fig. 4.21)", en);
  }
}

void write_plots(const Scenario& sc, const Columns& cols, const std::filesystem::path& dir) {
  std::vector<PlotPanel> tracking;
  for (const char* axis : {"x", "y", "z"}) {
    const auto c = with_suffix(cols, std::string("_") + axis);  // L_<axis> (leader) first
    tracking.push_back({std::string(axis) + " [m]", c});
  }
  const std::string csv = (dir / "timeseries.csv").string();
  plot_timeseries(csv, dir / "tracking.png", sc.name + ": end-effector positions (L: leader)",
                  tracking);
  plot_timeseries(csv, dir / "errors.png", sc.name + ": tracking error ||p_i - p_0||",
                  {{"error [m]", with_suffix(cols, "_e")}});
  plot_timeseries(csv, dir / "torques.png", sc.name + ": applied joint torques",
                  per_arm(sc, cols, "tau", "torque [N m]"));
  plot_timeseries(
      csv, dir / "network.png", sc.name + ": equivalent delay (3.34) and losses",
      {{"age [ms]", with_suffix(cols, "_age_ms")}, {"lost", with_suffix(cols, "_lost")}});
  write_estimation_plots(sc, cols, csv, dir);
}

}  // namespace

void write_run_outputs(const Scenario& sc, const RunResult& r, const CsvTable& timeseries,
                       const std::filesystem::path& dir, bool plots) {
  std::filesystem::create_directories(dir);
  timeseries.write(dir / "timeseries.csv");
  write_file_atomically(dir / "summary.json", summary_json(sc, r));
  if (plots && r.teleop) {
    write_teleop_plots(sc, dir);
  } else if (plots && r.smms) {
    write_smms_plots(sc, dir);
  } else if (plots) {
    write_plots(sc, timeseries.columns(), dir);
  }
  write_file_atomically(dir / "report.md", report_markdown(sc, r, plots));
}

void write_run_outputs(const Simulation& sim, const std::filesystem::path& dir, bool plots) {
  write_run_outputs(sim.scenario(), sim.result(), sim.timeseries(), dir, plots);
}

}  // namespace antsm::sil
