// One arm's CAN bus end to end: an arm controller and three joint boards over the loopback
// bus, at 1 kHz, with the nodes fed exactly as a composition feeds them.
#include "tests/support/arm_bus_rig.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <numbers>
#include <vector>

namespace antsm::node {
namespace {

using hal::loopback::Port;

// A joint-space PD towards a fixed posture: enough to check what reaches the motors.
struct HoldLaw {
  Vec3 target = Vec3(0.1, -0.2, 0.3);
  Vec3 step(const node::JointSample<3>& s) const {
    return (0.2 * (target - s.q) - 0.01 * s.qd).cwiseMax(-0.25).cwiseMin(0.25);
  }
};

constexpr TimeNs kMs = 1'000'000;
constexpr int kEnablePeriods = test::ArmBusRig::kEnablePeriods;

// The rig (tests/support/arm_bus_rig.hpp) closing its loop with HoldLaw.
class ArmBus : public ::testing::Test, public test::ArmBusRig {
 protected:
  HoldLaw law;
  Vec3 period() { return ArmBusRig::period(law); }
};

TEST_F(ArmBus, StartsTheBoardsEnablesThemAndClosesTheLoop) {
  for (int k = 0; k < kEnablePeriods; ++k) {
    period();
  }
  ASSERT_TRUE(arm->all_enabled());
  EXPECT_EQ(arm->fault(), ArmFault::kNone);
  for (const auto& b : boards) {
    EXPECT_EQ(b->nmt_state(), protocol::NmtState::kOperational);
    EXPECT_EQ(b->power_state(), protocol::PowerState::kOperationEnabled);
  }
  // Start-up bursts (boot-up, SYNC, three NMT starts) may find the 3 mailboxes busy; in
  // steady state no frame may be refused.
  const std::uint32_t tx_failures = arm->counters().tx_failures;
  const hal::loopback::BusStats enabled = bus.stats();  // the boot's SDO traffic is over
  joints[0].counts = 1500;                              // 0.628 rad
  period();
  const Vec3 tau = period();
  period();  // cyclic synchronous: a command takes effect at the next SYNC
  // What each motor applies is the law's torque, quantised to 1 per mille of its rating.
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_NEAR(joints[k].torque, tau(static_cast<int>(k)), 0.5e-3 * 0.30 + 1e-6) << k;
  }
  EXPECT_NEAR(arm->joint_angles()(0), 1500 * 2 * std::numbers::pi / 15000, 1e-12);
  EXPECT_EQ(arm->counters().overruns, 0U);
  EXPECT_EQ(arm->counters().tx_failures, tx_failures);  // none in steady state
  for (int k = 0; k < 200; ++k) {                       // two heartbeat periods of every node
    period();
  }
  // Bus load of the running arm: SYNC, one command and three feedback frames per ms (plus
  // heartbeats), between the nominal lengths (0.49) and the worst-case budget (0.5976).
  const double load = static_cast<double>(bus.stats().busy_ns - enabled.busy_ns) /
                      static_cast<double>(bus.stats().elapsed_ns - enabled.elapsed_ns);
  EXPECT_GT(load, 0.45);
  EXPECT_LT(load, 0.5976);
}

TEST_F(ArmBus, ASilentJointMeansStaleFeedbackZeroTorqueAndItsOwnWatchdog) {
  for (int k = 0; k < kEnablePeriods; ++k) {
    period();
  }
  ASSERT_TRUE(arm->all_enabled());
  alive[1] = false;  // the board stops hearing anything (and answering)
  Vec3 tau = period();
  EXPECT_EQ(arm->fault(), ArmFault::kStaleFeedback);
  EXPECT_EQ(tau, Vec3::Zero());
  for (int k = 0; k < 5; ++k) {
    tau = period();
  }
  EXPECT_EQ(tau, Vec3::Zero());
  EXPECT_EQ(joints[0].torque, 0.0F);
  EXPECT_EQ(joints[2].torque, 0.0F);
  EXPECT_GE(arm->counters().stale_steps, 1U);
}

TEST_F(ArmBus, AJointEmergencyStopsTheArmAndNamesTheCause) {
  for (int k = 0; k < kEnablePeriods; ++k) {
    period();
  }
  joints[2].counts = 7000;  // past the board's software limit
  period();
  period();
  EXPECT_EQ(arm->fault(), ArmFault::kJointEmergency);
  EXPECT_EQ(arm->last_emcy().code, protocol::emcy_code::kPositionLimit);
  EXPECT_EQ(arm->last_emcy().node, 0x13);
  const Vec3 tau = period();
  EXPECT_EQ(tau, Vec3::Zero());
}

// The arm controller as a CANopen device on its own bus: a tool on the bus sees its fault as
// EMCY and reads it, its history and its identity by SDO; the reset is EMCY 0x0000.
TEST_F(ArmBus, TheArmControllerReportsItsFaultByEmcyAndSdo) {
  Port& tool = bus.attach();
  std::vector<hal::Frame> seen;
  const auto run = [&](int periods) {
    for (int k = 0; k < periods; ++k) {
      period();
      hal::Frame f;
      while (tool.receive(f)) {
        seen.push_back(f);
      }
    }
  };
  const auto sdo_read = [&](std::uint16_t index, std::uint8_t sub) -> std::uint32_t {
    seen.clear();
    EXPECT_EQ(tool.send(protocol::SdoServer::upload_request(1, index, sub)),
              hal::SendResult::kQueued);
    run(2);
    for (const auto& f : seen) {
      if (f.id == protocol::kCobSdoTx + 1 && f.data[0] != 0x80) {
        return protocol::get_le(f.data, 4, 4);
      }
    }
    ADD_FAILURE() << "no SDO answer for 0x" << std::hex << index << ":" << +sub;
    return 0;
  };
  run(20);
  EXPECT_EQ(sdo_read(acod::kIdentity, 2), 0x414E5441U);
  EXPECT_EQ(sdo_read(acod::kArmFault, 0), 0U);
  seen.clear();
  joints[2].counts = 7000;  // past the board's software limit: the board's EMCY 0x8612
  run(3);
  ASSERT_EQ(arm->fault(), ArmFault::kJointEmergency);
  const hal::Frame* emcy = nullptr;
  for (const auto& f : seen) {
    if (f.id == protocol::kCobEmcy + 1) {
      emcy = &f;
    }
  }
  ASSERT_NE(emcy, nullptr) << "the arm controller's own EMCY";
  const auto e = protocol::decode_emcy(*emcy);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->code, 0xFF01);
  EXPECT_EQ(e->vendor[0], static_cast<std::uint8_t>(ArmFault::kJointEmergency));
  EXPECT_EQ(e->vendor[1], 0x13);  // the joint
  EXPECT_EQ(e->vendor[2] | (e->vendor[3] << 8), protocol::emcy_code::kPositionLimit);
  EXPECT_EQ(sdo_read(acod::kArmFault, 0), static_cast<std::uint32_t>(ArmFault::kJointEmergency));
  EXPECT_EQ(sdo_read(acod::kErrorRegister, 0), e->error_register);
  EXPECT_EQ(sdo_read(acod::kPreDefinedErrors, 0), 1U);
  EXPECT_EQ(sdo_read(acod::kPreDefinedErrors, 1), 0xFF01U);
  seen.clear();
  arm->reset();
  run(1);
  bool error_reset = false;
  for (const auto& f : seen) {
    if (const auto r = protocol::decode_emcy(f); r && r->node == 1) {
      error_reset =
          error_reset || (r->code == protocol::emcy_code::kErrorReset && r->error_register == 0);
    }
  }
  EXPECT_TRUE(error_reset);
}

TEST_F(ArmBus, ALostHeartbeatIsDetected) {
  for (int k = 0; k < kEnablePeriods; ++k) {
    period();
  }
  alive[0] = false;
  for (int k = 0; k < 300; ++k) {
    period();
  }
  EXPECT_NE(arm->fault(), ArmFault::kNone);  // stale feedback first, the heartbeat later
  // Reset the latched fault: the stale joint keeps the arm from running again.
  arm->reset();
  period();
  EXPECT_NE(arm->fault(), ArmFault::kNone);
}

// A board that dies while another node replays its last feedback frame (a stuck gateway, a
// babbling node, an attack): without the feedback's alive counter the arm would close its
// loop on a frozen angle until the heartbeat timeout (250 ms); with it, the repeated counter
// is not a new sample and the arm stops at the next period.
TEST_F(ArmBus, AReplayedFeedbackFrameIsStaleFeedbackAtTheNextPeriod) {
  for (int k = 0; k < kEnablePeriods; ++k) {
    period();
  }
  ASSERT_TRUE(arm->all_enabled());
  Port& replayer = bus.attach();  // now: its receive FIFO holds one period's frames
  hal::Frame f;
  hal::Frame last{};
  bool have = false;
  period();
  while (replayer.receive(f)) {
    if (f.id == 0x192) {
      last = f;
      have = true;
    }
  }
  ASSERT_TRUE(have);
  alive[1] = false;
  int periods = 0;
  while (arm->fault() == ArmFault::kNone && periods < 10) {
    arm->on_tick(now);
    for (std::size_t k = 0; k < 3; ++k) {
      if (alive[k]) {
        boards[k]->on_tick(now);
      }
    }
    deliver(now + 100'000);
    ASSERT_EQ(replayer.send(last), hal::SendResult::kQueued);
    deliver(now + 500'000);
    arm->control_step(law, now + 500'000);
    deliver(now + 800'000);
    while (replayer.receive(f)) {
    }
    now += kMs;
    ++periods;
  }
  EXPECT_EQ(arm->fault(), ArmFault::kStaleFeedback);
  EXPECT_EQ(periods, 1);
  EXPECT_GE(arm->counters().rejected_frames, 1U);
}

}  // namespace
}  // namespace antsm::node
