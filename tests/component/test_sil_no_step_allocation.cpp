// DESIGN.md: "The SIL may allocate during set-up, never inside a step." Proof: the number of
// allocations a run makes does not depend on its length, so the control periods themselves
// make none (what remains is the set-up of the results at the end of the run).
#include "sil/scenario/scenario.hpp"
#include "sil/sim/simulation.hpp"
#include "tests/support/source_dir.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <new>

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) {
    return p;
  }
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  return operator new(n);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
#pragma GCC diagnostic pop

namespace antsm::sil {
namespace {

long allocations_of_a_run(const std::string& scenario, double seconds) {
  const std::string file =
      (antsm::sil::source_dir() / "sil" / "scenarios" / (scenario + ".toml")).string();
  Simulation sim(load_scenario(
      file, {"scenario.duration_s=" + std::to_string(seconds), "output.metrics_from_s=0.5"}));
  const long before = g_allocations.load();
  sim.run();
  return g_allocations.load() - before;
}

TEST(SilSteps, AllocateNothingPerControlPeriod) {
  // Four Omnis over a lossy network (PD), three 2-link arms under the adaptive NTSM, and
  // four Omnis with the CD-UKF, energy indexes and neighbour selection (§4.3).
  for (const char* s : {"omni-network-pd", "ch5-adaptive", "ch4-neighbour-selection"}) {
    const long short_run = allocations_of_a_run(s, 1.0);
    const long long_run = allocations_of_a_run(s, 3.0);
    EXPECT_EQ(short_run, long_run) << s << ": allocations grow with the number of periods";
  }
}

TEST(SilSteps, TeleoperationAndCooperationRunsAllocateNothingPerControlPeriod) {
  // Chapter 6 (master and slave over 0.3 s channels) and chapter 7 (master, leader and
  // follower with the object, the allocation and the estimator).
  EXPECT_EQ(allocations_of_a_run("ch6-bilateral", 1.0), allocations_of_a_run("ch6-bilateral", 3.0));
  EXPECT_EQ(allocations_of_a_run("ch7-smms", 1.0), allocations_of_a_run("ch7-smms", 3.0));
}

}  // namespace
}  // namespace antsm::sil
