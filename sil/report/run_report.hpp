// Everything a run leaves in its output folder, which is complete or absent (run_folder.hpp:
// built under a temporary name, then put in place, replacing an earlier run's):
//   timeseries.csv  time series (time, joints, task-space positions, errors, torques,
//                   per-link equivalent delays and loss flags)
//   timeseries.schema.json  unit and meaning of every column (column_schema.hpp)
//   summary.json    scenario, run figures, per-agent metrics, per-link network figures
//   run.mat         the time series, units and summary for MATLAB / Octave (mat_file.hpp)
//   report.md       the page a person reads first: set-up, results, the thesis's numbers
//   *.png           the plots of the run's kind (matplotlib)
// What is on the page and in the plots is the run kind's (sil/sim/run_kind.hpp).
#pragma once

#include "sil/report/plotter.hpp"
#include "sil/sim/simulation.hpp"

#include <filesystem>
#include <map>
#include <string>

namespace antsm::sil {

// Flat view of the summary ("agents.F1.error.mean" -> value) used by reports, sweeps and
// the thesis reference columns.
std::map<std::string, double> summary_values(const Scenario& sc, const RunResult& r);

std::string summary_json(const Scenario& sc, const RunResult& r);
std::string report_markdown(const Scenario& sc, const RunResult& r, bool with_plots);

// Writes all outputs into dir (created, or an earlier run's replaced: run_folder.hpp). Plots
// only when plots is true; with a plotter (started before the run, plotter.hpp) the figures
// are drawn by it. Throws, leaving dir as it was, on any failure and on a signal
// (interrupt.hpp: Interrupted).
void write_run_outputs(const Scenario& sc, const RunResult& r, const CsvTable& timeseries,
                       const std::filesystem::path& dir, bool plots, Plotter* plotter = nullptr);
void write_run_outputs(const Simulation& sim, const std::filesystem::path& dir, bool plots,
                       Plotter* plotter = nullptr);

}  // namespace antsm::sil
