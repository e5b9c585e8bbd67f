// Host side of the step-timing campaign (step_campaign.hpp), the same inputs as the
// Cortex-M7 timing image:
//   antsm_step_counts time           host wall time per step: steady_clock around each
//                                    period, the mean over the campaign, the lowest of
//                                    kRepeats campaigns (a shared machine only adds time)
//   antsm_step_counts count <step>   runs one step's campaign; the measured periods go
//                                    through antsm_counted_step(), which callgrind counts
//                                    with --toggle-collect (toolchain/checks/host_callgrind.py)
#include "tests/target/step_campaign.hpp"

#include <chrono>
#include <cstdio>
#include <cstring>
#include <memory>

namespace {

using antsm::campaign::Inputs;
using antsm::campaign::Laws;
using antsm::campaign::Step;

volatile double sink = 0.0;
constexpr int kRepeats = 5;

}  // namespace

// Not inlined and not static: callgrind's --toggle-collect finds it by name.
__attribute__((noinline)) double antsm_counted_step(Laws& laws, Step step, const Inputs& in) {
  return antsm::campaign::run_step(laws, step, in);
}

namespace {

template <typename Measure>
void campaign(Step step, Measure&& measure) {
  auto laws = std::make_unique<Laws>();  // a fresh law per step, as on the target
  antsm::campaign::Random rng(antsm::campaign::kSeed);
  long period = 0;
  const int warm_up = step == Step::kUkf ? 10 : antsm::campaign::kWarmUp;
  for (int k = 0; k < warm_up; ++k) {
    sink = sink + antsm::campaign::run_step(*laws, step, antsm::campaign::draw(rng, period++));
  }
  for (int k = 0; k < antsm::campaign::kMeasured; ++k) {
    const Inputs in = antsm::campaign::draw(rng, period++);
    measure(*laws, in);
  }
}

int usage() {
  std::fprintf(stderr, "usage: antsm_step_counts time | count <step>\n  steps:");
  for (const Step s : antsm::campaign::kSteps) {
    std::fprintf(stderr, " %s", antsm::campaign::name_of(s));
  }
  std::fprintf(stderr, "\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 2 && std::strcmp(argv[1], "time") == 0) {
    for (const Step s : antsm::campaign::kSteps) {
      double best_ns = 0.0;
      for (int r = 0; r < kRepeats; ++r) {
        std::chrono::nanoseconds total{0};
        campaign(s, [&](Laws& laws, const Inputs& in) {
          const auto t0 = std::chrono::steady_clock::now();
          sink = sink + antsm::campaign::run_step(laws, s, in);
          total += std::chrono::steady_clock::now() - t0;
        });
        const double mean = static_cast<double>(total.count()) / antsm::campaign::kMeasured;
        best_ns = r == 0 || mean < best_ns ? mean : best_ns;
      }
      std::printf("step %s host_ns %.0f periods %d\n", antsm::campaign::name_of(s), best_ns,
                  antsm::campaign::kMeasured);
    }
    return 0;
  }
  if (argc == 3 && std::strcmp(argv[1], "count") == 0) {
    for (const Step s : antsm::campaign::kSteps) {
      if (std::strcmp(argv[2], antsm::campaign::name_of(s)) == 0) {
        campaign(s, [&](Laws& laws, const Inputs& in) {
          sink = sink + antsm_counted_step(laws, s, in);
        });
        std::printf("step %s periods %d\n", argv[2], antsm::campaign::kMeasured);
        return 0;
      }
    }
  }
  return usage();
}
