#include "sil/sim/simulation.hpp"

#include "sil/sim/period_loop.hpp"

namespace antsm::sil {

Simulation::Simulation(Scenario scenario, const BusTapFactory& taps)
    : sc_(std::move(scenario)), kind_(&kind_of(sc_)), run_(kind_->build(sc_, taps)), table_({}, 0) {
  const auto rows = static_cast<std::size_t>(sc_.duration_s / sc_.record_period_s) + 2;
  table_ = CsvTable(run_->columns(), rows);
  row_.assign(table_.column_count(), 0.0);
}

Simulation::~Simulation() = default;

void Simulation::run(const std::function<void(double)>& progress) {
  run_periods(
      sc_, progress, result_,
      [this](const PeriodTick& p) {
        run_->control(p, p.record ? std::span<double>(row_) : std::span<double>());
        if (p.record) {
          table_.append(row_);
        }
      },
      [this](const PeriodTick& p) { run_->advance(p); });
  run_->finish(table_, result_);
  if (progress) {
    progress(1.0);
  }
}

}  // namespace antsm::sil
