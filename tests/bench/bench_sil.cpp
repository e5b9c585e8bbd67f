// SIL speed: simulated seconds per wall second of Omni follower groups under task-space
// consensus PD, over the number of arms, the physics rate and the plant features. Each
// benchmark iteration runs a 2 s scenario end to end (network, control, plant, recording);
// the counter sim_s_per_s is the real-time factor. Command: `make bench`.
#include "sil/scenario/scenario.hpp"
#include "sil/sim/simulation.hpp"

#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace {

// plant: 0 rigid body only, 1 + joint friction (3.27), 2 + friction and LuGre stiction.
std::string scenario_text(int arms, int physics_hz, int plant) {
  std::ostringstream s;
  s << "[scenario]\nname = \"bench\"\nduration_s = 2.0\nphysics_step_s = " << 1.0 / physics_hz
    << "\n[output]\nrecord_period_s = 0.002\n[leader]\nkind = \"joint\"\narm = \"omni\"\n"
    << "q = [\"0.3*sin(t)\", \"0.8 + 0.25*sin(0.6*t)\", \"-1.3 + 0.3*cos(0.6*t)\"]\n"
    << "[network]\nleader_weights = [";
  for (int i = 0; i < arms; ++i) {
    s << (i ? ", " : "") << (i == 0 ? 1 : 0);
  }
  s << "]\nadjacency = [";
  for (int i = 0; i < arms; ++i) {
    s << (i ? ", " : "") << "[";
    for (int j = 0; j < arms; ++j) {
      s << (j ? ", " : "") << (j == i - 1 ? 1 : 0);  // a chain F1 -> F2 -> ...
    }
    s << "]";
  }
  s << "]\ndelay = { kind = \"uniform\", mean_s = 0.03, jitter_s = 0.005 }\n"
    << "loss = { model = \"bernoulli\", rate = 0.05 }\n"
    << "[controller]\nkind = \"consensus_pd\"\nkp = [60, 60, 60]\nkd = [2, 2, 2]\n";
  for (int i = 0; i < arms; ++i) {
    s << "[[arm]]\nmodel = \"omni\"\nq0 = [0.0, 0.5, -1.0]\n";
    if (plant >= 1) {
      s << "friction = { mapping = \"joint\", gamma = [0.005, 50, 5, 0.01, 50, 0.002] }\n";
    }
    if (plant >= 2) {
      s << "stiction = {}\n";
    }
  }
  return s.str();
}

void BM_SilOmniGroup(benchmark::State& state) {
  const int arms = static_cast<int>(state.range(0));
  const int hz = static_cast<int>(state.range(1));
  const int plant = static_cast<int>(state.range(2));
  const auto path = std::filesystem::temp_directory_path() /
                    ("antsm_bench_" + std::to_string(arms) + "_" + std::to_string(hz) + "_" +
                     std::to_string(plant) + ".toml");
  std::ofstream(path) << scenario_text(arms, hz, plant);
  const antsm::sil::Scenario sc = antsm::sil::load_scenario(path.string());
  std::filesystem::remove(path);
  double simulated = 0.0;
  for (auto _ : state) {
    antsm::sil::Simulation sim(sc);
    sim.run();
    simulated += sc.duration_s;
    benchmark::DoNotOptimize(sim.result().agents.front().error.mean);
  }
  state.counters["sim_s_per_s"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}

// {arms, physics Hz, plant features}
BENCHMARK(BM_SilOmniGroup)
    ->ArgNames({"arms", "physics_hz", "plant"})
    ->Args({4, 10000, 0})
    ->Args({4, 10000, 1})
    ->Args({4, 10000, 2})
    ->Args({1, 10000, 2})
    ->Args({2, 10000, 2})
    ->Args({8, 10000, 2})
    ->Args({4, 1000, 2})
    ->Args({4, 2000, 2})
    ->Args({4, 5000, 2})
    ->Args({4, 20000, 2})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
