// The chapter-7 sections of a run's report page (smms_report.cpp).
#pragma once

#include "sil/scenario/scenario.hpp"
#include "sil/sim/run_result.hpp"

#include <ostream>

namespace antsm::sil {

void write_smms_sections(std::ostream& m, const Scenario& sc, const RunResult& r);

}  // namespace antsm::sil
