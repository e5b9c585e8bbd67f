#include "sil/tool/run_scenario.hpp"

#include "sil/report/run_report.hpp"
#include "sil/sim/run_size.hpp"
#include "sil/tool/exit_codes.hpp"

#include <optional>

namespace antsm::sil {

RunResult run_scenario(const Scenario& sc, const std::filesystem::path& out, bool plots,
                       const std::function<void(double)>& progress, const BusTapFactory& taps) {
  // The plotter loads while the run computes (on the second core where there is one).
  std::optional<Plotter> plotter;
  if (plots) {
    plotter.emplace();
  }
  std::optional<Simulation> sim;
  try {
    sim.emplace(sc, taps);
  } catch (const RunTooLarge& e) {
    throw Rejected(e.what());  // the scenario's values, refused before anything ran
  }
  sim->run(progress);
  write_run_outputs(*sim, out, plots, plotter ? &*plotter : nullptr);
  return sim->result();
}

}  // namespace antsm::sil
