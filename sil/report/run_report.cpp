#include "sil/report/run_report.hpp"

#include "sil/report/atomic_file.hpp"
#include "sil/report/plotter.hpp"

#include <toml++/toml.h>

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
    for (int k = 0; k < 3; ++k) {
      v[p + "max_abs_torque." + std::to_string(k + 1)] = a.max_abs_torque(k);
    }
  }
  v["agents.all.error.mean"] = r.pooled_error.mean;
  v["agents.all.error.median"] = r.pooled_error.median;
  v["agents.all.error.q1"] = r.pooled_error.q1;
  v["agents.all.error.q3"] = r.pooled_error.q3;
  v["agents.all.error.iqr"] = r.pooled_error.iqr;
  v["agents.all.error.max"] = r.pooled_error.max;
  v["agents.all.error.outliers"] = static_cast<double>(r.pooled_error.outliers);
  for (const auto& l : r.links) {
    const std::string p = "links." + l.from + "_to_" + l.to + ".";
    v[p + "loss_rate"] = l.stats.loss_rate();
    v[p + "mean_burst"] = l.stats.mean_burst();
    v[p + "mean_delay_s"] = l.stats.mean_delay_s();
    v[p + "max_age_s"] = l.max_age_s;
  }
  return v;
}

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
  root.insert("graph",
              toml::table{{"leader_globally_reachable", r.graph.leader_globally_reachable},
                          {"followers_strongly_connected", r.graph.followers_strongly_connected},
                          {"followers_weakly_connected", r.graph.followers_weakly_connected},
                          {"followers_balanced", r.graph.followers_balanced}});
  toml::table agents;
  for (const auto& a : r.agents) {
    toml::array tau;
    for (int k = 0; k < 3; ++k) {
      tau.push_back(a.max_abs_torque(k));
    }
    agents.insert(a.name,
                  toml::table{{"model", a.model},
                              {"error_m", box_table(a.error)},
                              {"orientation_error", box_table(a.orientation_error)},
                              {"lag_s", a.lag_s},
                              {"convergence_s", a.convergence_s},
                              {"final_error_m", a.final_error},
                              {"max_abs_torque_nm", tau},
                              {"saturated_fraction", a.saturated_fraction},
                              {"rejected_steps", static_cast<std::int64_t>(a.rejected_steps)},
                              {"diverged", a.diverged}});
  }
  root.insert("agents", agents);
  toml::table links;
  for (const auto& l : r.links) {
    links.insert(l.from + "_to_" + l.to,
                 toml::table{{"weight", l.weight},
                             {"sent", static_cast<std::int64_t>(l.stats.sent)},
                             {"lost", static_cast<std::int64_t>(l.stats.lost)},
                             {"overflowed", static_cast<std::int64_t>(l.stats.overflowed)},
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

std::string report_markdown(const Scenario& sc, const RunResult& r, bool with_plots) {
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
  if (!sc.references.empty()) {
    m << "## Against the thesis\n\n| quantity | thesis | ours | unit |\n| --- | --- | --- | --- "
         "|\n";
    const auto values = summary_values(sc, r);
    for (const auto& ref : sc.references) {
      const auto it = values.find(ref.metric);
      m << "| " << ref.label << " | " << sci(ref.value) << " | "
        << (it != values.end() ? sci(it->second) : "missing: " + ref.metric) << " | " << ref.unit
        << " |\n";
    }
    m << "\n";
  }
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
  }
  m << "\nFiles: `timeseries.csv` (time series), `summary.json` (all figures above).\n";
  return m.str();
}

void write_run_outputs(const Simulation& sim, const std::filesystem::path& dir, bool plots) {
  const Scenario& sc = sim.scenario();
  const RunResult& r = sim.result();
  std::filesystem::create_directories(dir);
  sim.timeseries().write(dir / "timeseries.csv");
  write_file_atomically(dir / "summary.json", summary_json(sc, r));
  if (plots) {
    const auto& cols = sim.timeseries().columns();
    const auto with_suffix = [&](const std::string& suffix, const std::string& prefix = "") {
      std::vector<std::string> out;
      for (const auto& c : cols) {
        if (c.size() > suffix.size() &&
            c.compare(c.size() - suffix.size(), suffix.size(), suffix) == 0 &&
            c.rfind(prefix, 0) == 0) {
          out.push_back(c);
        }
      }
      return out;
    };
    std::vector<PlotPanel> tracking;
    for (const char* axis : {"x", "y", "z"}) {
      const auto c = with_suffix(std::string("_") + axis);  // L_<axis> (leader) comes first
      tracking.push_back({std::string(axis) + " [m]", c});
    }
    const std::string csv = (dir / "timeseries.csv").string();
    plot_timeseries(csv, dir / "tracking.png", sc.name + ": end-effector positions (L: leader)",
                    tracking);
    plot_timeseries(csv, dir / "errors.png", sc.name + ": tracking error ||p_i - p_0||",
                    {{"error [m]", with_suffix("_e")}});
    std::vector<PlotPanel> torques;
    for (const auto& a : sc.arms) {
      std::vector<std::string> c;
      for (const auto& col : cols) {
        if (col.rfind(a.name + "_tau", 0) == 0) {
          c.push_back(col);
        }
      }
      torques.push_back({a.name + " torque [N m]", c});
    }
    plot_timeseries(csv, dir / "torques.png", sc.name + ": applied joint torques", torques);
    plot_timeseries(csv, dir / "network.png", sc.name + ": equivalent delay (3.34) and losses",
                    {{"age [ms]", with_suffix("_age_ms")}, {"lost", with_suffix("_lost")}});
  }
  write_file_atomically(dir / "report.md", report_markdown(sc, r, plots));
}

}  // namespace antsm::sil
