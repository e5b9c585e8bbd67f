#include "sil/report/run_report.hpp"

#include "sil/common/interrupt.hpp"
#include "sil/report/atomic_file.hpp"
#include "sil/report/column_schema.hpp"
#include "sil/report/mat_file.hpp"
#include "sil/report/plotter.hpp"
#include "sil/report/report_format.hpp"
#include "sil/report/run_folder.hpp"
#include "sil/sim/run_kind.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace antsm::sil {

namespace {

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

// The per-link figures.
void add_link_values(std::map<std::string, double>& v, const RunResult& r) {
  for (const auto& l : r.links) {
    const std::string p = "links." + l.from + "_to_" + l.to + ".";
    v[p + "loss_rate"] = l.stats.loss_rate();
    v[p + "mean_burst"] = l.stats.mean_burst();
    v[p + "mean_delay_s"] = l.stats.mean_delay_s();
    v[p + "max_age_s"] = l.max_age_s;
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
  add_link_values(v, r);
  kind_of(sc).add_values(r, v);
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

}  // namespace

namespace run_report_links {
namespace {

// Every rejection reason of the link's inbox with its count, zeros left out.
toml::table rejected_by_table(const LinkResult& l) {
  toml::table t;
  for (std::size_t k = 1; k < l.rejected_by.size(); ++k) {
    if (l.rejected_by[k] > 0) {
      t.insert(protocol::packet_error_name(static_cast<protocol::PacketError>(k)),
               static_cast<std::int64_t>(l.rejected_by[k]));
    }
  }
  return t;
}

// [{silent_s, heard_s}]: heard_s absent when the sender was not heard again.
toml::array silences_array(const LinkResult& l) {
  toml::array a;
  for (const SilenceSpan& s : l.silences) {
    toml::table t{{"silent_s", s.silent_s}};
    if (s.heard_s >= 0.0) {
      t.insert("heard_s", s.heard_s);
    }
    a.push_back(t);
  }
  return a;
}

}  // namespace
}  // namespace run_report_links

using run_report_links::rejected_by_table;
using run_report_links::silences_array;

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
  const SummarySection kind = kind_of(sc).summary_section(r);
  toml::table section;
  for (const auto& [k, text] : kind.text) {
    section.insert(k, text);
  }
  for (const auto& [k, flag] : kind.flags) {
    section.insert(k, flag);
  }
  for (const auto& [k, value] : kind.values) {
    section.insert(k, value);
  }
  root.insert("kind", kind_of(sc).name());
  root.insert(kind.name, section);
  toml::table agents;
  for (const auto& a : r.agents) {
    agents.insert(a.name, agent_table(a));
  }
  root.insert("agents", agents);
  toml::table links;
  for (const auto& l : r.links) {
    toml::table link{{"weight", l.weight},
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
                     {"max_equivalent_delay_s", l.max_age_s}};
    link.insert("rejected_by", rejected_by_table(l));
    link.insert("silence_reaction", l.silence_drop ? "drop" : "hold");
    link.insert("silences", silences_array(l));
    links.insert(l.from + "_to_" + l.to, link);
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
  return kind_of(sc).report(sc, r, with_plots);
}

void write_run_outputs(const Scenario& sc, const RunResult& r, const CsvTable& timeseries,
                       const std::filesystem::path& dir, bool plots, Plotter* plotter) {
  // The schema first: a column without units fails before any file is written.
  const std::vector<ColumnSchema> schema = column_schema(schema_context(sc), timeseries.columns());
  StagedFolder folder(dir);  // dir itself changes only at commit()
  const std::filesystem::path& d = folder.path();
  timeseries.write(d / "timeseries.csv");
  write_file_atomically(d / "timeseries.schema.json", schema_json(sc, schema));
  write_file_atomically(d / "summary.json", summary_json(sc, r));
  write_run_mat(d / "run.mat", sc, r, timeseries, schema);
  if (plots) {
    const auto figures = kind_of(sc).plots(sc, timeseries.columns());
    try {
      if (plotter != nullptr) {
        plotter->draw(d / "timeseries.csv", d, figures, sc.metrics_from_s, sc.metrics_to_s);
      } else {
        draw_figures(d / "timeseries.csv", d, figures, sc.metrics_from_s, sc.metrics_to_s);
      }
    } catch (const Interrupted&) {
      throw;
    } catch (const std::exception& e) {
      throw std::runtime_error("the run's plots for " + dir.string() +
                               " (left as it was): " + e.what());
    }
  }
  write_file_atomically(d / "report.md", report_markdown(sc, r, plots));
  throw_if_interrupted();  // a run still in flight at a signal is abandoned, even this late
  folder.commit();
}

void write_run_outputs(const Simulation& sim, const std::filesystem::path& dir, bool plots,
                       Plotter* plotter) {
  write_run_outputs(sim.scenario(), sim.result(), sim.timeseries(), dir, plots, plotter);
}

}  // namespace antsm::sil
