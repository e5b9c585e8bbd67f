// The chapter-6 parts of a run's outputs (run_report.hpp calls these when RunResult::teleop is
// set): the summary keys "teleop.*", their summary.json table, the report page with the
// Table 6.2 row and the force prediction of Fig. 6.7, and the plots.
#pragma once

#include "sil/scenario/scenario.hpp"
#include "sil/sim/simulation.hpp"

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace antsm::sil {

void add_teleop_values(std::map<std::string, double>& v, const TeleopResult& t);
std::string teleop_report_markdown(const Scenario& sc, const RunResult& r, bool with_plots);
void write_teleop_plots(const Scenario& sc, const std::filesystem::path& dir);

}  // namespace antsm::sil
