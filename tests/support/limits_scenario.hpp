// A one-arm scenario as TOML text around a given [leader] table, and the loader's message for
// it: the fixture of the tests of the scenario limits (sil/scenarios/README.md, "Limits").
#pragma once

#include "sil/scenario/scenario.hpp"
#include "sil/scenario/toml_reader.hpp"

#include <cstddef>
#include <string>
#include <vector>

namespace antsm::test {

// term op term op ... (n terms).
inline std::string chain(const std::string& term, const std::string& op, std::size_t n) {
  std::string out = term;
  for (std::size_t i = 1; i < n; ++i) {
    out += op + term;
  }
  return out;
}

// A scenario whose leader is a task-space expression (or, with kind = "csv", a file).
inline std::string limits_scenario(const std::string& leader) {
  return "[scenario]\nname = \"limits\"\nduration_s = 1.0\n[leader]\n" + leader +
         "\n[network]\nadjacency = [[0]]\nleader_weights = [1]\n[controller]\n"
         "kind = \"consensus_pd\"\nkp = [60, 60, 60]\nkd = [2, 2, 2]\n[[arm]]\nmodel = \"omni\"\n"
         "q0 = [0.0, 0.5, -1.0]\n";
}

// The loader's message for text with the overrides, "" when it loads.
inline std::string load_error(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    (void)sil::load_scenario_text(text, sets, "limits.toml");
  } catch (const sil::ScenarioError& e) {
    return e.what();
  }
  return "";
}

}  // namespace antsm::test
