// The chapter-7 parts of a run's outputs (run_report.hpp calls these when RunResult::smms is
// set): the summary keys "smms.*" (their summary.json table is built from them), the report
// page with the wrench allocation of Figs. 7.11-7.13, the internal wrench of Figs. 7.7-7.8,
// the tracking of Figs. 7.5-7.6 and 7.9-7.10 and the wrench prediction of Fig. 7.4, and the
// plots of those figures.
#pragma once

#include "sil/scenario/scenario.hpp"
#include "sil/sim/simulation.hpp"

#include <filesystem>
#include <map>
#include <string>

namespace antsm::sil {

void add_smms_values(std::map<std::string, double>& v, const SmmsResult& s);
std::string smms_report_markdown(const Scenario& sc, const RunResult& r, bool with_plots);
// Reads dir/timeseries.csv (the columns of smms_simulation.hpp) and writes the PNGs there.
void write_smms_plots(const Scenario& sc, const std::filesystem::path& dir);

}  // namespace antsm::sil
