// Host timing of the model evaluations one control step needs (Google Benchmark).
// Inputs are varied from call to call so the compiler cannot hoist the work out of the loop.
#include "firmware/model/phantom_omni.hpp"
#include "firmware/model/two_link_planar.hpp"

#include <benchmark/benchmark.h>

#include <array>

namespace {

using antsm::Vec3;
using antsm::model::PhantomOmni;

std::array<Vec3, 64> omni_configurations() {
  std::array<Vec3, 64> qs{};
  for (std::size_t i = 0; i < qs.size(); ++i) {
    const double s = static_cast<double>(i) / static_cast<double>(qs.size());
    qs[i] = Vec3(-0.9 + 1.8 * s, 0.1 + 1.6 * s, -2.3 + 2.0 * s);
  }
  return qs;
}

void BM_OmniForwardKinematics(benchmark::State& state) {
  const PhantomOmni omni;
  const auto qs = omni_configurations();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(omni.forward_kinematics(qs[i++ % qs.size()]));
  }
}
BENCHMARK(BM_OmniForwardKinematics);

void BM_OmniJacobian(benchmark::State& state) {
  const PhantomOmni omni;
  const auto qs = omni_configurations();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(omni.geometric_jacobian(qs[i++ % qs.size()]));
  }
}
BENCHMARK(BM_OmniJacobian);

void BM_OmniInertiaCoriolisGravity(benchmark::State& state) {
  const PhantomOmni omni;
  const auto qs = omni_configurations();
  const Vec3 qd(0.3, -0.2, 0.5);
  std::size_t i = 0;
  for (auto _ : state) {
    const Vec3& q = qs[i++ % qs.size()];
    benchmark::DoNotOptimize(omni.inertia(q));
    benchmark::DoNotOptimize(omni.coriolis(q, qd));
    benchmark::DoNotOptimize(omni.gravity(q));
  }
}
BENCHMARK(BM_OmniInertiaCoriolisGravity);

// The figure BENCHMARKS.md reports: FK + Jacobian + M, C, G for one Omni.
void BM_OmniFkJacobianDynamics(benchmark::State& state) {
  const PhantomOmni omni;
  const auto qs = omni_configurations();
  const Vec3 qd(0.3, -0.2, 0.5);
  std::size_t i = 0;
  for (auto _ : state) {
    const Vec3& q = qs[i++ % qs.size()];
    benchmark::DoNotOptimize(omni.forward_kinematics(q));
    benchmark::DoNotOptimize(omni.geometric_jacobian(q));
    benchmark::DoNotOptimize(omni.inertia(q));
    benchmark::DoNotOptimize(omni.coriolis(q, qd));
    benchmark::DoNotOptimize(omni.gravity(q));
  }
}
BENCHMARK(BM_OmniFkJacobianDynamics);

void BM_OmniDhQuaternionFk(benchmark::State& state) {
  const PhantomOmni omni;
  const auto table = omni.dh_table();
  const auto qs = omni_configurations();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(antsm::model::fk_quaternion<3>(table, qs[i++ % qs.size()]));
  }
}
BENCHMARK(BM_OmniDhQuaternionFk);

}  // namespace

BENCHMARK_MAIN();
