// SIL speed: simulated seconds per wall second of Omni follower groups under task-space
// consensus PD, over the number of arms, the physics rate and the plant features. Each
// benchmark iteration runs a 2 s scenario end to end (network, control, plant, recording);
// the counter sim_s_per_s is the real-time factor (wiring 0: through the CAN nodes, 1: direct
// calls of the law). BM_LoopbackArmBus: one arm's CAN period (SYNC, three feedback PDOs, the
// command PDO through the loopback bus and the nodes) without the plant, as frames per
// second. BM_SilThesisCase: a chapter-6 and a chapter-7 case end to end, through the nodes and
// direct. Command: `make bench`.
#include "sil/scenario/scenario.hpp"
#include "sil/sim/node_bus.hpp"
#include "sil/sim/simulation.hpp"
#include "tests/support/source_dir.hpp"

#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

// plant: 0 rigid body only, 1 + joint friction (3.27), 2 + friction and LuGre stiction.
std::string scenario_text(int arms, int physics_hz, int plant, int wiring) {
  std::ostringstream s;
  s << "[scenario]\nname = \"bench\"\nduration_s = 2.0\nwiring = \""
    << (wiring == 0 ? "nodes" : "direct") << "\"\nphysics_step_s = " << 1.0 / physics_hz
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
  const int wiring = static_cast<int>(state.range(3));
  const auto path = std::filesystem::temp_directory_path() /
                    ("antsm_bench_" + std::to_string(arms) + "_" + std::to_string(hz) + "_" +
                     std::to_string(plant) + "_" + std::to_string(wiring) + ".toml");
  std::ofstream(path) << scenario_text(arms, hz, plant, wiring);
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

// {arms, physics Hz, plant features, wiring}
BENCHMARK(BM_SilOmniGroup)
    ->ArgNames({"arms", "physics_hz", "plant", "wiring"})
    ->Args({4, 10000, 0, 0})
    ->Args({4, 10000, 0, 1})
    ->Args({4, 10000, 1, 0})
    ->Args({4, 10000, 2, 0})
    ->Args({4, 10000, 2, 1})
    ->Args({1, 10000, 2, 0})
    ->Args({2, 10000, 2, 0})
    ->Args({8, 10000, 2, 0})
    ->Args({4, 1000, 2, 0})
    ->Args({4, 2000, 2, 0})
    ->Args({4, 5000, 2, 0})
    ->Args({4, 20000, 2, 0})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

// The bundled chapter-6 and chapter-7 scenarios, one case each, 10 s of it (window from 5 s):
// scenario 0 ch6-bilateral "antsm, time-varying reference" (master and slave), 1 ch7-smms
// "Case 1" (master, leader, follower); wiring 0 through the CAN nodes, 1 direct.
void BM_SilThesisCase(benchmark::State& state) {
  const bool teleop = state.range(0) == 0;
  const std::string file = (antsm::sil::source_dir() / "sil" / "scenarios").string() + "/" +
                           (teleop ? "ch6-bilateral.toml" : "ch7-smms.toml");
  const char* const case_name =
      teleop ? "antsm, time-varying reference" : "Case 1: zeta = lambda = 0.5";
  std::vector<std::string> sets{
      "scenario.duration_s=10", "output.metrics_from_s=5",
      state.range(1) == 0 ? "scenario.wiring=\"nodes\"" : "scenario.wiring=\"direct\""};
  for (const auto& c : antsm::sil::load_scenario(file).cases) {
    if (c.name == case_name) {
      sets.insert(sets.begin(), c.sets.begin(), c.sets.end());
    }
  }
  const antsm::sil::Scenario sc = antsm::sil::load_scenario(file, sets);
  double simulated = 0.0;
  for (auto _ : state) {
    antsm::sil::Simulation sim(sc);
    sim.run();
    simulated += sc.duration_s;
    benchmark::DoNotOptimize(sim.result().agents.front().error.mean);
  }
  state.counters["sim_s_per_s"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SilThesisCase)
    ->ArgNames({"scenario", "wiring"})
    ->Args({0, 0})
    ->Args({0, 1})
    ->Args({1, 0})
    ->Args({1, 1})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

void BM_LoopbackArmBus(benchmark::State& state) {
  antsm::sil::NodeBusConfig<3> c;
  c.rated_torque_nm = {0.30, 0.29, 0.20};
  antsm::sil::NodeBus<3> bus(c);
  antsm::Vec3 q(0.0, 0.5, -1.0);
  bus.boot(q, nullptr);
  const auto law = [](const antsm::node::JointSample<3>& in) { return antsm::Vec3(-0.1 * in.qd); };
  antsm::TimeNs now = 0;
  for (auto _ : state) {
    const auto p = bus.period(now, law);
    benchmark::DoNotOptimize(p.after);
    now += c.period;
    q(0) += 1e-5;
    bus.sample(now, q, nullptr);
  }
  const auto s = bus.stats();
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(s.frames), benchmark::Counter::kIsRate);
  state.counters["stale"] = static_cast<double>(s.stale_steps);
}
BENCHMARK(BM_LoopbackArmBus)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
