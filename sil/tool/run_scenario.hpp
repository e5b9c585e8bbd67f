// Runs one scenario with the simulation its kind needs (Simulation for the consensus runs of
// chapters 4-5, TeleopSimulation for a [teleop] run of chapter 6) and writes its outputs.
#pragma once

#include "sil/scenario/scenario.hpp"
#include "sil/sim/simulation.hpp"

#include <filesystem>
#include <functional>

namespace antsm::sil {

RunResult run_scenario(const Scenario& sc, const std::filesystem::path& out, bool plots,
                       const std::function<void(double)>& progress = {},
                       const BusTapFactory& taps = {});

}  // namespace antsm::sil
