// Host time of one control step of the synchronisation laws on the Omni (Google Benchmark):
// the full-pose NTSM (4.18) with mixed-type feedback and the adaptive NTSM (5.16)-(5.17),
// each with one neighbour and the leader, self-delay lookups in a 1024-sample history.
// Inputs vary from call to call so nothing is hoisted out of the loop.
#include "firmware/control/adaptive_ntsm.hpp"
#include "firmware/control/neighbour_selection.hpp"
#include "firmware/control/ntsm.hpp"
#include "firmware/estimation/joint_state_estimator.hpp"
#include "firmware/model/phantom_omni.hpp"

#include <benchmark/benchmark.h>

namespace {

using antsm::TimeNs;
using antsm::Vec3;
using antsm::control::FollowerInput;

FollowerInput<3> input(long k) {
  FollowerInput<3> in;
  const double s = 1e-3 * static_cast<double>(k % 1000);
  in.now = static_cast<TimeNs>(k) * 1'000'000;
  in.q = Vec3(0.1 + 0.2 * s, 0.8 - 0.1 * s, -1.2 + 0.1 * s);
  in.qd = Vec3(0.05, -0.02 + 0.01 * s, 0.01);
  in.neighbour_count = 1;
  in.neighbours[0].weight = 1.0;
  in.neighbours[0].valid = true;
  in.neighbours[0].sent = in.now - 42'000'000;
  in.neighbours[0].state.pose.head<3>() = Vec3(0.2, 0.01 * s, 0.03);
  in.leader.weight = 1.0;
  in.leader.valid = true;
  in.leader.sent = in.now - 42'000'000;
  in.leader.state.pose.head<3>() = Vec3(0.21, 0.0, 0.03);
  return in;
}

template <typename Law>
void run(benchmark::State& state, Law& law) {
  for (long k = 0; k < 1100; ++k) {  // fill the self-delay history first
    benchmark::DoNotOptimize(law.step(input(k)));
  }
  long k = 1100;
  for (auto _ : state) {
    benchmark::DoNotOptimize(law.step(input(k++)));
  }
}

void BM_NtsmFullPoseStepOmni(benchmark::State& state) {
  antsm::control::NtsmConfig c;
  c.kappa.kappa0 = 10.0;
  c.switching.kind = antsm::control::SwitchingKind::kSaturation;
  static antsm::control::Ntsm<antsm::model::PhantomOmni, 7> law(antsm::model::PhantomOmni(), c);
  run(state, law);
}
BENCHMARK(BM_NtsmFullPoseStepOmni);

void BM_AdaptiveNtsmStepOmni(benchmark::State& state) {
  antsm::control::AdaptiveNtsmConfig c;
  c.kappa.kind = antsm::control::GainKind::kFullLogistic;
  c.kappa.kappa0 = 1.1;
  c.kappa.l1 = 2.0;
  c.kappa.l2 = 18.0;
  c.nominal_delay = 6'300'000;
  static antsm::control::AdaptiveNtsm<antsm::model::PhantomOmni, 3> law(antsm::model::PhantomOmni(),
                                                                        c);
  run(state, law);
}
BENCHMARK(BM_AdaptiveNtsmStepOmni);

// One CD-UKF period of §4.3.1 on the Omni (L = 6, 13 sigma points): RK4 of the moment ODEs
// (4 stages x 13 model evaluations, 4 Cholesky factorisations), the update, both
// inverse-Wishart estimates and the noise-free propagation of (4.31); the thesis's
// parameters and noise levels, substeps as the argument.
void BM_CdUkfStepOmni(benchmark::State& state) {
  antsm::estimation::JointEstimatorConfig<3> c;
  c.substeps = static_cast<int>(state.range(0));
  c.measurement_variance = Vec3(0.1257, 0.2, 0.32);
  c.process_intensity << 0.01, 0.01, 0.01, 0.0, 0.0, 0.0;
  c.initial_variance << 0.2, 0.2, 0.2, 1.0, 1.0, 1.0;
  antsm::estimation::JointStateEstimator<antsm::model::PhantomOmni> est(antsm::model::PhantomOmni(),
                                                                        c);
  long k = 0;
  for (auto _ : state) {
    const double s = 1e-3 * static_cast<double>(k++ % 1000);
    benchmark::DoNotOptimize(
        est.step(Vec3(0.1 + 0.2 * s, 0.8 - 0.1 * s, -1.2 + 0.1 * s), Vec3(0.01 * s, 0.05, -0.02)));
  }
}
BENCHMARK(BM_CdUkfStepOmni)->Arg(1)->Arg(4);

// The NTSM of (4.39) in position space with the estimation-error term on and Theorem 4.2
// applied to three neighbours.
void BM_SelectiveNtsmStepOmni(benchmark::State& state) {
  antsm::control::NtsmConfig c;
  c.feedback = antsm::control::FeedbackType::kNoSelfDelay;
  c.kappa.kappa0 = 8.0;
  c.switching.kind = antsm::control::SwitchingKind::kSaturation;
  c.velocity_error_bound = 0.01;
  static antsm::control::Ntsm<antsm::model::PhantomOmni, 3> law(antsm::model::PhantomOmni(), c);
  antsm::control::NeighbourSelector sel(antsm::control::SelectionConfig{});
  long k = 0;
  for (auto _ : state) {
    FollowerInput<3> in = input(k++);
    in.neighbour_count = 3;
    for (int j = 1; j < 3; ++j) {
      in.neighbours[static_cast<std::size_t>(j)] = in.neighbours[0];
      in.neighbours[static_cast<std::size_t>(j)].state.energy_index = 0.5 + 0.2 * j;
    }
    sel.apply(in);
    benchmark::DoNotOptimize(law.step(in));
  }
}
BENCHMARK(BM_SelectiveNtsmStepOmni);

}  // namespace

BENCHMARK_MAIN();
