#include "sil/tool/run_scenario.hpp"

#include "sil/report/run_report.hpp"

namespace antsm::sil {

RunResult run_scenario(const Scenario& sc, const std::filesystem::path& out, bool plots,
                       const std::function<void(double)>& progress, const BusTapFactory& taps) {
  Simulation sim(sc, taps);
  sim.run(progress);
  write_run_outputs(sim, out, plots);
  return sim.result();
}

}  // namespace antsm::sil
