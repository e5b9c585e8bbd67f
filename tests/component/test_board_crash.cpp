// A joint board that stops (crash, hang, supply loss) behind the SIL's arm bus
// (sil/sim/node_bus.hpp): its drive's output stage times out on its own (sil/sim/sim_drive.hpp),
// the arm controller stops the arm, and a board that starts again is seen as rebooted.
#include "sil/sim/node_bus.hpp"

#include <gtest/gtest.h>

namespace antsm::sil {
namespace {

constexpr TimeNs kMs = 1'000'000;

class BoardCrash : public ::testing::Test {
 protected:
  BoardCrash() {
    c.rated_torque_nm = {0.30, 0.29, 0.20};
    bus = std::make_unique<NodeBus<3>>(c);
    bus->boot(q, nullptr);
  }
  // A constant torque law: what a board that keeps its last command would go on applying.
  NodeBus<3>::Period period() {
    const auto law = [](const node::JointSample<3>& /*in*/) { return Vec3(0.1, 0.1, 0.1); };
    const auto p = bus->period(now, law);
    // The fast loop at 10 kHz until the next period.
    for (int k = 1; k <= 10; ++k) {
      bus->sample(now + k * c.period / 10, q, nullptr);
    }
    now += c.period;
    return p;
  }
  NodeBusConfig<3> c;
  std::unique_ptr<NodeBus<3>> bus;
  Vec3 q{0.0, 0.5, -1.0};
  TimeNs now = 0;
};

TEST_F(BoardCrash, OutputStageTimesOutAndTheArmStops) {
  for (int k = 0; k < 5; ++k) {
    period();
  }
  ASSERT_NEAR(bus->applied_torque()(1), 0.1, 1e-3);
  bus->set_board_running(1, false);
  const TimeNs crashed = now;
  // Its torque stays in the output stage until the timeout, then none; the arm controller
  // sees no feedback from it at the next period and removes every other joint's torque.
  TimeNs zero_at = -1;
  node::ArmFault fault = node::ArmFault::kNone;
  TimeNs fault_at = -1;
  for (int k = 0; k < 20; ++k) {
    period();
    if (zero_at < 0 && bus->applied_torque()(1) == 0.0) {
      zero_at = now;
    }
    if (fault_at < 0 && bus->stats().fault != node::ArmFault::kNone) {
      fault = bus->stats().fault;
      fault_at = now;
    }
  }
  ASSERT_GE(zero_at, 0);
  // The timeout, plus at most one period: the SIL evaluates the output stage per period.
  EXPECT_LE(zero_at - crashed, c.output_timeout + c.period);
  EXPECT_GT(zero_at - crashed, c.output_timeout - c.period);
  EXPECT_EQ(fault, node::ArmFault::kStaleFeedback);
  EXPECT_LE(fault_at - crashed, 2 * c.period);
  EXPECT_EQ(bus->applied_torque(), Vec3::Zero());
}

TEST_F(BoardCrash, ARestartedBoardIsSeenAsRebootedAndStaysDisabled) {
  for (int k = 0; k < 5; ++k) {
    period();
  }
  bus->set_board_running(2, false);
  period();
  bus->set_board_running(2, true);
  for (int k = 0; k < 5; ++k) {
    period();
  }
  EXPECT_TRUE(bus->board_running(2));
  EXPECT_NE(bus->stats().fault, node::ArmFault::kNone);
  EXPECT_EQ(bus->applied_torque()(2), 0.0);  // a booted board is not enabled
}

}  // namespace
}  // namespace antsm::sil
