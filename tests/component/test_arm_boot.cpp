// The arm controller as a CiA 302 NMT master on the loopback bus: it identifies each joint
// board (0x1000, 0x1018), checks the ratings it scales by (0x6076, 0x608F), writes the
// boards' PDO configuration when told to, and refuses a board that does not match, with the
// values, in its EMCY, its 0x2006 record and boot_error().
#include "firmware/node/arm_controller.hpp"
#include "firmware/node/joint_board.hpp"
#include "hal/loopback/loopback_bus.hpp"
#include "sil/sim/node_bus.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <vector>

namespace antsm::node {
namespace arm_boot_test {

using hal::loopback::Port;

struct Joint {
  std::int32_t counts = 0;
  float torque = 0.0F;
  std::int32_t encoder_counts() const { return counts; }
  void apply_torque(float t) { torque = t; }
};

struct Idle {
  static Vec3 step(const JointSample<3>& /*s*/) { return Vec3::Zero(); }
};

class BoardBoot : public ::testing::Test {
 protected:
  hal::loopback::Bus bus;
  Port& master_port = bus.attach();
  std::array<Port*, 3> ports{&bus.attach(), &bus.attach(), &bus.attach()};
  std::array<Joint, 3> joints{};
  std::array<std::unique_ptr<JointBoard<Port, Joint>>, 3> boards;
  std::unique_ptr<ArmController<Port, 3>> arm;
  std::array<bool, 3> alive{true, true, true};
  std::vector<hal::Frame> wire;
  ArmControllerConfig<3> config;
  std::array<JointBoardDefaults, 3> factory{};  // what each board leaves the factory with
  TimeNs now = 0;
  Idle idle;

  BoardBoot() {
    config.joint_nodes = {0x11, 0x12, 0x13};
    config.rated_torque_nm = {0.30, 0.29, 0.20};
    config.counts_per_rev = {15000, 15000, 15000};
    for (std::size_t k = 0; k < 3; ++k) {
      factory[k].rated_torque_mnm =
          static_cast<std::uint32_t>(std::lround(config.rated_torque_nm[k] * 1e3));
    }
    bus.set_tap([this](const hal::Frame& f) { wire.push_back(f); });
  }

  void start() {
    arm = std::make_unique<ArmController<Port, 3>>(master_port, config);
    for (std::size_t k = 0; k < 3; ++k) {
      boards[k] = std::make_unique<JointBoard<Port, Joint>>(*ports[k], joints[k],
                                                            config.joint_nodes[k], factory[k]);
    }
    arm->boot(0);
    for (std::size_t k = 0; k < 3; ++k) {
      if (alive[k]) {  // a board not alive at the start is not powered
        boards[k]->boot(0);
      }
    }
  }

  void dispatch(TimeNs t) {
    hal::Frame f;
    while (master_port.receive(f)) {
      arm->on_frame(f, t);
    }
    for (std::size_t k = 0; k < 3; ++k) {
      while (ports[k]->receive(f)) {
        if (alive[k]) {
          boards[k]->on_frame(f, t);
        }
      }
    }
  }

  // One SYNC period, event by event as the SIL runs it: every frame delivered when it ends.
  void period() {
    const TimeNs deadline = now + config.period * 9 / 10;
    bus.advance(now);
    dispatch(now);
    arm->on_tick(now);
    for (std::size_t k = 0; k < 3; ++k) {
      if (alive[k]) {
        boards[k]->on_tick(now);
      }
    }
    TimeNs t = now;
    bool stepped = false;
    for (int e = 0; e < 256 && t < deadline; ++e) {
      bus.advance(t);
      dispatch(t);
      if (!stepped && arm->feedback_complete()) {
        arm->control_step(idle, t);
        stepped = true;
      }
      if (bus.idle()) {
        break;
      }
      t = std::max(t, bus.on_wire_until());
    }
    if (!stepped) {
      arm->control_step(idle, deadline);
    }
    now += config.period;
  }

  void periods(int n) {
    for (int k = 0; k < n; ++k) {
      period();
    }
  }

  std::uint32_t read(std::size_t k, std::uint16_t index, std::uint8_t sub) const {
    const protocol::OdEntry* e = boards[k]->dictionary().find(index, sub);
    return e != nullptr ? static_cast<std::uint32_t>(e->value) : 0xDEADBEEF;
  }
  std::uint32_t arm_read(std::uint16_t index, std::uint8_t sub) const {
    const protocol::OdEntry* e = arm->dictionary().find(index, sub);
    return e != nullptr ? static_cast<std::uint32_t>(e->value) : 0xDEADBEEF;
  }

  std::vector<protocol::Emergency> arm_emcys() const {
    std::vector<protocol::Emergency> out;
    for (const hal::Frame& f : wire) {
      if (f.id == protocol::kCobEmcy + config.node_id) {
        out.push_back(*protocol::decode_emcy(f));
      }
    }
    return out;
  }
};

TEST_F(BoardBoot, IdentifiesConfiguresAndStartsFactoryBoards) {
  config.configure_boards = true;
  config.board_rpdo_transmission = od::kTransmissionEventDriven;
  config.period = 2'000'000;  // 500 Hz: the boards leave the factory at 1 ms
  config.board_watchdog_periods = 5;
  config.board_heartbeat_ms = 50;
  start();
  periods(60);
  ASSERT_TRUE(arm->all_enabled()) << static_cast<int>(arm->fault());
  EXPECT_EQ(arm->fault(), ArmFault::kNone);
  EXPECT_EQ(arm->boot_error().node, 0);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(boards[k]->nmt_state(), protocol::NmtState::kOperational);
    EXPECT_EQ(read(k, od::kCommandSlot, 0), k) << k;  // the factory had slot 0 everywhere
    EXPECT_EQ(read(k, od::kRpdo1Communication, 1), 0x201U);
    EXPECT_EQ(read(k, od::kRpdo1Communication, 2), od::kTransmissionEventDriven);
    EXPECT_EQ(read(k, od::kRpdo1Mapping, 0), kRpdo1MappedObjects);
    EXPECT_EQ(read(k, od::kCyclePeriod, 0), 2000U);
    EXPECT_EQ(read(k, od::kWatchdogPeriods, 0), 5U);
    EXPECT_EQ(read(k, od::kRpdo1Communication, 5), 12U);  // (5 + 1) x 2 ms
    EXPECT_EQ(read(k, od::kProducerHeartbeat, 0), 50U);
    EXPECT_EQ(boards[k]->counters().rejected_commands, 0U);
  }
  // Each board was read before it was started: its NMT start follows its last SDO answer.
  for (std::size_t k = 0; k < 3; ++k) {
    const std::uint32_t answer = protocol::kCobSdoTx + config.joint_nodes[k];
    std::size_t last_answer = 0;
    std::size_t start_cmd = 0;
    for (std::size_t i = 0; i < wire.size(); ++i) {
      if (wire[i].id == answer) {
        last_answer = i;
      }
      if (wire[i].id == protocol::kCobNmt && wire[i].data[0] == 0x01 &&
          wire[i].data[1] == config.joint_nodes[k] && start_cmd == 0) {
        start_cmd = i;
      }
    }
    EXPECT_GT(last_answer, 0U);
    EXPECT_GT(start_cmd, last_answer) << k;
  }
}

TEST_F(BoardBoot, ABoardWithAnotherProductCodeIsRefusedWithTheValues) {
  factory[1].product_code = 0x12345678;
  start();
  periods(40);
  EXPECT_FALSE(arm->all_enabled());
  EXPECT_EQ(arm->fault(), ArmFault::kBoardBoot);
  const BootError& e = arm->boot_error();
  EXPECT_EQ(e.node, 0x12);
  EXPECT_EQ(e.code, BootErrorCode::kProductCode);
  EXPECT_EQ(e.index, od::kIdentity);
  EXPECT_EQ(e.sub, 2);
  EXPECT_EQ(e.read, 0x12345678U);
  EXPECT_EQ(e.expected, JointBoardDefaults{}.product_code);
  EXPECT_EQ(boards[1]->nmt_state(), protocol::NmtState::kPreOperational);  // never started
  EXPECT_EQ(arm->board_state(1), BoardBootState::kFailed);
  // The controller's record of it, as a master reads it over SDO.
  EXPECT_EQ(arm_read(acod::kBootError, 1), 0x12U);
  EXPECT_EQ(arm_read(acod::kBootError, 2), static_cast<std::uint32_t>('M'));
  EXPECT_EQ(arm_read(acod::kBootError, 3), 0x10180200U);
  EXPECT_EQ(arm_read(acod::kBootError, 4), JointBoardDefaults{}.product_code);
  EXPECT_EQ(arm_read(acod::kBootError, 5), 0x12345678U);
  const auto emcys = arm_emcys();
  ASSERT_EQ(emcys.size(), 1U);
  EXPECT_EQ(emcys[0].code, 0xFF03);
  EXPECT_EQ(emcys[0].vendor[0], static_cast<std::uint8_t>(ArmFault::kBoardBoot));
  EXPECT_EQ(emcys[0].vendor[1], 0x12);
  EXPECT_EQ(emcys[0].vendor[2], 'M');
  // The other boards were started, but no SYNC and no command PDO ever went out.
  EXPECT_EQ(arm->board_state(0), BoardBootState::kStarted);
  EXPECT_EQ(arm->board_state(2), BoardBootState::kStarted);
  for (const hal::Frame& f : wire) {
    EXPECT_NE(f.id, arm->command_cob_id());
    EXPECT_NE(f.id, protocol::kCobSync);
  }
}

TEST_F(BoardBoot, TheDeviceTypeIsChecked) {
  config.board_identity[0].device_type = 0x00010192;  // another profile's device
  start();
  periods(30);
  EXPECT_EQ(arm->boot_error().node, 0x11);
  EXPECT_EQ(arm->boot_error().code, BootErrorCode::kDeviceType);
  EXPECT_EQ(arm->boot_error().index, od::kDeviceType);
  EXPECT_EQ(arm->boot_error().expected, 0x00010192U);
  EXPECT_EQ(arm->boot_error().read, od::kDeviceTypeServoDrive);
}

TEST_F(BoardBoot, TheRatingsAreCheckedAndAnExpectedZeroIsNotCompared) {
  config.board_identity[2].product_code = 0;  // not compared
  factory[2].product_code = 0x0BADC0DE;
  factory[1].rated_torque_mnm = 250;  // the arm thinks 0.29 N m: per mille would be wrong
  start();
  periods(30);
  EXPECT_EQ(arm->boot_error().node, 0x12);
  EXPECT_EQ(arm->boot_error().code, BootErrorCode::kRating);
  EXPECT_EQ(arm->boot_error().index, od::kRatedTorque);
  EXPECT_EQ(arm->boot_error().expected, 290U);
  EXPECT_EQ(arm->boot_error().read, 250U);
  EXPECT_EQ(arm->board_state(2), BoardBootState::kStarted);  // any product code will do
}

TEST_F(BoardBoot, ASilentBoardIsErrorBAfterTheSdoTimeout) {
  start();
  // Board 3 sent its boot-up and is silent from then on.
  alive[2] = false;
  for (int k = 0; k < 200 && arm->fault() == ArmFault::kNone; ++k) {
    period();
  }
  EXPECT_EQ(arm->boot_error().node, 0x13);
  EXPECT_EQ(arm->boot_error().code, BootErrorCode::kNoResponse);
  EXPECT_EQ(arm->boot_error().abort_code, protocol::sdo_abort::kTimeout);
  EXPECT_EQ(arm->board_state(0), BoardBootState::kStarted);
  EXPECT_EQ(arm->board_state(1), BoardBootState::kStarted);
}

TEST_F(BoardBoot, AConfigurationTheBoardRefusesIsErrorJWithItsAbortCode) {
  config.configure_boards = true;
  config.board_watchdog_periods = 0;  // an event timer of one period: the boards refuse it
  start();
  periods(30);
  EXPECT_EQ(arm->boot_error().node, 0x11);
  EXPECT_EQ(arm->boot_error().code, BootErrorCode::kConfiguration);
  EXPECT_EQ(arm->boot_error().index, od::kRpdo1Communication);
  EXPECT_EQ(arm->boot_error().sub, 5);
  EXPECT_EQ(arm->boot_error().abort_code, protocol::sdo_abort::kValueTooLow);
}

TEST_F(BoardBoot, ABoardRunningUnbootedIsResetAndARebootedOneBootsAgainAfterReset) {
  start();
  periods(30);
  ASSERT_TRUE(arm->all_enabled());
  // The controller restarts while its boards keep running: it resets each one's
  // communication and boots it again before anything is enabled.
  wire.clear();
  arm->boot(now);
  periods(400);
  for (const std::uint8_t node : config.joint_nodes) {
    EXPECT_TRUE(std::ranges::any_of(wire,
                                    [node](const hal::Frame& f) {
                                      return f.id == protocol::kCobNmt && f.data[0] == 0x82 &&
                                             f.data[1] == node;
                                    }))
        << "no reset communication of node " << int{node};
  }
  EXPECT_TRUE(arm->all_enabled());
  EXPECT_EQ(arm->fault(), ArmFault::kNone);
  // A board that is power-cycled (a new board object: its factory set-up, slot 0) is a
  // fault; it is identified and configured again at once, and enabled after reset().
  boards[1] = std::make_unique<JointBoard<Port, Joint>>(*ports[1], joints[1], config.joint_nodes[1],
                                                        factory[1]);
  const std::size_t before = wire.size();
  boards[1]->boot(now);
  periods(5);
  EXPECT_EQ(arm->fault(), ArmFault::kJointRebooted);
  periods(50);
  EXPECT_EQ(read(1, od::kCommandSlot, 0), 1U);  // written again
  EXPECT_TRUE(std::ranges::any_of(wire.begin() + static_cast<std::ptrdiff_t>(before), wire.end(),
                                  [](const hal::Frame& f) { return f.id == 0x592U; }));
  arm->reset();
  periods(300);
  EXPECT_EQ(arm->fault(), ArmFault::kNone);
  EXPECT_TRUE(arm->all_enabled());
  EXPECT_EQ(boards[1]->nmt_state(), protocol::NmtState::kOperational);
}

TEST_F(BoardBoot, ABoardStartedByAnotherToolWhileBootingIsResetFirst) {
  start();
  periods(1);
  ASSERT_EQ(arm->board_state(1), BoardBootState::kBooting);
  // A tool starts node 0x12 in the middle of its boot, and the controller hears it running.
  boards[1]->on_frame(protocol::nmt_command_frame(protocol::NmtCommand::kStart, 0x12), now);
  arm->on_frame(protocol::heartbeat_frame(0x12, protocol::NmtState::kOperational), now);
  EXPECT_EQ(arm->board_state(1), BoardBootState::kWaiting);  // back to its boot-up
  periods(250);
  EXPECT_TRUE(std::ranges::any_of(wire, [](const hal::Frame& f) {
    return f.id == protocol::kCobNmt && f.data[0] == 0x82 && f.data[1] == 0x12;
  }));
  EXPECT_TRUE(arm->all_enabled());
  EXPECT_EQ(read(1, od::kCommandSlot, 0), 1U);
}

TEST_F(BoardBoot, ABoardNeverHeardIsErrorBAfterTheBootTime) {
  config.boot_time_ms = 100;
  alive[2] = false;  // board 0x13 is not powered: no boot-up, no heartbeat
  start();
  periods(100);
  EXPECT_EQ(arm->fault(), ArmFault::kNone);
  periods(3);
  EXPECT_EQ(arm->fault(), ArmFault::kBoardBoot);
  EXPECT_EQ(arm->boot_error().node, 0x13);
  EXPECT_EQ(arm->boot_error().code, BootErrorCode::kNoResponse);
  EXPECT_EQ(arm->boot_error().index, od::kDeviceType);
  EXPECT_EQ(arm->boot_error().abort_code, protocol::sdo_abort::kTimeout);
  EXPECT_EQ(arm->board_state(0), BoardBootState::kStarted);
}

TEST_F(BoardBoot, WithoutConfigurationEachBoardMustAlreadyCarryItsSlot) {
  config.configure_boards = false;
  factory[0].slot = 0;
  factory[1].slot = 0;  // would apply joint 1's torque
  factory[2].slot = 2;
  start();
  periods(30);
  EXPECT_EQ(arm->fault(), ArmFault::kBoardBoot);
  EXPECT_EQ(arm->boot_error().node, 0x12);
  EXPECT_EQ(arm->boot_error().code, BootErrorCode::kConfiguration);
  EXPECT_EQ(arm->boot_error().index, od::kCommandSlot);
  EXPECT_EQ(arm->boot_error().expected, 1U);
  EXPECT_EQ(arm->boot_error().read, 0U);
  EXPECT_EQ(arm->board_state(0), BoardBootState::kStarted);
  EXPECT_EQ(arm->board_state(2), BoardBootState::kStarted);
}

TEST_F(BoardBoot, AJointNodeIdTwiceStartsNoBoard) {
  config.joint_nodes = {0x11, 0x12, 0x11};
  start();
  periods(30);
  EXPECT_EQ(arm->fault(), ArmFault::kBoardBoot);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_NE(boards[k]->nmt_state(), protocol::NmtState::kOperational);
  }
}

// 0x1029:01 on a communication error (here a board that falls silent: stale feedback).
std::size_t first_index(const std::vector<hal::Frame>& w, std::uint32_t id) {
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (w[i].id == id) {
      return i;
    }
  }
  return w.size();
}
std::size_t count_after(const std::vector<hal::Frame>& w, std::size_t from, std::uint32_t id) {
  std::size_t n = 0;
  for (std::size_t i = from; i < w.size(); ++i) {
    n += w[i].id == id ? 1U : 0U;
  }
  return n;
}
// After the fault's EMCY: exactly one more command PDO, zero torques and the quick stop.
void expect_one_quick_stop(const std::vector<hal::Frame>& w, std::size_t from, std::uint32_t id) {
  EXPECT_EQ(count_after(w, from, id), 1U);
  for (std::size_t i = from; i < w.size(); ++i) {
    if (w[i].id == id) {
      // Bits 12-15 are the alive counter (firmware/node/command_freshness.hpp).
      EXPECT_EQ(protocol::get_le(w[i].data, 6, 2) & ~std::uint64_t{node::kAliveMask},
                protocol::controlword::kQuickStopCmd);
      EXPECT_EQ(protocol::get_le(w[i].data, 0, 4), 0U);
      EXPECT_EQ(protocol::get_le(w[i].data, 4, 2), 0U);
    }
  }
}
bool heartbeats_after_are(const std::vector<hal::Frame>& w, std::size_t from, std::uint8_t state) {
  std::size_t n = 0;
  for (std::size_t i = from; i < w.size(); ++i) {
    if (w[i].id == protocol::kCobHeartbeat + 1) {
      ++n;
      if (w[i].data[0] != state) {
        return false;
      }
    }
  }
  return n >= 2;
}

TEST_F(BoardBoot, OnACommunicationErrorPreOperationalStopsTheCommandsNotSync) {
  config.communication_error = od::kErrorToPreOperational;
  start();
  periods(60);
  ASSERT_TRUE(arm->all_enabled());
  alive[1] = false;  // board 0x12 hears and answers nothing from now on
  periods(250);
  EXPECT_EQ(arm->fault(), ArmFault::kStaleFeedback);
  const std::size_t emcy = first_index(wire, protocol::kCobEmcy + 1);
  ASSERT_LT(emcy, wire.size());
  expect_one_quick_stop(wire, emcy, arm->command_cob_id());  // then the boards' watchdogs act
  EXPECT_GT(count_after(wire, emcy, protocol::kCobSync), 200U);
  EXPECT_TRUE(heartbeats_after_are(wire, emcy, 0x7F));
  arm->on_frame(protocol::SdoServer::upload_request(1, 0x1029, 1), now);  // still answered
  periods(1);
  EXPECT_EQ(count_after(wire, emcy, protocol::kCobSdoTx + 1), 1U);
  alive[1] = true;
  periods(150);  // its heartbeat is heard again (a lost one would latch again at once)
  arm->reset();
  const std::size_t after_reset = wire.size();
  periods(250);
  EXPECT_TRUE(heartbeats_after_are(wire, after_reset, 0x05));
  EXPECT_GT(count_after(wire, after_reset, arm->command_cob_id()), 200U);
}

TEST_F(BoardBoot, OnACommunicationErrorStoppedLeavesOnlyTheHeartbeat) {
  config.communication_error = od::kErrorToStopped;
  start();
  periods(60);
  ASSERT_TRUE(arm->all_enabled());
  alive[1] = false;
  periods(250);
  EXPECT_EQ(arm->fault(), ArmFault::kStaleFeedback);
  const std::size_t emcy = first_index(wire, protocol::kCobEmcy + 1);
  ASSERT_LT(emcy, wire.size());
  expect_one_quick_stop(wire, emcy, arm->command_cob_id());
  EXPECT_EQ(count_after(wire, emcy + 1, protocol::kCobSync), 0U);
  EXPECT_TRUE(heartbeats_after_are(wire, emcy, 0x04));
  arm->on_frame(protocol::SdoServer::upload_request(1, 0x1000, 0), now);  // no SDO in stopped
  periods(1);
  EXPECT_EQ(count_after(wire, emcy, protocol::kCobSdoTx + 1), 0U);
  alive[1] = true;
  periods(150);  // its heartbeat is heard again (a lost one would latch again at once)
  arm->reset();
  const std::size_t after_reset = wire.size();
  periods(250);
  EXPECT_TRUE(heartbeats_after_are(wire, after_reset, 0x05));
  EXPECT_GT(count_after(wire, after_reset, protocol::kCobSync), 200U);
}

TEST(ArmErrorBehaviour, OnlyCommunicationFaultsChangeTheState) {
  using protocol::NmtCommand;
  using protocol::NmtState;
  EXPECT_EQ(error_behaviour(ArmFault::kHeartbeatLost, 0, NmtState::kOperational),
            NmtCommand::kEnterPreOperational);
  EXPECT_EQ(error_behaviour(ArmFault::kJointRebooted, 2, NmtState::kOperational),
            NmtCommand::kStop);
  EXPECT_EQ(error_behaviour(ArmFault::kStaleFeedback, 2, NmtState::kPreOperational),
            NmtCommand::kStop);
  EXPECT_FALSE(
      error_behaviour(ArmFault::kStaleFeedback, 0, NmtState::kStopped));  // not from stopped
  EXPECT_FALSE(error_behaviour(ArmFault::kStaleFeedback, 1, NmtState::kOperational));
  EXPECT_FALSE(error_behaviour(ArmFault::kJointEmergency, 2, NmtState::kOperational));
  EXPECT_FALSE(error_behaviour(ArmFault::kNonFiniteCommand, 0, NmtState::kOperational));
  EXPECT_FALSE(error_behaviour(ArmFault::kBoardBoot, 2, NmtState::kOperational));
}

TEST(BoardBootReport, TheSilNamesTheBoardTheObjectAndBothValues) {
  EXPECT_EQ(sil::describe(BootError{}), "");
  EXPECT_EQ(sil::describe(
                BootError{0x12, BootErrorCode::kProductCode, 0x1018, 2, 0x414E5453, 0x12345678, 0}),
            "; board 0x12, CiA 302-2 error M at 0x1018:02: read 0x12345678, expected 0x414E5453");
  EXPECT_EQ(sil::describe(BootError{0x13, BootErrorCode::kNoResponse, 0x1000, 0, 0x00020192, 0,
                                    protocol::sdo_abort::kTimeout}),
            "; board 0x13, CiA 302-2 error B at 0x1000:00: SDO abort 0x05040000");
}

}  // namespace arm_boot_test
}  // namespace antsm::node
