// Runs the matplotlib plotter (Debian python3-matplotlib) on a time-series CSV. The
// interpreter is /usr/bin/python3 unless ANTSM_PYTHON names another one.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace antsm::sil {

struct PlotPanel {
  std::string label;
  std::vector<std::string> columns;
};

// Writes png from csv; throws std::runtime_error with the plotter's exit status on failure.
void plot_timeseries(const std::filesystem::path& csv, const std::filesystem::path& png,
                     const std::string& title, const std::vector<PlotPanel>& panels);

}  // namespace antsm::sil
