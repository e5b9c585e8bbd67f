// The combined report of a scenario's [[case]] runs: one Markdown table per case group with
// the thesis's numbers beside ours (the layout of the thesis's tables), and cases.csv with
// every summary value of every case.
#pragma once

#include "sil/scenario/scenario.hpp"

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace antsm::sil {

struct CaseResult {
  bool ok = false;
  bool interrupted = false;  // not finished for a signal: the report says it is incomplete
  std::string error;
  std::map<std::string, double> metrics;  // summary_values() of the case's run
  std::filesystem::path dir;              // the case's output folder, relative to the report
};

std::string case_report_markdown(const Scenario& base, const std::vector<CaseResult>& results);
void write_case_report(const Scenario& base, const std::vector<CaseResult>& results,
                       const std::filesystem::path& dir);

// "Table 4.2: T = 0.05 s" -> "table-4-2-t-0-05-s", for folder names.
std::string slug(const std::string& text);

}  // namespace antsm::sil
