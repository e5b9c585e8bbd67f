#include "sil/tool/run_scenario.hpp"

#include "sil/common/interrupt.hpp"
#include "sil/report/run_report.hpp"

#include <optional>

namespace antsm::sil {

RunResult run_scenario(const Scenario& sc, const std::filesystem::path& out, bool plots,
                       const std::function<void(double)>& progress, const BusTapFactory& taps) {
  // The plotter loads while the run computes (on the second core where there is one).
  std::optional<Plotter> plotter;
  if (plots) {
    plotter.emplace();
  }
  Simulation sim(sc, taps);
  // The engine calls progress about 20 times a second: there a signal ends the run (the
  // exception unwinds the engine; nothing is written).
  sim.run([&progress](double fraction) {
    throw_if_interrupted();
    if (progress) {
      progress(fraction);
    }
  });
  write_run_outputs(sim, out, plots, plotter ? &*plotter : nullptr);
  return sim.result();
}

}  // namespace antsm::sil
