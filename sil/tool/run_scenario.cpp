#include "sil/tool/run_scenario.hpp"

#include "sil/common/interrupt.hpp"
#include "sil/report/non_finite.hpp"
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
  // The engine calls progress about 20 times a second: there a signal ends the run (the
  // exception unwinds the engine; nothing is written).
  sim->run([&progress](double fraction) {
    throw_if_interrupted();
    if (progress) {
      progress(fraction);
    }
  });
  const std::optional<std::string> non_finite =
      non_finite_finding(sim->scenario(), sim->result(), sim->timeseries());
  // Written either way: a run that went non-finite is diagnosed from its time series.
  write_run_outputs(*sim, out, plots, plotter ? &*plotter : nullptr);
  if (non_finite) {
    throw NonFiniteRun(sc.name + ": " + *non_finite + "; the run failed (its outputs are in " +
                       out.string() + " for diagnosis)");
  }
  return sim->result();
}

}  // namespace antsm::sil
