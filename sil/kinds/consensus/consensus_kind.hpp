// The consensus kind of run (chapters 4-5) in the kind table (sil/kinds/kind_table.cpp).
#pragma once

#include "sil/sim/run_kind.hpp"

namespace antsm::sil {

class ConsensusKind final : public RunKind {
 public:
  const char* name() const override { return ConsensusSpec::kKind; }
  std::string describe(const Scenario& sc) const override;
  std::unique_ptr<Run> build(const Scenario& sc, const BusTapFactory& taps) const override;
  void add_values(const RunResult& r, std::map<std::string, double>& v) const override;
  SummarySection summary_section(const RunResult& r) const override;
  std::string report(const Scenario& sc, const RunResult& r, bool with_plots) const override;
  void plots(const Scenario& sc, const std::vector<std::string>& columns,
             const std::filesystem::path& dir) const override;
};

}  // namespace antsm::sil
