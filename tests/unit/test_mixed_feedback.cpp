#include "firmware/control/mixed_feedback.hpp"

#include "firmware/control/compensatory_bounds.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace antsm::control {
namespace test_mixed_feedback_local {

constexpr TimeNs kMs = 1'000'000;

// A smooth full-pose trajectory with analytic rate: position sinusoids and a rotation by
// theta(t) = amp sin(w t) about a fixed axis.
struct Trajectory {
  double phase;
  Vec7 pose(double t) const {
    Vec7 x;
    x.head<3>() = Vec3(0.3 + 0.1 * std::sin(t + phase), 0.2 * std::cos(1.3 * t + phase), 0.05 * t);
    const double th = 0.5 * std::sin(0.7 * t + phase);
    x.tail<4>() =
        Quatd(std::cos(0.5 * th), std::sin(0.5 * th) * 0.6, 0.0, std::sin(0.5 * th) * 0.8);
    return x;
  }
  Vec7 rate(double t) const {
    Vec7 v;
    v.head<3>() = Vec3(0.1 * std::cos(t + phase), -0.26 * std::sin(1.3 * t + phase), 0.05);
    const double th = 0.5 * std::sin(0.7 * t + phase);
    const double thd = 0.35 * std::cos(0.7 * t + phase);
    v.tail<4>() =
        0.5 * thd *
        Quatd(-std::sin(0.5 * th), std::cos(0.5 * th) * 0.6, 0.0, std::cos(0.5 * th) * 0.8);
    return v;
  }
  AgentState state(double t) const {
    AgentState s;
    s.pose = pose(t);
    s.pose_rate = rate(t);
    return s;
  }
};

struct Fixture {
  Trajectory self{0.0};
  Trajectory neighbour{1.1};
  Trajectory leader{2.3};
  PoseHistory<4096> history;  // 4 s of 1 ms samples
  TimeNs delay = 100 * kMs;

  void record_until(TimeNs t_end) {
    for (TimeNs t = 0; t <= t_end; t += kMs) {
      history.record(t, self.pose(to_seconds(t)), self.rate(to_seconds(t)));
    }
  }
  FollowerInput<3> input(TimeNs now) const {
    FollowerInput<3> in;
    in.now = now;
    in.neighbour_count = 1;
    in.neighbours[0] = {1.0, neighbour.state(to_seconds(now - delay)), now - delay, true};
    in.leader = {0.5, leader.state(to_seconds(now - delay)), now - delay, true};
    return in;
  }
  template <int K>
  FeedbackSignals<K> at(FeedbackType type, TimeNs now) const {
    return mixed_feedback<K>(type, delay, self.state(to_seconds(now)), history, input(now));
  }
};

// (4.16): e_p_dot = e_v - W e_c_dot, by central differences of e_p over +-1 ms.
template <int K>
void expect_identity_416(FeedbackType type, double tolerance) {
  Fixture f;
  f.record_until(3000 * kMs);
  for (TimeNs now : {1000 * kMs, 1700 * kMs, 2500 * kMs}) {
    const auto mid = f.at<K>(type, now);
    const auto plus = f.at<K>(type, now + kMs);
    const auto minus = f.at<K>(type, now - kMs);
    ASSERT_FALSE(mid.history_short);
    EXPECT_DOUBLE_EQ(mid.weight, 1.5);
    const Vec<double, K> ep_dot = (plus.e_p - minus.e_p) / 2e-3;
    EXPECT_LT((ep_dot - (mid.e_v - mid.weight * mid.e_c_dot)).norm(), tolerance)
        << "type " << static_cast<int>(type);
  }
}

TEST(MixedFeedback, Identity416TranslationalMixed) {
  expect_identity_416<3>(FeedbackType::kMixed, 1e-6);
}
TEST(MixedFeedback, Identity416FullPoseMixed) {
  expect_identity_416<7>(FeedbackType::kMixed, 1e-6);
}
TEST(MixedFeedback, WithoutAndWithExactSelfDelayEpDotIsEv) {
  // e_c_dot = 0 for Cases I and II, so (4.16) reads e_p_dot = e_v.
  expect_identity_416<7>(FeedbackType::kNoSelfDelay, 1e-6);
  expect_identity_416<7>(FeedbackType::kExactSelfDelay, 1e-6);
  Fixture f;
  f.record_until(2000 * kMs);
  EXPECT_EQ(f.at<7>(FeedbackType::kNoSelfDelay, 1500 * kMs).e_c_dot, Vec7::Zero());
}

TEST(MixedFeedback, SignalsByDefinition) {
  Fixture f;
  f.record_until(2000 * kMs);
  const TimeNs now = 1500 * kMs;
  const double t = to_seconds(now);
  const double td = to_seconds(now - f.delay);
  const auto s = f.at<3>(FeedbackType::kMixed, now);
  // (4.6): self-delayed positions; (4.7): current own velocity against delayed ones.
  const Vec3 ep = 1.0 * (f.self.pose(td).head<3>() - f.neighbour.pose(td).head<3>()) +
                  0.5 * (f.self.pose(td).head<3>() - f.leader.pose(td).head<3>());
  const Vec3 ev = 1.0 * (f.self.rate(t).head<3>() - f.neighbour.rate(td).head<3>()) +
                  0.5 * (f.self.rate(t).head<3>() - f.leader.rate(td).head<3>());
  EXPECT_LT((s.e_p - ep).norm(), 1e-12);
  EXPECT_LT((s.e_v - ev).norm(), 1e-12);
  // (4.9): e_c_dot = p_i_dot - p_i_dot(t - T) (same delay on both senders).
  EXPECT_LT((s.e_c_dot - (f.self.rate(t).head<3>() - f.self.rate(td).head<3>())).norm(), 1e-12);
}

TEST(MixedFeedback, AlignedOrientationsGiveZeroAngularError) {
  // Lemma 3.2 in (4.10): a neighbour with the same orientation, or its negative, adds nothing.
  PoseHistory<16> h;
  AgentState self;
  self.pose << 0, 0, 0, 0.6, 0.0, 0.8, 0.0;
  h.record(0, self.pose, self.pose_rate);
  FollowerInput<3> in;
  in.neighbour_count = 2;
  in.neighbours[0] = {1.0, self, 0, true};
  in.neighbours[1] = {1.0, self, 0, true};
  in.neighbours[1].state.pose.tail<4>() *= -1.0;
  const auto s = mixed_feedback<7>(FeedbackType::kMixed, 0, self, h, in);
  EXPECT_LT(s.e_p.norm(), 1e-15);
}

TEST(MixedFeedback, MissingSendersAreLeftOut) {
  Fixture f;
  f.record_until(1000 * kMs);
  FollowerInput<3> in = f.input(900 * kMs);
  in.neighbours[0].valid = false;
  const auto s = mixed_feedback<3>(FeedbackType::kMixed, f.delay, f.self.state(0.9), f.history, in);
  EXPECT_DOUBLE_EQ(s.weight, 0.5);
}

TEST(MixedFeedback, HistoryShorterThanTheDelayIsReported) {
  Fixture f;
  f.record_until(50 * kMs);  // 50 ms of history, 100 ms delay
  EXPECT_TRUE(f.at<3>(FeedbackType::kMixed, 50 * kMs).history_short);
}

TEST(CompensatoryBounds, Equations57To514) {
  Fixture f;
  f.record_until(2000 * kMs);
  FollowerInput<3> in = f.input(1500 * kMs);
  in.neighbours[0].state.pose_accel.head<3>() = Vec3(0.1, -0.2, 0.3);
  in.neighbours[0].state.theta_hat = 2.0;
  in.neighbours[0].state.regressor = 1.5;
  in.neighbours[0].state.inertia_pinv_norm = 4.0;
  in.leader.state.pose_accel.head<3>() = Vec3(1.0, 0.0, 0.0);
  const AgentState self = f.self.state(1.5);
  const auto s = mixed_feedback<3>(FeedbackType::kMixedInexact, f.delay, self, f.history, in);
  const auto b = compensatory_bounds<3>(s);
  const double self_change = (self.pose_rate.head<3>() - f.self.rate(1.4).head<3>()).lpNorm<1>();
  const double rates =
      in.neighbours[0].state.velocity().lpNorm<1>() + 0.5 * in.leader.state.velocity().lpNorm<1>();
  EXPECT_NEAR(b.self_delay, 1.5 * self_change + rates, 1e-12);                 // (5.7)
  EXPECT_DOUBLE_EQ(b.acceleration_error, 4.0 * 2.0 * 1.5);                     // (5.12)
  EXPECT_NEAR(b.time_varying, 0.6 + 0.5 * 1.0 + b.acceleration_error, 1e-12);  // (5.14)
}

}  // namespace test_mixed_feedback_local
}  // namespace antsm::control
