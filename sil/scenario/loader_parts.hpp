// The parts of the scenario reader that live in their own files (scenario_loader.cpp reads
// the rest): the controller table, and the cases of a scenario.
#pragma once

#include "sil/scenario/scenario.hpp"
#include "sil/scenario/toml_reader.hpp"

#include <vector>

namespace antsm::sil::detail {

inline constexpr Range kAnyReal{-1e9, 1e9};

ControllerSpec read_controller(TableReader r);
std::vector<ThesisReference> read_references(std::vector<TableReader> tables);
std::vector<CaseSpec> read_cases(std::vector<TableReader> tables);
std::vector<CaseSpec> expand_case_grid(TableReader g);

}  // namespace antsm::sil::detail
