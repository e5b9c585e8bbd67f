// The phase-lag search: the grouped, vectorised search returns the shift a plain search of
// one shift at a time returns, on the same rows and with the same sums.
#include "sil/report/phase_lag.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace antsm::sil {
namespace {

long one_shift_at_a_time(const PathColumns& x, const PathColumns& l, const LagWindow& w) {
  const auto n = static_cast<long>(x[0].size());
  double best = 1e300;
  long best_k = 0;
  for (long k = -w.max_ahead; k <= w.max_back; ++k) {
    double sum = 0.0;
    long count = 0;
    for (long r = static_cast<long>(w.first); r < static_cast<long>(w.last); ++r) {
      if (r - k < 0 || r - k >= n) {
        continue;
      }
      for (std::size_t d = 0; d < 3; ++d) {
        const double e = x[d][static_cast<std::size_t>(r)] - l[d][static_cast<std::size_t>(r - k)];
        sum += e * e;
      }
      ++count;
    }
    if (count > 0 && sum / static_cast<double>(count) < best) {
      best = sum / static_cast<double>(count);
      best_k = k;
    }
  }
  return best_k;
}

PathColumns sinusoids(std::size_t n, double shift, std::mt19937& rng, double noise) {
  std::normal_distribution<double> g(0.0, noise);
  PathColumns p;
  for (std::size_t d = 0; d < 3; ++d) {
    p[d].resize(n);
    for (std::size_t r = 0; r < n; ++r) {
      const double t = (static_cast<double>(r) - shift) * 0.01;
      p[d][r] = 0.1 * std::sin(0.7 * t + static_cast<double>(d)) + g(rng);
    }
  }
  return p;
}

TEST(PhaseLag, FindsTheDelayOfADelayedCopy) {
  std::mt19937 rng(3);
  const PathColumns leader = sinusoids(900, 0.0, rng, 0.0);
  const PathColumns follower = sinusoids(900, 37.0, rng, 0.0);
  EXPECT_EQ(best_lag_samples(follower, leader, {100, 900, 50, 200}), 37);
  // A follower ahead of the leader gives a negative lag.
  const PathColumns ahead = sinusoids(900, -12.0, rng, 0.0);
  EXPECT_EQ(best_lag_samples(ahead, leader, {100, 900, 50, 200}), -12);
}

TEST(PhaseLag, EqualsTheSearchOfOneShiftAtATime) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> pick(0, 1 << 20);
  for (int trial = 0; trial < 200; ++trial) {
    const auto n = static_cast<std::size_t>(20 + pick(rng) % 400);
    const PathColumns leader = sinusoids(n, 0.0, rng, 0.02);
    const PathColumns follower =
        sinusoids(n, static_cast<double>(pick(rng) % 60) - 20.0, rng, 0.05);
    LagWindow w;
    w.first = static_cast<std::size_t>(pick(rng)) % n;
    w.last = std::min(n, w.first + static_cast<std::size_t>(pick(rng)) % n);
    w.max_ahead = pick(rng) % 80;
    w.max_back = pick(rng) % 160;
    ASSERT_EQ(best_lag_samples(follower, leader, w), one_shift_at_a_time(follower, leader, w))
        << "trial " << trial << ": n " << n << ", window [" << w.first << ", " << w.last
        << "), shifts " << -w.max_ahead << ".." << w.max_back;
  }
}

TEST(PhaseLag, ConstantPathsTieAndTheSmallestShiftWins) {
  PathColumns flat;
  for (auto& c : flat) {
    c.assign(100, 0.25);
  }
  EXPECT_EQ(best_lag_samples(flat, flat, {0, 100, 30, 30}), -30);
  // No row has a leader row: no shift, 0.
  EXPECT_EQ(best_lag_samples(flat, flat, {50, 50, 3, 3}), 0);
}

}  // namespace
}  // namespace antsm::sil
