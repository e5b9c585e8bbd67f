// Runs one scenario of any kind through the engine (sil/sim/simulation.hpp) and writes its
// outputs (run_report.hpp: the folder is complete or left as it was). Throws Interrupted
// (interrupt.hpp) within about 50 ms of a signal, having written nothing.
#pragma once

#include "sil/scenario/scenario.hpp"
#include "sil/sim/simulation.hpp"

#include <filesystem>
#include <functional>

namespace antsm::sil {

// Throws Rejected (exit_codes.hpp) for a run too large to record (sil/sim/run_size.hpp),
// before it starts, and NonFiniteRun (sil/report/non_finite.hpp) for one whose recorded
// values or metrics became non-finite, after writing its outputs.
RunResult run_scenario(const Scenario& sc, const std::filesystem::path& out, bool plots,
                       const std::function<void(double)>& progress = {},
                       const BusTapFactory& taps = {});

}  // namespace antsm::sil
