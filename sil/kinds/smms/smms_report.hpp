// The chapter-7 sections of a run's report page (smms_report.cpp).
#pragma once

#include "sil/scenario/scenario.hpp"
#include "sil/sim/run_result.hpp"

#include <array>
#include <ostream>

namespace antsm::sil {

// The components of a wrench h = [f; t], as the summary keys and the report tables name them.
inline constexpr std::array<const char*, 6> kWrenchComponents{"fx", "fy", "fz", "tx", "ty", "tz"};

void write_smms_sections(std::ostream& m, const Scenario& sc, const RunResult& r);

}  // namespace antsm::sil
