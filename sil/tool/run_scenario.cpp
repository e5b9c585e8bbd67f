#include "sil/tool/run_scenario.hpp"

#include "sil/report/run_report.hpp"
#include "sil/sim/smms_simulation.hpp"
#include "sil/sim/teleop_simulation.hpp"

namespace antsm::sil {

RunResult run_scenario(const Scenario& sc, const std::filesystem::path& out, bool plots,
                       const std::function<void(double)>& progress, const BusTapFactory& taps) {
  if (sc.teleop) {
    TeleopSimulation sim(sc);
    sim.run(progress);
    write_run_outputs(sim.scenario(), sim.result(), sim.timeseries(), out, plots);
    return sim.result();
  }
  if (sc.smms) {
    SmmsSimulation sim(sc);
    sim.run(progress);
    write_run_outputs(sim.scenario(), sim.result(), sim.timeseries(), out, plots);
    return sim.result();
  }
  Simulation sim(sc, taps);
  sim.run(progress);
  write_run_outputs(sim, out, plots);
  return sim.result();
}

}  // namespace antsm::sil
