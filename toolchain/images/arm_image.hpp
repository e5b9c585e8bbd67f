// What every arm-controller image (Cortex-M7, QEMU mps2-an500) shares, whatever law role it
// runs (arm_controller_<role>.cpp): the arm controller node (firmware/node/arm_controller.hpp)
// as the CANopen master of its arm's bus, with the role as its law.
//
// QEMU models no CAN controller and no network, so each image carries its own far side as a
// power-on self-test: the three joint-board nodes of the arm (firmware/node/joint_board.hpp,
// the same code as joint-board.elf) on an in-image bus (hal/target/mailbox_bus.hpp), their
// joints driven by a rigid-body Omni integrated at 10 kHz with the external force the role's
// world puts on the end effector (the operator, the environment, a held object), and the
// role's peers as encoded agent packets into the role's inbox. A product build replaces the
// MailboxBus port of the controller by the chip's CAN driver, the synthesised packets by the
// network interface, and calls period() from the 1 kHz timer interrupt; the self-test side
// goes away.
//
// The run: boot, NMT start and the CiA 402 enable sequence, then kPeriods control periods. It
// reports over semihosting and exits 0 only if the boards were enabled, no fault was latched,
// every period ran the role on fresh feedback, every torque was finite and the role's own
// criterion held (Test::passed). Each control period's instruction count (SysTick under
// -icount shift=0) is reported: the role's inbound packets, the node's control step with the
// role, its outbound packets; and, where the hardware has one, the DWT cycle count.
//
// Test (one per role) provides: kName; q0(); role(); peers(now, plant) (this period's packets
// of its peers, encoded, untimed); receive() (they and the sensor values into the role, timed);
// publish(now) (the role's outgoing packets, encoded);
// force(plant) (the task-space force on the end effector, base axes); started(plant) (once,
// when the boards are enabled); passed(plant) (its criteria, each printed by check()).
#pragma once

#include "board.hpp"
#include "firmware/model/joint_dynamics.hpp"
#include "firmware/model/phantom_omni.hpp"
#include "firmware/node/arm_controller.hpp"
#include "firmware/node/joint_board.hpp"
#include "firmware/protocol/agent_inbox.hpp"
#include "firmware/protocol/agent_messages.hpp"
#include "hal/target/mailbox_bus.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <span>

namespace antsm::image {

inline constexpr int kJoints = 3;
inline constexpr std::uint8_t kArmNode = 1;
inline constexpr std::uint8_t kFirstJointNode = 0x11;
inline constexpr TimeNs kPeriod = 1'000'000;
inline constexpr int kBootPeriods = 100;
inline constexpr int kPeriods = 3000;                    // 3 s of control
inline constexpr TimeNs kLawOffset = 200'000;            // the law runs 0.2 ms into the period
inline constexpr double kCountsPerRev = 16'777'216.0;    // 24-bit absolute encoders (0x608F)
inline constexpr double kRatedTorqueNm = 1.0;            // 0x6076 of the boards
inline constexpr std::int32_t kLimitCounts = 6'710'886;  // software limits 0x607D: +-144 deg

using Bus = hal::target::MailboxBus<1 + kJoints>;
using Port = Bus::Port;

// The self-test plant: a rigid Omni with viscous joint friction and a task-space force on its
// end effector, whose joints the boards read and drive.
struct Plant {
  static constexpr double kViscousNms = 0.005;  // N m s / rad
  model::PhantomOmni arm{};
  Vec3 q = Vec3::Zero();
  Vec3 qd = Vec3::Zero();
  Vec3 tau = Vec3::Zero();
  Vec3 force = Vec3::Zero();  // on the end effector, base axes, N

  Vec3 position() const { return arm.forward_kinematics(q).p; }
  // Semi-implicit Euler at 10 kHz; fast_loop(t) runs after each sub-step (the boards'
  // encoder sampling).
  template <typename F>
  void advance(TimeNs start, F&& fast_loop) {
    constexpr int kSub = 10;
    constexpr double h = 1e-3 / kSub;
    for (int k = 1; k <= kSub; ++k) {
      const Vec3 external = arm.geometric_jacobian(q).topRows<3>().transpose() * force;
      qd += model::forward_dynamics(arm, q, qd, Vec3(tau + external - kViscousNms * qd)) * h;
      q += qd * h;
      fast_loop(start + k * (kPeriod / kSub));
    }
  }
};

struct PlantJoint {
  Plant* plant = nullptr;
  int index = 0;
  std::int32_t encoder_counts() const {
    return static_cast<std::int32_t>(
        std::lround(plant->q(index) * kCountsPerRev / (2.0 * std::numbers::pi)));
  }
  void apply_torque(float tau) { plant->tau(index) = static_cast<double>(tau); }
};

using Board = node::JointBoard<Port, PlantJoint>;
using Arm = node::ArmController<Port, kJoints>;

inline node::ArmControllerConfig<kJoints> arm_config() {
  node::ArmControllerConfig<kJoints> c;
  c.node_id = kArmNode;
  c.period = kPeriod;
  for (std::size_t k = 0; k < kJoints; ++k) {
    c.joint_nodes[k] = static_cast<std::uint8_t>(kFirstJointNode + k);
    c.rated_torque_nm[k] = kRatedTorqueNm;
    c.counts_per_rev[k] = kCountsPerRev;
  }
  c.board_rpdo_transmission = node::od::kTransmissionEventDriven;  // written at boot
  return c;
}

inline node::JointBoardDefaults board_defaults() {
  // The PDOs and the period are the arm controller's to write at boot (CiA 302): only the
  // ratings and limits are built into the board.
  node::JointBoardDefaults d;
  d.rated_torque_mnm = static_cast<std::uint32_t>(kRatedTorqueNm * 1e3);
  d.encoder_counts = static_cast<std::uint32_t>(kCountsPerRev);
  d.position_min = -kLimitCounts;
  d.position_max = kLimitCounts;
  d.rating.peak_torque_mnm = d.rated_torque_mnm;  // 0x6072 at its default, 1000 per mille
  d.velocity_filter_us = 2000;                    // 0x2111: 2 ms low-pass on the 10 kHz differences
  return d;
}

// The self-test images' link key. A product build loads each directed link's own key from
// its provisioning store (the key file of `antsm keygen`); these images use one fixed key so
// that their bytes and timings are reproducible. The MAC is the firmware's portable BLAKE2b
// (libsodium has no Cortex-M build).
inline constexpr protocol::LinkKey kSelfTestKey = {
    0x61, 0x6E, 0x74, 0x73, 0x6D, 0x2D, 0x73, 0x65, 0x6C, 0x66, 0x2D, 0x74, 0x65, 0x73, 0x74, 0x2D,
    0x6B, 0x65, 0x79, 0x2D, 0x6E, 0x6F, 0x74, 0x2D, 0x73, 0x65, 0x63, 0x72, 0x65, 0x74, 0x21, 0x21};
inline protocol::LinkAuth self_test_auth() {
  return protocol::LinkAuth{kSelfTestKey, &protocol::portable_mac, true};
}

// A peer's packet: encoded and signed before the period as it would arrive from the network
// (the far side's work, not timed), authenticated and handed to the role's inbox inside the
// period (the arm controller's, timed). self: this arm controller's agent index.
template <typename Inbox>
class Arrival {
 public:
  Arrival(Inbox& inbox, std::uint8_t self) : inbox_(&inbox), self_(self) {
    protocol::InboxPolicy p;
    p.auth = self_test_auth();
    p.receiver = self;
    inbox.set_policy(p);
  }
  // sent: the peer's stamp; now: when it arrives (this period).
  template <protocol::AgentMessage M>
  void encode(protocol::AgentOutbox& peer, TimeNs sent, const M& m, TimeNs now) {
    size_ = peer.encode(sent, m, protocol::OutLink{self_, self_test_auth()}, bytes_);
    now_ = now;
  }
  void deliver() { inbox_->accept(std::span<const std::uint8_t>(bytes_.data(), size_), now_); }

 private:
  Inbox* inbox_;
  std::array<std::uint8_t, protocol::kAgentPacketMaxBytes> bytes_{};
  std::size_t size_ = 0;
  TimeNs now_ = 0;
  std::uint8_t self_ = 0;
};

// A message of the role, encoded and signed as it would leave for the network (the bytes are
// the check); to: the receiving agent's index.
template <protocol::AgentMessage M>
bool publish(protocol::AgentOutbox& self, TimeNs now, const M& m, std::uint8_t to) {
  std::array<std::uint8_t, protocol::kAgentPacketMaxBytes> packet{};
  return self.encode(now, m, protocol::OutLink{to, self_test_auth()}, packet) ==
         protocol::kPacketBytes<M>;
}

struct StepTiming {
  std::uint32_t worst_instructions = 0;
  std::uint64_t total_instructions = 0;
  std::uint32_t worst_cycles = 0;  // DWT, 0 where unavailable
  std::uint32_t steps = 0;
  // The three parts' worst: packets in, the node's control step with the role, packets out.
  std::array<std::uint32_t, 3> worst_parts{};
};

inline bool check(bool ok, const char* what) {
  board::write(ok ? "  ok   " : "  FAIL ");
  board::write(what);
  board::write("\n");
  return ok;
}

template <typename Test>
class ArmImage {
 public:
  int run();

 private:
  void dispatch(TimeNs now);
  Vec3 period(TimeNs now, bool dwt, StepTiming& t);
  void report(int enabled_at, std::uint32_t steps, const StepTiming& timing, bool dwt) const;

  Test test_{};
  Plant plant_{};
  Bus bus_{};
  Arm arm_{bus_.port(0), arm_config()};
  std::array<PlantJoint, kJoints> joints_{{{&plant_, 0}, {&plant_, 1}, {&plant_, 2}}};
  std::array<Board, kJoints> boards_{
      {{bus_.port(1), joints_[0], kFirstJointNode, board_defaults()},
       {bus_.port(2), joints_[1], kFirstJointNode + 1, board_defaults()},
       {bus_.port(3), joints_[2], kFirstJointNode + 2, board_defaults()}}};
  bool published_ = true;
};

template <typename Test>
void ArmImage<Test>::dispatch(TimeNs now) {
  hal::Frame f;
  for (int round = 0; round < 4 && bus_.deliver(now) > 0; ++round) {
    while (bus_.port(0).receive(f)) {
      arm_.on_frame(f, now);
    }
    for (std::size_t k = 0; k < kJoints; ++k) {
      while (bus_.port(k + 1).receive(f)) {
        boards_[k].on_frame(f, now);
      }
    }
  }
}

// One 1 kHz period: SYNC, the boards' feedback; the role's packets in, the control step and
// the command PDO, the role's packets out (timed together); the plant.
template <typename Test>
Vec3 ArmImage<Test>::period(TimeNs now, bool dwt, StepTiming& t) {
  arm_.on_tick(now);
  for (Board& b : boards_) {
    b.on_tick(now);
  }
  dispatch(now);
  const TimeNs at = now + kLawOffset;
  test_.peers(at, plant_);
  const std::uint32_t c0 = dwt ? board::dwt_cycles() : 0;
  const std::uint32_t s0 = board::systick_now();
  test_.receive();
  const std::uint32_t s_in = board::systick_now();
  const Vec3 tau = arm_.control_step(test_.role(), at);
  const std::uint32_t s_step = board::systick_now();
  published_ = test_.publish(at) && published_;
  const std::uint32_t s1 = board::systick_now();
  const std::uint32_t c1 = dwt ? board::dwt_cycles() : 0;
  dispatch(at);
  const auto instructions = [](std::uint32_t a, std::uint32_t b) {
    return board::systick_elapsed(a, b) * board::kInstructionsPerSystickCount;
  };
  const std::array<std::uint32_t, 3> parts{instructions(s0, s_in), instructions(s_in, s_step),
                                           instructions(s_step, s1)};
  for (std::size_t k = 0; k < parts.size(); ++k) {
    t.worst_parts[k] = parts[k] > t.worst_parts[k] ? parts[k] : t.worst_parts[k];
  }
  const std::uint32_t n = instructions(s0, s1);
  t.worst_instructions = n > t.worst_instructions ? n : t.worst_instructions;
  t.worst_cycles = c1 - c0 > t.worst_cycles ? c1 - c0 : t.worst_cycles;
  t.total_instructions += n;
  ++t.steps;
  plant_.force = test_.force(plant_);
  plant_.advance(now, [this](TimeNs sample_at) {
    for (Board& b : boards_) {
      b.on_sample(sample_at);
    }
  });
  return tau;
}

template <typename Test>
void ArmImage<Test>::report(int enabled_at, std::uint32_t steps, const StepTiming& timing,
                            bool dwt) const {
  const node::ArmControllerCounters& c = arm_.counters();
  board::write("  boards enabled after ");
  board::write_int(enabled_at);
  board::write(" periods; ");
  board::write_uint(steps);
  board::write(" control steps, ");
  board::write_uint(c.stale_steps);
  board::write(" stale, ");
  board::write_uint(c.tx_failures);
  board::write(" tx failures, ");
  board::write_uint(bus_.frames());
  board::write(" frames\n  control period (packets in, node + role, packets out): worst ");
  board::write_uint(timing.worst_instructions);
  board::write(" instructions, mean ");
  board::write_uint(timing.total_instructions / timing.steps);
  board::write(" (worst parts: in ");
  board::write_uint(timing.worst_parts[0]);
  board::write(", step ");
  board::write_uint(timing.worst_parts[1]);
  board::write(", out ");
  board::write_uint(timing.worst_parts[2]);
  board::write(")");
  board::write(dwt ? "; DWT worst cycles " : "; DWT cycle counter: not available (QEMU)\n");
  if (dwt) {
    board::write_uint(timing.worst_cycles);
    board::write("\n");
  }
  board::write("  stack high-water ");
  board::write_uint(board::stack_high_water_bytes());
  board::write(" of ");
  board::write_uint(board::stack_reserved_bytes());
  board::write(" bytes\n");
}

template <typename Test>
int ArmImage<Test>::run() {
  board::systick_start();
  const bool dwt = board::dwt_start();
  board::write("arm-controller (");
  board::write(Test::kName);
  board::write("): CAN master of 3 joint boards (self-test bus)\n");
  plant_.q = test_.q0();
  arm_.boot(0);
  for (Board& b : boards_) {
    b.boot(0);
  }
  dispatch(0);
  StepTiming boot_timing;
  int enabled_at = -1;
  TimeNs now = 0;
  for (int p = 1; p <= kBootPeriods && enabled_at < 0; ++p) {
    now = static_cast<TimeNs>(p) * kPeriod;
    period(now, dwt, boot_timing);
    enabled_at = arm_.all_enabled() ? p : -1;
  }
  test_.started(plant_);
  StepTiming timing;
  bool finite = true;
  const std::uint32_t steps_before = arm_.counters().control_steps;
  const std::uint32_t stale_before = arm_.counters().stale_steps;  // the boot's
  for (int p = 0; p < kPeriods; ++p) {
    now += kPeriod;
    finite = period(now, dwt, timing).allFinite() && finite;
  }
  const std::uint32_t steps = arm_.counters().control_steps - steps_before;
  report(enabled_at, steps, timing, dwt);
  bool ok = check(enabled_at > 0, "joint boards reached operation enabled");
  ok = check(arm_.fault() == node::ArmFault::kNone, "no arm fault latched") && ok;
  ok = check(steps == kPeriods && arm_.counters().stale_steps == stale_before,
             "every period ran the role on fresh feedback") &&
       ok;
  ok = check(finite, "every torque finite") && ok;
  ok = check(published_, "every outgoing packet encoded") && ok;
  ok = test_.passed(plant_) && ok;
  board::write(ok ? "arm-controller: PASS\n" : "arm-controller: FAIL\n");
  return ok ? 0 : 1;
}

}  // namespace antsm::image
