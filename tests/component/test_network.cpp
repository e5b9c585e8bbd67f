// Statistical checks of the network model against the formulas of the Markov chain and the
// delay distributions. Sample sizes and tolerances are stated per test: the tolerances are
// five standard errors, so a correct model fails with probability below 1e-6 per check (the
// seeds are fixed, so the outcome is in fact deterministic).
#include "sil/net/channel.hpp"
#include "sil/net/delay_model.hpp"
#include "sil/net/gilbert_elliott.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace antsm::sil {
namespace {

struct LossRun {
  double rate;
  double mean_burst;
};

LossRun simulate(const GilbertElliottSpec& spec, int n, std::uint64_t seed) {
  GilbertElliott ge(spec, seed);
  long lost = 0;
  long bursts = 0;
  bool prev = false;
  for (int k = 0; k < n; ++k) {
    const bool l = ge.next_lost();
    lost += l ? 1 : 0;
    bursts += (l && !prev) ? 1 : 0;
    prev = l;
  }
  return {static_cast<double>(lost) / n, static_cast<double>(lost) / static_cast<double>(bursts)};
}

TEST(GilbertElliott, SimpleGilbertModelLossRateAndBurstLength) {
  // SGM (3.32)-(3.33): loss in Bad only. pi_B = P_GB / (P_GB + P_BG) = 1/6, bursts are the
  // sojourns in Bad: geometric with mean 1 / P_BG = 4.
  const GilbertElliottSpec spec{0.05, 0.25, 0.0, 1.0};
  ASSERT_NEAR(spec.loss_rate(), 1.0 / 6.0, 1e-15);
  ASSERT_DOUBLE_EQ(spec.mean_bad_sojourn(), 4.0);
  const LossRun r = simulate(spec, 1'000'000, 11);
  // n = 1e6; lag-1 correlation rho = 1 - P_GB - P_BG = 0.7 inflates the variance of the mean
  // by (1 + rho)/(1 - rho): se = sqrt(pi (1 - pi) 5.67 / n) = 8.9e-4.
  EXPECT_NEAR(r.rate, spec.loss_rate(), 5 * 8.9e-4);
  // ~41,700 bursts of variance (1 - p)/p^2 = 12: se = 0.017.
  EXPECT_NEAR(r.mean_burst, 4.0, 5 * 0.017);
}

TEST(GilbertElliott, GeneralModelLossRate) {
  const GilbertElliottSpec spec{0.02, 0.1, 0.01, 0.7};
  const double pb = 0.02 / 0.12;
  EXPECT_NEAR(spec.loss_rate(), (1 - pb) * 0.01 + pb * 0.7, 1e-15);
  const LossRun r = simulate(spec, 1'000'000, 12);
  // Conservative bound: the Bad-state occupancy error (rho = 0.88, factor 15.7) times the
  // loss contrast 0.69, plus the binomial part: se ~ 1.8e-3.
  EXPECT_NEAR(r.rate, spec.loss_rate(), 5 * 1.8e-3);
}

TEST(GilbertElliott, BernoulliIsMemoryless) {
  // 20 % loss as in §4.3.5: rate 0.2, bursts geometric with mean 1 / (1 - 0.2) = 1.25.
  const auto spec = GilbertElliottSpec::bernoulli(0.2);
  const LossRun r = simulate(spec, 1'000'000, 13);
  EXPECT_NEAR(r.rate, 0.2, 5 * 4e-4);  // sqrt(0.16 / 1e6)
  EXPECT_NEAR(r.mean_burst, 1.25, 5 * 2.5e-3);
}

TEST(GilbertElliott, ValidationRejectsNonProbabilities) {
  EXPECT_THROW(GilbertElliottSpec({1.2, 0.1, 0.0, 1.0}).validate("loss"), std::invalid_argument);
  EXPECT_THROW(GilbertElliottSpec({0.0, 0.0, 0.0, 1.0}).validate("loss"), std::invalid_argument);
  // NaN fails every comparison: a check written as "p < 0 || p > 1" would let it through.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(GilbertElliottSpec({nan, 0.1, 0.0, 1.0}).validate("loss"), std::invalid_argument);
  EXPECT_THROW(GilbertElliottSpec({0.1, 0.1, nan, 1.0}).validate("loss"), std::invalid_argument);
  EXPECT_NO_THROW(GilbertElliottSpec::bernoulli(0.3).validate("loss"));
}

TEST(DelayModel, UniformJitterStaysInBoundsWithTheRightMoments) {
  DelaySpec spec{DelayKind::kUniform, 0.03, 0.005, 0.0, {}};
  spec.validate("delay");
  DelayProcess p(spec, 21);
  const int n = 200'000;
  double sum = 0;
  double sq = 0;
  double lo = 1;
  double hi = 0;
  for (int k = 0; k < n; ++k) {
    const double d = p.sample(k * 1e-3);
    sum += d;
    sq += d * d;
    lo = std::min(lo, d);
    hi = std::max(hi, d);
  }
  const double mean = sum / n;
  const double var = sq / n - mean * mean;
  EXPECT_GE(lo, 0.025);
  EXPECT_LE(hi, 0.035);
  EXPECT_NEAR(mean, 0.03, 5 * 0.005 / std::sqrt(3.0 * n));
  EXPECT_NEAR(var, 0.005 * 0.005 / 3.0, 0.02 * 0.005 * 0.005 / 3.0);  // 2 % (se 0.3 %)
}

TEST(DelayModel, TruncatedNormalJitter) {
  // §4.2.4: 0.042 s with sigma 0.004 s; truncated at 2 sigma here.
  DelaySpec spec{DelayKind::kNormal, 0.042, 0.004, 0.008, {}};
  spec.validate("delay");
  DelayProcess p(spec, 22);
  const int n = 200'000;
  double sum = 0;
  double sq = 0;
  for (int k = 0; k < n; ++k) {
    const double d = p.sample(k * 1e-3);
    ASSERT_GE(d, 0.034);
    ASSERT_LE(d, 0.050);
    sum += d;
    sq += d * d;
  }
  const double mean = sum / n;
  const double sd = std::sqrt(sq / n - mean * mean);
  // Standard deviation of a normal truncated at +-b sigma: sigma sqrt(1 - 2 b phi(b)/(2 Phi(b) -
  // 1)).
  const double b = 2.0;
  const double phi = std::exp(-0.5 * b * b) / std::sqrt(2 * std::numbers::pi);
  const double big_phi = 0.5 * std::erfc(-b / std::sqrt(2.0));
  const double expected_sd = 0.004 * std::sqrt(1 - 2 * b * phi / (2 * big_phi - 1));
  EXPECT_NEAR(mean, 0.042, 5 * expected_sd / std::sqrt(n));
  EXPECT_NEAR(sd, expected_sd, 0.01 * expected_sd);
}

TEST(DelayModel, CorrelatedJitterKeepsItsMarginalAndVariesSlowly) {
  // Uniform marginal preserved through the Gaussian copula; consecutive 1 ms samples differ
  // by far less than independent ones would (sd of the difference: sqrt(2 (1 - a)) for
  // a = exp(-1 ms / 50 ms) in z units, ~0.2 against 1.4).
  DelaySpec spec{DelayKind::kUniform, 0.03, 0.005, 0.0, {}};
  spec.correlation_s = 0.05;
  spec.validate("delay");
  DelayProcess p(spec, 24);
  const int n = 400'000;
  double sum = 0;
  double sq = 0;
  double step_sq = 0;
  double prev = p.sample(0.0);
  for (int k = 1; k < n; ++k) {
    const double d = p.sample(k * 1e-3);
    ASSERT_GE(d, 0.025);
    ASSERT_LE(d, 0.035);
    sum += d;
    sq += d * d;
    step_sq += (d - prev) * (d - prev);
    prev = d;
  }
  const double mean = sum / n;
  // The correlation (~50 samples) shrinks the effective sample size ~100-fold.
  EXPECT_NEAR(mean, 0.03, 5 * 0.005 / std::sqrt(3.0 * n / 100.0));
  EXPECT_NEAR(sq / n - mean * mean, 0.005 * 0.005 / 3.0, 0.1 * 0.005 * 0.005 / 3.0);
  EXPECT_LT(std::sqrt(step_sq / n), 0.2 * 0.005);
}

TEST(DelayModel, TraceReplayIsExactAndCyclic) {
  DelaySpec spec{DelayKind::kTrace, 0, 0, 0, {{0.0, 0.010}, {0.5, 0.020}, {1.0, 0.015}}};
  spec.validate("delay");
  DelayProcess p(spec, 23);
  EXPECT_DOUBLE_EQ(p.sample(0.2), 0.010);
  EXPECT_DOUBLE_EQ(p.sample(0.7), 0.020);
  EXPECT_DOUBLE_EQ(p.sample(1.2), 0.010);  // wraps: span is 1 s
  EXPECT_DOUBLE_EQ(p.sample(1.6), 0.020);
  EXPECT_DOUBLE_EQ(spec.max_delay_s(), 0.020);
}

TEST(DelayModel, ValidationRejectsNegativeDelays) {
  EXPECT_THROW((DelaySpec{DelayKind::kUniform, 0.003, 0.005, 0.0, {}}.validate("d")),
               std::invalid_argument);
  EXPECT_THROW((DelaySpec{DelayKind::kNormal, 0.03, 0.005, 0.0, {}}.validate("d")),
               std::invalid_argument);
  EXPECT_THROW((DelaySpec{DelayKind::kTrace, 0, 0, 0, {{0.0, 0.01}}}.validate("d")),
               std::invalid_argument);
}

constexpr TimeNs kMs = 1'000'000;

TEST(Channel, LossAppearsAsExtraDelayAtTheReceiver) {
  // Constant 5 ms delay, every other burst of 3 packets lost: the held sample ages by the
  // burst, which is (3.34): T = T_v(t_{k-l}) + Delta_t.
  const DelaySpec delay{DelayKind::kConstant, 0.005, 0, 0, {}};
  Channel<double> ch(delay, GilbertElliottSpec::none(), 1, 16);
  HoldLastReceiver<double> rx;
  for (int k = 0; k < 10; ++k) {
    ch.send(k * kMs, k);
  }
  ch.deliver(9 * kMs, rx);  // packets sent at 0..4 ms have arrived (5 ms delay)
  ASSERT_TRUE(rx.has_value());
  EXPECT_EQ(rx.latest().payload, 4.0);
  EXPECT_EQ(rx.age(9 * kMs), 5 * kMs);
  // Nothing more arrives until 10 ms: the age grows like extra delay.
  EXPECT_EQ(rx.age(9 * kMs + kMs / 2), 5 * kMs + kMs / 2);
}

TEST(Channel, BurstLossLengthensTheEquivalentDelay) {
  // A chain that alternates Good/Bad every packet (P_GB = P_BG = 1) with SGM loss drops
  // every other packet: the held value is then T or T + 1 period old, never older (3.34).
  const DelaySpec delay{DelayKind::kConstant, 0.010, 0, 0, {}};
  Channel<double> ch(delay, GilbertElliottSpec{1.0, 1.0, 0.0, 1.0}, 2, 64);
  HoldLastReceiver<double> rx;
  int at_t = 0;
  int at_t_plus_one = 0;
  for (int k = 0; k < 1000; ++k) {
    const TimeNs now = k * kMs;
    ch.deliver(now, rx);
    if (k > 20) {
      const TimeNs age = rx.age(now);
      at_t += age == 10 * kMs ? 1 : 0;
      at_t_plus_one += age == 11 * kMs ? 1 : 0;
      EXPECT_TRUE(age == 10 * kMs || age == 11 * kMs) << age;
    }
    ch.send(now, k);
  }
  EXPECT_EQ(ch.stats().lost, 500U);
  EXPECT_DOUBLE_EQ(ch.stats().mean_burst(), 1.0);
  EXPECT_NEAR(at_t, at_t_plus_one, 2);
}

TEST(Channel, OutOfOrderArrivalsAreResolvedBySenderTimeStamp) {
  // +-5 ms jitter on 1 ms packets reorders them; the receiver must only ever move forward.
  const DelaySpec delay{DelayKind::kUniform, 0.010, 0.005, 0, {}};
  Channel<double> ch(delay, GilbertElliottSpec::none(), 3, 64);
  HoldLastReceiver<double> rx;
  TimeNs last_sent = -1;
  for (int k = 0; k < 5000; ++k) {
    const TimeNs now = k * kMs;
    ch.deliver(now, rx);
    if (rx.has_value()) {
      EXPECT_GE(rx.latest().sent, last_sent);
      last_sent = rx.latest().sent;
      EXPECT_LE(rx.age(now), 15 * kMs + kMs);  // never older than the worst delay + a period
    }
    ch.send(now, k);
  }
  EXPECT_GT(rx.stale(), 0U);
  EXPECT_EQ(ch.stats().delivered, rx.accepted() + rx.stale());
}

TEST(Channel, FullQueueDropsAndCounts) {
  const DelaySpec delay{DelayKind::kConstant, 0.100, 0, 0, {}};
  Channel<double> ch(delay, GilbertElliottSpec::none(), 4, 10);
  for (int k = 0; k < 20; ++k) {
    ch.send(k * kMs, k);
  }
  EXPECT_EQ(ch.in_flight(), 10U);
  EXPECT_EQ(ch.stats().overflowed, 10U);
}

TEST(Channel, DeterministicFromTheSeed) {
  const DelaySpec delay{DelayKind::kUniform, 0.03, 0.005, 0, {}};
  const auto loss = GilbertElliottSpec{0.05, 0.3, 0.0, 1.0};
  Channel<double> a(delay, loss, 99, 64);
  Channel<double> b(delay, loss, 99, 64);
  Channel<double> c(delay, loss, 100, 64);
  int differ = 0;
  for (int k = 0; k < 2000; ++k) {
    const auto ra = a.send(k * kMs, k);
    EXPECT_EQ(ra, b.send(k * kMs, k));
    differ += ra != c.send(k * kMs, k) ? 1 : 0;
  }
  EXPECT_EQ(a.stats().delay_sum_s, b.stats().delay_sum_s);
  EXPECT_GT(differ, 0);
}

}  // namespace
}  // namespace antsm::sil
