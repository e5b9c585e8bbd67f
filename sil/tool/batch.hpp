// Runs a list of independent SIL runs of one scenario file (each with its own overrides and
// output folder) on a pool of threads, and collects each run's flat summary. Shared by
// `antsm sweep` and the [[case]] runs of `antsm run`.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace antsm::sil {

struct BatchJob {
  std::vector<std::string> sets;  // overrides on top of the file
  std::filesystem::path out;      // this run's output folder
};

struct BatchOutcome {
  bool ok = false;
  bool interrupted = false;  // not run, or abandoned, for a signal (interrupt.hpp); no folder
  std::string error;
  std::map<std::string, double> metrics;  // summary_values() of the run
};

// Runs every job; a failing job records its error and does not stop the others. On a signal
// (interrupt.hpp) the runs in flight are abandoned (their folders never appear), no other run
// starts, and every run not finished is marked interrupted; the finished ones stay.
std::vector<BatchOutcome> run_batch(const std::string& scenario, const std::vector<BatchJob>& jobs,
                                    int threads, bool plots, bool progress,
                                    const std::string& label);

}  // namespace antsm::sil
