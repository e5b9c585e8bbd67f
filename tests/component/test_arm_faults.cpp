// The arm controller's own fault detection end to end (firmware/node/arm_supervision.hpp):
// an arm controller and three joint boards on the loopback bus (tests/support/arm_bus_rig.hpp),
// each fault made as it happens on hardware, each detection and its latency checked.
#include "tests/support/arm_bus_rig.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <vector>

namespace antsm::test {
namespace arm_faults_test {

using node::ArmFault;
constexpr TimeNs kMs = ArmBusRig::kMs;

struct ConstantLaw {
  Vec3 tau = Vec3::Zero();
  Vec3 step(const node::JointSample<3>& /*s*/) const { return tau; }
};

// The EMCY frames of the arm controller (node 1) a tool on the bus saw.
struct Tool {
  explicit Tool(ArmBusRig& r) : port(r.bus.attach()) {}
  std::vector<protocol::Emergency> emcys() {
    hal::Frame f;
    while (port.receive(f)) {
      if (const auto e = protocol::decode_emcy(f); e && e->node == 1) {
        seen.push_back(*e);
      }
    }
    return seen;
  }
  hal::loopback::Port& port;
  std::vector<protocol::Emergency> seen;
};

void enable(ArmBusRig& r) {
  ConstantLaw idle;
  for (int k = 0; k < ArmBusRig::kEnablePeriods; ++k) {
    r.period(idle);
  }
  ASSERT_TRUE(r.arm->all_enabled());
  ASSERT_EQ(r.arm->fault(), ArmFault::kNone);
}

// Periods until the arm faults (at most `limit`); the number run.
template <typename Law>
int periods_until_fault(ArmBusRig& r, Law& law, int limit, Tool* tool = nullptr) {
  for (int k = 1; k <= limit; ++k) {
    r.period(law);
    if (tool != nullptr) {
      tool->emcys();
    }
    if (r.arm->fault() != ArmFault::kNone) {
      return k;
    }
  }
  return limit + 1;
}

TEST(ArmFaults, AFrozenEncoderUnderALargeTorqueStopsTheArm) {
  auto c = rig_config();
  c.supervision.frozen_time = 50 * kMs;
  ArmBusRig r(c);
  enable(r);
  ConstantLaw push{Vec3(0.27, 0.0, 0.0)};  // 90 % of joint 1's 0.30 N m
  // A joint that moves under the torque is not frozen.
  for (int k = 0; k < 100; ++k) {
    r.joints[0].counts += 1;
    r.period(push);
  }
  ASSERT_EQ(r.arm->fault(), ArmFault::kNone);
  Tool tool(r);  // drained every period from now on
  // Its encoder stops: detected 50 ms after the first period without an increment, at the
  // feedback of the period that completes them (the 51st: the interval began at the last
  // sample with the old count).
  const int n = periods_until_fault(r, push, 100, &tool);
  EXPECT_EQ(r.arm->fault(), ArmFault::kFrozenEncoder);
  EXPECT_GE(n, 50);
  EXPECT_LE(n, 51);
  ASSERT_FALSE(tool.seen.empty());
  EXPECT_EQ(tool.seen[0].code, 0x7305);
  EXPECT_EQ(tool.seen[0].vendor[1], 0x11);  // the joint's board
  EXPECT_EQ(r.period(push), Vec3::Zero());
}

TEST(ArmFaults, ASmallTorqueOnAStillJointIsNoFault) {
  auto c = rig_config();
  c.supervision.frozen_time = 50 * kMs;
  ArmBusRig r(c);
  enable(r);
  ConstantLaw hold{Vec3(0.2, 0.2, 0.15)};  // below 80 % of every limit: holding, not pushing
  EXPECT_EQ(periods_until_fault(r, hold, 200), 201);
}

TEST(ArmFaults, AnAngleJumpFasterThanTheJointIsImplausible) {
  auto c = rig_config();
  c.supervision.max_speed_rad_s = 20.0;  // 20 rad/s: 47.7 increments per 1 ms period
  ArmBusRig r(c);
  enable(r);
  ConstantLaw idle;
  for (int k = 0; k < 20; ++k) {  // 40 increments a period: 16.8 rad/s, plausible
    r.joints[1].counts += 40;
    r.period(idle);
  }
  ASSERT_EQ(r.arm->fault(), ArmFault::kNone);
  Tool tool(r);                // attached now: its receive FIFO holds what follows
  r.joints[1].counts += 1500;  // 0.63 rad in one period
  EXPECT_EQ(periods_until_fault(r, idle, 5, &tool), 1);
  EXPECT_EQ(r.arm->fault(), ArmFault::kImplausiblePosition);
  ASSERT_FALSE(tool.seen.empty());
  EXPECT_EQ(tool.seen[0].code, 0x7320);
  EXPECT_EQ(tool.seen[0].vendor[1], 0x12);
}

TEST(ArmFaults, AnAngleOutsideTheTravelIsImplausible) {
  auto c = rig_config();
  c.supervision.position_max_rad = {0.5, 0.5, 0.5};
  c.supervision.position_margin_rad = 0.05;
  ArmBusRig r(c);
  enable(r);
  ConstantLaw idle;
  int periods = 0;
  while (r.arm->fault() == ArmFault::kNone && periods < 400) {
    r.joints[2].counts += 10;  // 4.2 mrad a period
    r.period(idle);
    ++periods;
  }
  EXPECT_EQ(r.arm->fault(), ArmFault::kImplausiblePosition);
  // The first period whose angle exceeds 0.55 rad: 0.55 / (10 x 2 pi / 15000) = 131.3.
  EXPECT_EQ(periods, 132);
}

TEST(ArmFaults, ErrorPassiveStopsTheArmAtTheNextTick) {
  ArmBusRig r;
  enable(r);
  Tool tool(r);
  ConstantLaw idle;
  r.master_port.set_state(hal::BusState::kErrorPassive);
  EXPECT_EQ(periods_until_fault(r, idle, 5, &tool), 1);
  EXPECT_EQ(r.arm->fault(), ArmFault::kBusErrorPassive);
  ASSERT_FALSE(tool.seen.empty());
  EXPECT_EQ(tool.seen[0].code, protocol::emcy_code::kCanErrorPassive);
}

TEST(ArmFaults, ErrorPassiveMayBeAWarningOnly) {
  auto c = rig_config();
  c.supervision.error_passive_stops = false;
  ArmBusRig r(c);
  enable(r);
  ConstantLaw idle;
  r.master_port.set_state(hal::BusState::kErrorPassive);
  EXPECT_EQ(periods_until_fault(r, idle, 20), 21);
}

// Bus-off: the controller can send nothing, not even its EMCY; the boards see no SYNC and
// remove their torque after (0x2120 + 1) periods (4 ms) by their own watchdog.
TEST(ArmFaults, BusOffIsDetectedAndTheBoardsStopOnTheirOwn) {
  ArmBusRig r;
  enable(r);
  ConstantLaw push{Vec3(0.1, 0.1, 0.1)};
  for (int k = 0; k < 3; ++k) {
    r.period(push);
  }
  ASSERT_GT(r.joints[0].torque, 0.09F);
  r.master_port.set_state(hal::BusState::kBusOff);
  EXPECT_EQ(periods_until_fault(r, push, 5), 1);
  EXPECT_EQ(r.arm->fault(), ArmFault::kBusOff);
  for (int k = 0; k < 5; ++k) {
    r.period(push);
  }
  for (const auto& j : r.joints) {
    EXPECT_EQ(j.torque, 0.0F);
  }
}

// A node flooding the bus with an identifier of higher priority than SYNC (0x050 < 0x080):
// SYNC never wins arbitration, the feedback stops, and the arm names the identifier.
TEST(ArmFaults, ABabblingNodeIsNamed) {
  ArmBusRig r;
  enable(r);
  hal::loopback::Port& babbler = r.bus.attach();
  hal::Frame noise;
  noise.id = 0x050;
  noise.dlc = 8;
  ConstantLaw idle;
  int periods = 0;
  while (r.arm->fault() == ArmFault::kNone && periods < 10) {
    r.arm->on_tick(r.now);
    for (auto& b : r.boards) {
      b->on_tick(r.now);
    }
    for (TimeNs t = r.now; t < r.now + 500'000; t += 20'000) {
      while (babbler.send(noise) == hal::SendResult::kQueued) {
      }
      r.deliver(t);
      hal::Frame f;
      while (babbler.receive(f)) {
      }
    }
    r.arm->control_step(idle, r.now + 500'000);
    r.deliver(r.now + 800'000);
    r.now += kMs;
    ++periods;
  }
  EXPECT_EQ(r.arm->fault(), ArmFault::kBabblingNode);
  EXPECT_EQ(periods, 1);
}

// A law that returns NaN: zero torque in that same period, the quick stop, EMCY 0x6100.
TEST(ArmFaults, ANonFiniteLawOutputCommandsZeroAtOnce) {
  ArmBusRig r;
  enable(r);
  ConstantLaw push{Vec3(0.1, 0.1, 0.1)};
  for (int k = 0; k < 3; ++k) {
    r.period(push);
  }
  Tool tool(r);
  ConstantLaw broken{Vec3(0.1, std::nan(""), 0.1)};
  EXPECT_EQ(r.period(broken), Vec3::Zero());
  EXPECT_EQ(r.arm->fault(), ArmFault::kNonFiniteCommand);
  r.period(push);  // synchronous boards: the zero command acts at the next SYNC
  for (const auto& j : r.joints) {
    EXPECT_EQ(j.torque, 0.0F);
  }
  ASSERT_FALSE(tool.emcys().empty());
  EXPECT_EQ(tool.seen[0].code, protocol::emcy_code::kSoftwareError);
}

// A board that reboots (a watchdog reset, a brown-out) without missing a period: its boot-up
// message is the heartbeat protocol's event, the arm stops and the board stays disabled.
TEST(ArmFaults, ARebootedBoardStopsTheArm) {
  ArmBusRig r;
  enable(r);
  ConstantLaw push{Vec3(0.1, 0.1, 0.1)};
  r.period(push);
  r.boards[2]->boot(r.now);
  EXPECT_EQ(periods_until_fault(r, push, 3), 1);
  EXPECT_EQ(r.arm->fault(), ArmFault::kJointRebooted);
  r.period(push);
  EXPECT_EQ(r.joints[2].torque, 0.0F);
  EXPECT_EQ(r.joints[0].torque, 0.0F);
}

}  // namespace arm_faults_test
}  // namespace antsm::test
