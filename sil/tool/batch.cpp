#include "sil/tool/batch.hpp"

#include "sil/common/interrupt.hpp"
#include "sil/report/run_report.hpp"
#include "sil/scenario/scenario.hpp"
#include "sil/sim/simulation.hpp"
#include "sil/tool/progress.hpp"
#include "sil/tool/run_scenario.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <thread>

namespace antsm::sil {

std::vector<BatchOutcome> run_batch(const std::string& scenario, const std::vector<BatchJob>& jobs,
                                    int threads, bool plots, bool progress,
                                    const std::string& label) {
  std::vector<BatchOutcome> outcomes(jobs.size());
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> done{0};
  Progress bar(label, progress);
  const auto worker = [&] {
    for (std::size_t k = next++; k < jobs.size(); k = next++) {
      BatchOutcome& out = outcomes[k];
      try {
        throw_if_interrupted();
        const Scenario sc = load_scenario(scenario, jobs[k].sets);
        const RunResult r = run_scenario(sc, jobs[k].out, plots && sc.plots);
        out.metrics = summary_values(sc, r);
        out.ok = true;
      } catch (const Interrupted& e) {
        out.interrupted = true;
        out.error = e.what();
      } catch (const std::exception& e) {
        out.error = e.what();
      }
      const std::size_t d = ++done;
      bar.update(static_cast<double>(d) / static_cast<double>(jobs.size()),
                 std::to_string(d) + "/" + std::to_string(jobs.size()) + " runs");
    }
  };
  const int n = std::max(1, std::min<int>(threads, static_cast<int>(jobs.size())));
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j) {
    pool.emplace_back(worker);
  }
  for (auto& t : pool) {
    t.join();
  }
  return outcomes;
}

}  // namespace antsm::sil
