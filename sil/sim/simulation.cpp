#include "sil/sim/simulation.hpp"

#include "sil/sim/period_loop.hpp"
#include "sil/sim/run_size.hpp"

namespace antsm::sil {

namespace {

// The kind's Run, refused (RunTooLarge) before its window is reserved and again, with its
// columns, before the time series is.
std::unique_ptr<Run> build_checked(const Scenario& sc, const RunKind& kind,
                                   const BusTapFactory& taps) {
  const std::size_t window = kind.window_values(sc);
  check_run_size(sc, std::nullopt, window);
  std::unique_ptr<Run> run = kind.build(sc, taps);
  check_run_size(sc, run->columns().size(), window);
  return run;
}

}  // namespace

Simulation::Simulation(Scenario scenario, const BusTapFactory& taps)
    : sc_(std::move(scenario)),
      kind_(&kind_of(sc_)),
      run_(build_checked(sc_, *kind_, taps)),
      table_(run_->columns(), recorded_rows(sc_)) {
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
