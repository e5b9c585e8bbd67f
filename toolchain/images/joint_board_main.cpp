// joint-board.elf (Cortex-M4F, QEMU mps2-an386): the joint board's composition root.
//
// The node (firmware/node/joint_board.hpp, single precision) on an in-image bus
// (hal/target/mailbox_bus.hpp) whose other end is a scripted CANopen master, since QEMU
// models no CAN controller; its joint is a single-inertia motor model integrated at the
// 10 kHz fast loop. A product build replaces the board's MailboxBus port by the chip's CAN
// driver and the model by the encoder and power-stage HAL (hal/joint_io.hpp); on_sample()
// runs in the current-loop interrupt, on_frame() from the CAN receive interrupt, on_tick()
// from a 1 ms timer.
//
// The script, checked frame by frame: boot-up message; NMT start; an SDO read of the
// encoder resolution 0x608F; the CiA 402 enable sequence (shutdown, switch on, enable
// operation) over the command RPDO; 200 periods of a 0.015 N m torque command with SYNC,
// each answered by a feedback TPDO, the joint accelerating in the commanded direction;
// then the commands stop and the watchdog must fault the drive with EMCY 0x8250 and take
// the torque off. Exit 0 only if every step held. It also reports the worst instruction
// counts (SysTick under QEMU's -icount shift=0) of a SYNC period's frame handling and of
// one fast-loop sample.
#include "board.hpp"
#include "firmware/node/joint_board.hpp"
#include "firmware/protocol/cob_id.hpp"
#include "firmware/protocol/emcy.hpp"
#include "firmware/protocol/joint_pdo.hpp"
#include "firmware/protocol/nmt.hpp"
#include "hal/target/mailbox_bus.hpp"

#include <cstdint>
#include <numbers>

namespace {

using namespace antsm;

constexpr std::uint8_t kMasterNode = 1;
constexpr std::uint8_t kJointNode = 0x11;
constexpr TimeNs kPeriod = 1'000'000;
constexpr std::uint32_t kCountsPerRev = 15000;

using Bus = hal::target::MailboxBus<2>;

// The joint: inertia J with viscous friction b, driven by the board's torque.
struct MotorJoint {
  static constexpr float kInertia = 2e-3F;  // kg m^2
  static constexpr float kViscous = 1e-3F;  // N m s / rad
  float q = 0.0F;
  float qd = 0.0F;
  float tau = 0.0F;
  std::int32_t encoder_counts() const {
    return static_cast<std::int32_t>(q * static_cast<float>(kCountsPerRev) /
                                     (2.0F * std::numbers::pi_v<float>));
  }
  void apply_torque(float t) { tau = t; }
  void advance(float dt) {
    qd += (tau - kViscous * qd) / kInertia * dt;
    q += qd * dt;
  }
};

// 15000 counts per revolution sampled at 10 kHz quantise a plain difference to 4.2 rad/s
// steps: the board low-passes it (0x2111, 5 ms).
node::JointBoardDefaults board_defaults() {
  node::JointBoardDefaults d;
  d.encoder_counts = kCountsPerRev;
  d.velocity_filter_us = 5000;
  return d;
}

Bus bus;           // NOLINT: static storage
MotorJoint joint;  // NOLINT
node::JointBoard<Bus::Port, MotorJoint> board_node(bus.port(1), joint, kJointNode,  // NOLINT
                                                   board_defaults());
Bus::Port& master = bus.port(0);  // NOLINT

struct Seen {
  // Instructions (SysTick under QEMU -icount shift=0): the SYNC period's frame handling
  // (the board's SYNC and command handlers and the scripted master's receive) and one
  // fast-loop sample.
  std::uint32_t worst_sync_instructions = 0;
  std::uint32_t worst_sample_instructions = 0;
  int bootups = 0;
  int feedbacks = 0;
  int sdo_responses = 0;
  std::uint32_t sdo_value = 0;
  std::uint16_t emcy_code = 0;
  protocol::JointFeedback last{};
};

// The wire, the board's handlers and the master's receive side for one time instant.
void exchange(TimeNs now, Seen& seen) {
  hal::Frame f;
  for (int round = 0; round < 4 && bus.deliver(now) > 0; ++round) {
    while (bus.port(1).receive(f)) {
      board_node.on_frame(f, now);
    }
    while (master.receive(f)) {
      const protocol::CobId c = protocol::classify(f);
      if (c.node != kJointNode) {
        continue;
      }
      if (c.kind == protocol::CobKind::kHeartbeat && f.dlc == 1 && f.data[0] == 0) {
        ++seen.bootups;
      } else if (const auto fb = protocol::decode_feedback(f, kJointNode)) {
        seen.last = *fb;
        ++seen.feedbacks;
      } else if (c.kind == protocol::CobKind::kSdoTx && f.dlc == 8) {
        ++seen.sdo_responses;
        seen.sdo_value = static_cast<std::uint32_t>(f.data[4]) |
                         (static_cast<std::uint32_t>(f.data[5]) << 8U) |
                         (static_cast<std::uint32_t>(f.data[6]) << 16U) |
                         (static_cast<std::uint32_t>(f.data[7]) << 24U);
      } else if (const auto e = protocol::decode_emcy(f)) {
        seen.emcy_code = e->code;
      }
    }
  }
}

// One 1 ms period: optional SYNC, optional command, ten fast-loop samples, the tick.
void period(TimeNs now, bool sync, const protocol::TorqueCommand* command, Seen& seen) {
  if (sync) {
    hal::Frame s;
    s.id = protocol::kCobSync;
    master.send(s);
  }
  if (command != nullptr) {
    master.send(protocol::command_frame(protocol::kCobRpdo1 + kMasterNode, *command));
  }
  const std::uint32_t t0 = board::systick_now();
  exchange(now, seen);
  const std::uint32_t t1 = board::systick_now();
  const std::uint32_t n = board::systick_elapsed(t0, t1) * board::kInstructionsPerSystickCount;
  seen.worst_sync_instructions =
      n > seen.worst_sync_instructions ? n : seen.worst_sync_instructions;
  for (int k = 1; k <= 10; ++k) {
    joint.advance(1e-4F);
    const std::uint32_t s0 = board::systick_now();
    board_node.on_sample(now + k * (kPeriod / 10));
    const std::uint32_t s1 = board::systick_now();
    const std::uint32_t m = board::systick_elapsed(s0, s1) * board::kInstructionsPerSystickCount;
    seen.worst_sample_instructions =
        m > seen.worst_sample_instructions ? m : seen.worst_sample_instructions;
  }
  board_node.on_tick(now + kPeriod - 1);
  exchange(now + kPeriod - 1, seen);
}

bool check(bool ok, const char* what) {
  board::write(ok ? "  ok   " : "  FAIL ");
  board::write(what);
  board::write("\n");
  return ok;
}

}  // namespace

int main() {
  board::systick_start();
  board::write("joint-board: CiA 402 joint node (single precision) against a scripted master\n");
  Seen seen;
  TimeNs now = 0;
  board_node.boot(now);
  exchange(now, seen);
  bool ok =
      check(seen.bootups == 1 && board_node.nmt_state() == protocol::NmtState::kPreOperational,
            "boot-up message, pre-operational");

  master.send(protocol::nmt_command_frame(protocol::NmtCommand::kStart, kJointNode));
  hal::Frame sdo;  // expedited upload of 0x608F sub 1
  sdo.id = protocol::kCobSdoRx + kJointNode;
  sdo.dlc = 8;
  sdo.data = {0x40, 0x8F, 0x60, 0x01, 0, 0, 0, 0};
  master.send(sdo);
  exchange(now, seen);
  ok =
      check(board_node.nmt_state() == protocol::NmtState::kOperational, "NMT start: operational") &&
      ok;
  ok = check(seen.sdo_responses == 1 && seen.sdo_value == kCountsPerRev,
             "SDO upload 0x608F:1 = 15000 counts per revolution") &&
       ok;

  protocol::TorqueCommand cmd;
  for (const std::uint16_t cw :
       {protocol::controlword::kShutdownCmd, protocol::controlword::kSwitchOnCmd,
        protocol::controlword::kEnableOperationCmd}) {
    cmd.controlword = cw;
    now += kPeriod;
    period(now, true, &cmd, seen);
  }
  ok = check(board_node.power_state() == protocol::PowerState::kOperationEnabled,
             "enable sequence: operation enabled") &&
       ok;

  cmd.torque_permille[0] = 50;  // of the 0.3 N m rated torque: 0.015 N m
  const int feedbacks_before = seen.feedbacks;
  for (int p = 0; p < 200; ++p) {
    now += kPeriod;
    period(now, true, &cmd, seen);
  }
  const float torque = board_node.applied_torque_nm();
  ok = check(seen.feedbacks - feedbacks_before == 200, "one feedback TPDO per SYNC (200)") && ok;
  ok = check(torque > 0.0149F && torque < 0.0151F, "applies the commanded 0.015 N m") && ok;
  ok = check(seen.last.position_counts > 0 && seen.last.velocity_mrad_s > 0,
             "the joint moves in the commanded direction (feedback)") &&
       ok;

  for (int p = 0; p < 10; ++p) {  // SYNC continues, the commands stop
    now += kPeriod;
    period(now, true, nullptr, seen);
  }
  ok = check(seen.emcy_code == protocol::emcy_code::kRpdoTimeout &&
                 board_node.power_state() == protocol::PowerState::kFault,
             "watchdog: EMCY 0x8250 and fault after the commands stop") &&
       ok;
  ok = check(board_node.counters().watchdog_expiries == 1 && board_node.applied_torque_nm() <= 0.0F,
             "watchdog reaction (0x2121 brake): no torque along the motion") &&
       ok;

  board::write("  ");
  board::write_uint(board_node.counters().syncs);
  board::write(" SYNCs, ");
  board::write_uint(board_node.counters().commands);
  board::write(" commands, ");
  board::write_uint(bus.frames());
  board::write(" frames; joint at ");
  board::write_fixed(static_cast<double>(joint.q), 3);
  board::write(" rad\n  instructions, worst: SYNC period frames ");
  board::write_uint(seen.worst_sync_instructions);
  board::write(", fast-loop sample ");
  board::write_uint(seen.worst_sample_instructions);
  board::write(" (QEMU -icount, +-40)\n  stack high-water ");
  board::write_uint(board::stack_high_water_bytes());
  board::write(" of ");
  board::write_uint(board::stack_reserved_bytes());
  board::write(" bytes\n");
  board::write(ok ? "joint-board: PASS\n" : "joint-board: FAIL\n");
  return ok ? 0 : 1;
}
