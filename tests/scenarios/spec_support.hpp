// Helpers for the scenario specs: load a bundled scenario (with overrides), run it, and keep
// the outputs under the build tree for inspection when a spec fails.
#pragma once

#include "sil/report/case_report.hpp"
#include "sil/report/run_report.hpp"
#include "sil/scenario/scenario.hpp"
#include "sil/sim/simulation.hpp"
#include "tests/support/source_dir.hpp"

#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace antsm::spec {

inline std::string bundled(const std::string& name) {
  return (antsm::sil::source_dir() / "sil" / "scenarios" / (name + ".toml")).string();
}

// Runs the scenario and writes its outputs (without plots) to spec-out/<name>.
inline std::unique_ptr<sil::Simulation> run(const std::string& name,
                                            const std::vector<std::string>& sets = {}) {
  auto sim = std::make_unique<sil::Simulation>(sil::load_scenario(bundled(name), sets));
  sim->run();
  sil::write_run_outputs(*sim, std::filesystem::path("spec-out") / name, false);
  return sim;
}

// Runs the [[case]] named case_name of a bundled scenario.
inline std::unique_ptr<sil::Simulation> run_case(const std::string& name,
                                                 const std::string& case_name,
                                                 std::vector<std::string> sets = {}) {
  const sil::Scenario base = sil::load_scenario(bundled(name));
  for (const auto& c : base.cases) {
    if (c.name == case_name) {
      sets.insert(sets.begin(), c.sets.begin(), c.sets.end());
      auto sim = std::make_unique<sil::Simulation>(sil::load_scenario(bundled(name), sets));
      sim->run();
      sil::write_run_outputs(*sim, std::filesystem::path("spec-out") / name / sil::slug(case_name),
                             false);
      return sim;
    }
  }
  throw std::out_of_range(name + " has no case " + case_name);
}

inline const sil::AgentResult& agent(const sil::Simulation& s, const std::string& name) {
  for (const auto& a : s.result().agents) {
    if (a.name == name) {
      return a;
    }
  }
  throw std::out_of_range("no agent " + name);
}

}  // namespace antsm::spec
