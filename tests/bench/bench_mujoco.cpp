// Our plant's RK4 step against MuJoCo's mj_step (RK4, same step of 1e-4 s) on the same arm
// (issue 19 item 2), in one run: first the zero-torque release of both for 2 s, whose
// agreement must hold (exit status 1 otherwise), then the timing of one physics step of each
// over a free fall, then the ratio per arm. The models are sil/plant/mjcf/; the agreement is
// also a component test (tests/component/test_mujoco_plant.cpp).
//
// Our rigid plant is the like-for-like one (no friction, stiction or hard stops, as the MJCF
// models); our full Omni plant (the thesis's task-space friction (3.27) with its coefficients,
// and LuGre stiction at the Table 3.4 breakaway torques) is timed beside it for reference.
#include "tests/support/mujoco_arm.hpp"

#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdio>
#include <map>
#include <string>
#include <vector>

namespace {

using antsm::model::PhantomOmni;
using antsm::model::TwoLinkPlanar;
namespace test = antsm::test;

using test::release_pose;

template <typename A>
void BM_OursRk4Step(benchmark::State& state) {
  const auto config = test::rigid_plant_config<A>(release_pose<A>(), 1e-4);
  antsm::sil::ArmPlant<A> plant(config);
  const typename A::JointVector zero = A::JointVector::Zero();
  for (auto _ : state) {
    plant.advance(zero, 1e-4);
    benchmark::DoNotOptimize(plant.q());
  }
}
BENCHMARK(BM_OursRk4Step<PhantomOmni>)->Name("ours_rigid/omni");
BENCHMARK(BM_OursRk4Step<TwoLinkPlanar>)->Name("ours_rigid/two_link");

void BM_OursFullOmniStep(benchmark::State& state) {
  auto config = test::rigid_plant_config<PhantomOmni>(release_pose<PhantomOmni>(), 1e-4);
  config.friction_mapping = antsm::sil::FrictionMapping::kThesis;
  config.friction = antsm::model::kThesisFriction;
  const auto limits = PhantomOmni::limits();
  for (int k = 0; k < 3; ++k) {
    config.stiction[static_cast<std::size_t>(k)].tau_static = limits.static_friction(k);
  }
  antsm::sil::ArmPlant<PhantomOmni> plant(config);
  const antsm::Vec3 zero = antsm::Vec3::Zero();
  for (auto _ : state) {
    plant.advance(zero, 1e-4);
    benchmark::DoNotOptimize(plant.q());
  }
}
BENCHMARK(BM_OursFullOmniStep)->Name("ours_full/omni");

template <typename A>
void BM_MujocoRk4Step(benchmark::State& state) {
  test::MujocoArm<A::kDof> mj(test::mjcf_path(test::mjcf_file<A>()));
  mj.set_state(release_pose<A>(), A::JointVector::Zero());
  mj.set_torque(A::JointVector::Zero());
  for (auto _ : state) {
    mj.step();
    benchmark::DoNotOptimize(mj.q());
  }
}
BENCHMARK(BM_MujocoRk4Step<PhantomOmni>)->Name("mujoco_rk4/omni");
BENCHMARK(BM_MujocoRk4Step<TwoLinkPlanar>)->Name("mujoco_rk4/two_link");

// The console output plus, at the end, MuJoCo's time per step over ours for each arm.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  // Colour on a terminal only (a reporter of one's own does not see --benchmark_color).
  RatioReporter() : ConsoleReporter(::isatty(STDOUT_FILENO) != 0 ? OO_ColorTabular : OO_Tabular) {}
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const auto& r : runs) {
      if (r.run_type == Run::RT_Iteration && r.iterations > 0) {
        ns_[r.benchmark_name()] = r.GetAdjustedRealTime();
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    for (const char* arm : {"omni", "two_link"}) {
      const auto ours = ns_.find(std::string("ours_rigid/") + arm);
      const auto mj = ns_.find(std::string("mujoco_rk4/") + arm);
      if (ours != ns_.end() && mj != ns_.end() && ours->second > 0.0) {
        std::printf("%-9s MuJoCo mj_step / our RK4 step: %.1fx (%.1f ns / %.1f ns)\n", arm,
                    mj->second / ours->second, mj->second, ours->second);
      }
    }
  }

 private:
  std::map<std::string, double> ns_;
};

template <typename A>
bool check_release(const char* arm) {
  const test::ReleaseAgreement r = test::zero_torque_release<A>(release_pose<A>(), 2.0);
  const bool ok = r.max_angle_difference_rad <= test::kReleaseAngleTolerance &&
                  r.max_rate_difference_radps <= test::kReleaseRateTolerance;
  std::printf(
      "%-9s zero-torque release, 2 s at 1e-4 s: largest difference %.3g rad (tolerance %.0e), "
      "%.3g rad/s (tolerance %.0e); joint travel %.2f rad: %s\n",
      arm, r.max_angle_difference_rad, test::kReleaseAngleTolerance, r.max_rate_difference_radps,
      test::kReleaseRateTolerance, r.final_angle_travel_rad, ok ? "agree" : "DISAGREE");
  return ok;
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) {
    return 1;
  }
  const bool agree = check_release<PhantomOmni>("omni") & check_release<TwoLinkPlanar>("two_link");
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return agree ? 0 : 1;
}
