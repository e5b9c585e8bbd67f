// The arm controller's checks (firmware/node/arm_supervision.hpp) on their own: each bound at
// its edge, the noise allowance, the frozen-encoder timing, the bus states, the babbler.
#include "firmware/node/arm_supervision.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>

namespace antsm::node {
namespace arm_supervision_test {

using Vec2 = Vec<double, 2>;
constexpr TimeNs kMs = 1'000'000;
constexpr double kIncrement = 2.0 * std::numbers::pi / 15000.0;

ArmSupervisor<2> make(const ArmSupervisionConfig<2>& c) {
  return ArmSupervisor<2>(c, {0.3, 0.2}, {kIncrement, kIncrement});
}
std::array<std::int32_t, 2> counts_of(const Vec2& q) {
  return {static_cast<std::int32_t>(std::lround(q(0) / kIncrement)),
          static_cast<std::int32_t>(std::lround(q(1) / kIncrement))};
}
ArmFault feed(ArmSupervisor<2>& s, const Vec2& q, TimeNs t, const Vec2& qd = Vec2::Zero()) {
  return s.on_feedback(q, qd, counts_of(q), t).fault;
}

TEST(ArmSupervision, TravelWithItsMarginAndNoise) {
  ArmSupervisionConfig<2> c;
  c.position_min_rad = {-1.0, -1.0};
  c.position_max_rad = {1.0, 1.0};
  c.position_margin_rad = 0.1;
  auto s = make(c);
  EXPECT_EQ(feed(s, Vec2(1.099, 0.0), 0), ArmFault::kNone);
  s.reset();
  const SupervisionFinding f = s.on_feedback(Vec2(0.0, -1.101), Vec2::Zero(), {}, 0);
  EXPECT_EQ(f.fault, ArmFault::kImplausiblePosition);
  EXPECT_EQ(f.joint, 2);
  c.noise_rad = {0.0, 0.01};  // 8 sigma: 0.08 rad more
  auto noisy = make(c);
  EXPECT_EQ(feed(noisy, Vec2(0.0, -1.179), 0), ArmFault::kNone);
  EXPECT_EQ(feed(noisy, Vec2(0.0, -1.181), kMs), ArmFault::kImplausiblePosition);
}

TEST(ArmSupervision, StepsFasterThanTheJointAreImplausible) {
  ArmSupervisionConfig<2> c;
  c.max_speed_rad_s = 10.0;  // 10 mrad per ms, plus one increment (0.42 mrad)
  auto s = make(c);
  EXPECT_EQ(feed(s, Vec2(0.0, 0.0), 0), ArmFault::kNone);
  EXPECT_EQ(feed(s, Vec2(0.0104, 0.0), kMs), ArmFault::kNone);
  EXPECT_EQ(feed(s, Vec2(0.0104, 0.0), 2 * kMs), ArmFault::kNone);
  EXPECT_EQ(feed(s, Vec2(0.0210, 0.0), 3 * kMs), ArmFault::kImplausiblePosition);
  s.reset();  // a reset forgets the previous sample: no step to judge
  EXPECT_EQ(feed(s, Vec2(3.0, 0.0), 4 * kMs), ArmFault::kNone);
  EXPECT_EQ(feed(s, Vec2(3.0, 0.0), 5 * kMs, Vec2(0.0, -10.5)), ArmFault::kImplausibleVelocity);
}

TEST(ArmSupervision, AFrozenCountUnderLargeTorqueForTheFrozenTime) {
  ArmSupervisionConfig<2> c;
  c.frozen_time = 10 * kMs;
  c.frozen_torque_fraction = 0.8;
  auto s = make(c);
  const Vec2 q(0.5, 0.5);
  EXPECT_EQ(feed(s, q, 0), ArmFault::kNone);
  s.on_command(Vec2(0.25, 0.0));  // 83 % of 0.3 N m
  for (int k = 1; k < 10; ++k) {
    EXPECT_EQ(feed(s, q, k * kMs), ArmFault::kNone) << k;
  }
  EXPECT_EQ(feed(s, q, 10 * kMs), ArmFault::kFrozenEncoder);  // pushing since t = 0

  auto flip = make(c);  // the sign changes: the clock starts again
  feed(flip, q, 0);
  flip.on_command(Vec2(0.25, 0.0));
  for (int k = 1; k <= 5; ++k) {
    feed(flip, q, k * kMs);
  }
  flip.on_command(Vec2(-0.25, 0.0));
  for (int k = 6; k < 15; ++k) {
    EXPECT_EQ(feed(flip, q, k * kMs), ArmFault::kNone) << k;
  }
  EXPECT_EQ(feed(flip, q, 15 * kMs), ArmFault::kFrozenEncoder);

  auto weak = make(c);  // 0.23 N m is 77 %: not pushing
  feed(weak, q, 0);
  weak.on_command(Vec2(0.23, 0.0));
  for (int k = 1; k < 100; ++k) {
    EXPECT_EQ(feed(weak, q, k * kMs), ArmFault::kNone);
  }
}

TEST(ArmSupervision, BusStates) {
  ArmSupervisionConfig<2> c;
  auto s = make(c);
  hal::BusStatus st;
  EXPECT_EQ(s.on_bus(st).fault, ArmFault::kNone);
  st.state = hal::BusState::kErrorPassive;
  EXPECT_EQ(s.on_bus(st).fault, ArmFault::kBusErrorPassive);
  st.state = hal::BusState::kBusOff;
  EXPECT_EQ(s.on_bus(st).fault, ArmFault::kBusOff);
  c.error_passive_stops = false;
  auto lenient = make(c);
  st.state = hal::BusState::kErrorPassive;
  EXPECT_EQ(lenient.on_bus(st).fault, ArmFault::kNone);
}

TEST(ArmSupervision, TheBabblerIsTheMostFrequentForeignIdentifier) {
  ArmSupervisionConfig<2> c;
  auto s = make(c);
  for (int k = 0; k < 10; ++k) {
    s.on_foreign_frame(0x050);
  }
  s.on_foreign_frame(0x601);
  EXPECT_EQ(s.on_period(false).fault, ArmFault::kNone);  // not starved: traffic, no fault
  for (int k = 0; k < 3; ++k) {
    s.on_foreign_frame(0x050);
  }
  EXPECT_EQ(s.on_period(true).fault, ArmFault::kNone);  // 3 < 4: a few frames, stale
  s.on_foreign_frame(0x601);
  for (int k = 0; k < 5; ++k) {
    s.on_foreign_frame(0x050);
  }
  const SupervisionFinding f = s.on_period(true);
  EXPECT_EQ(f.fault, ArmFault::kBabblingNode);
  EXPECT_EQ(f.detail, 0x050);
}

}  // namespace arm_supervision_test
}  // namespace antsm::node
