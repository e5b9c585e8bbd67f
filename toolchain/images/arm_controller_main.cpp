// arm-controller.elf (Cortex-M7, QEMU mps2-an500): the arm controller's composition root.
//
// The node (firmware/node/arm_controller.hpp) runs the adaptive NTSM of (5.15)-(5.17) on a
// Phantom Omni (FK, analytic Jacobian, M, C, G every period) as the CANopen master of its
// arm's bus. QEMU models no CAN controller, so the image carries its own far side as a
// power-on self-test: the three joint-board nodes of the arm (firmware/node/joint_board.hpp,
// the same code as joint-board.elf) on an in-image bus (hal/target/mailbox_bus.hpp), their
// joints driven by a rigid-body Omni integrated at 1 kHz. A product build replaces the
// MailboxBus port of the controller by the chip's CAN driver (see mailbox_bus.hpp) and calls
// period() from the 1 kHz timer interrupt; the self-test side goes away.
//
// The run: boot, NMT start and the CiA 402 enable sequence, then kPeriods control periods
// tracking a leader 3 cm from the start pose. It reports over semihosting and exits 0 only
// if the boards were enabled, no fault was latched, every period ran the law, every
// torque was finite and the tracking error ended below 1 mm (it starts at 30 mm).
// Each control step's instruction count (SysTick under -icount shift=0) and, where the
// hardware has one, DWT cycle count are reported too.
#include "board.hpp"
#include "firmware/control/adaptive_ntsm.hpp"
#include "firmware/model/joint_dynamics.hpp"
#include "firmware/model/phantom_omni.hpp"
#include "firmware/node/arm_controller.hpp"
#include "firmware/node/joint_board.hpp"
#include "hal/target/mailbox_bus.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>

namespace {

using namespace antsm;

constexpr int kJoints = 3;
constexpr std::uint8_t kArmNode = 1;
constexpr std::uint8_t kFirstJointNode = 0x11;
constexpr TimeNs kPeriod = 1'000'000;
constexpr int kBootPeriods = 100;
constexpr int kPeriods = 3000;                    // 3 s of control
constexpr TimeNs kLawOffset = 200'000;            // the law runs 0.2 ms into the period
constexpr double kCountsPerRev = 16'777'216.0;    // 24-bit absolute encoders (0x608F)
constexpr double kRatedTorqueNm = 1.0;            // 0x6076 of the boards
constexpr std::int32_t kLimitCounts = 6'710'886;  // software limits 0x607D: +-144 degrees

using Bus = hal::target::MailboxBus<1 + kJoints>;
using Port = Bus::Port;

// The self-test plant: a rigid Omni with viscous joint friction, whose joints the boards
// read and drive; the §4.2.4 start pose.
struct Plant {
  static constexpr double kViscousNms = 0.005;  // N m s / rad
  model::PhantomOmni arm{};
  Vec3 q = Vec3(0.1, 0.8, -1.2);
  Vec3 qd = Vec3::Zero();
  Vec3 tau = Vec3::Zero();
  // Semi-implicit Euler at 10 kHz; fast_loop(t) runs after each sub-step (the boards'
  // encoder sampling).
  template <typename F>
  void advance(TimeNs start, F&& fast_loop) {
    constexpr int kSub = 10;
    constexpr double h = 1e-3 / kSub;
    for (int k = 1; k <= kSub; ++k) {
      qd += model::forward_dynamics(arm, q, qd, Vec3(tau - kViscousNms * qd)) * h;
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
using Law = control::AdaptiveNtsm<model::PhantomOmni, 3>;

control::AdaptiveNtsmConfig law_config() {
  control::AdaptiveNtsmConfig c;  // alpha = 7/5, beta = 1, the §4.2.4 Omni gains
  c.kappa.kappa0 = 10.0;
  c.switching.kind = control::SwitchingKind::kSaturation;
  c.switching.delta = 0.08;
  c.nominal_delay = kPeriod;
  return c;
}

node::ArmControllerConfig<kJoints> arm_config() {
  node::ArmControllerConfig<kJoints> c;
  c.node_id = kArmNode;
  c.period = kPeriod;
  for (std::size_t k = 0; k < kJoints; ++k) {
    c.joint_nodes[k] = static_cast<std::uint8_t>(kFirstJointNode + k);
    c.rated_torque_nm[k] = kRatedTorqueNm;
    c.counts_per_rev[k] = kCountsPerRev;
  }
  return c;
}

node::JointBoardDefaults board_defaults(std::size_t k) {
  node::JointBoardDefaults d;
  d.slot = static_cast<std::uint8_t>(k);
  d.rpdo_cob_id = protocol::kCobRpdo1 + kArmNode;
  d.rpdo_transmission = node::od::kTransmissionEventDriven;
  d.rated_torque_mnm = static_cast<std::uint32_t>(kRatedTorqueNm * 1e3);
  d.encoder_counts = static_cast<std::uint32_t>(kCountsPerRev);
  d.position_min = -kLimitCounts;
  d.position_max = kLimitCounts;
  d.velocity_filter_us = 2000;  // 0x2111: 2 ms low-pass on the 10 kHz differences
  return d;
}

// Static storage: the law's 1024-sample history does not belong on the stack.
Plant plant;                                                                         // NOLINT
Bus bus;                                                                             // NOLINT
Arm arm(bus.port(0), arm_config());                                                  // NOLINT
std::array<PlantJoint, kJoints> joints = {{{&plant, 0}, {&plant, 1}, {&plant, 2}}};  // NOLINT
std::array<Board, kJoints> boards = {
    {{bus.port(1), joints[0], kFirstJointNode, board_defaults(0)},
     {bus.port(2), joints[1], kFirstJointNode + 1, board_defaults(1)},
     {bus.port(3), joints[2], kFirstJointNode + 2, board_defaults(2)}}};
Law law(model::PhantomOmni(), law_config());  // NOLINT

struct StepTiming {
  std::uint32_t worst_instructions = 0;
  std::uint64_t total_instructions = 0;
  std::uint32_t worst_cycles = 0;  // DWT, 0 where unavailable
  std::uint32_t steps = 0;
};

void dispatch(TimeNs now) {
  hal::Frame f;
  for (int round = 0; round < 4 && bus.deliver(now) > 0; ++round) {
    while (bus.port(0).receive(f)) {
      arm.on_frame(f, now);
    }
    for (std::size_t k = 0; k < kJoints; ++k) {
      while (bus.port(k + 1).receive(f)) {
        boards[k].on_frame(f, now);
      }
    }
  }
}

// One 1 kHz period: SYNC, the boards' feedback, the law and the command, the plant.
Vec3 period(TimeNs now, const control::FollowerInput<3>& in, bool dwt, StepTiming& t) {
  arm.on_tick(now);
  for (Board& b : boards) {
    b.on_tick(now);
  }
  dispatch(now);
  const std::uint32_t c0 = dwt ? board::dwt_cycles() : 0;
  const std::uint32_t s0 = board::systick_now();
  const Vec3 tau = arm.control_step(law, in, now + kLawOffset);
  const std::uint32_t s1 = board::systick_now();
  const std::uint32_t c1 = dwt ? board::dwt_cycles() : 0;
  dispatch(now + kLawOffset);
  const std::uint32_t n = board::systick_elapsed(s0, s1) * board::kInstructionsPerSystickCount;
  t.worst_instructions = n > t.worst_instructions ? n : t.worst_instructions;
  t.worst_cycles = c1 - c0 > t.worst_cycles ? c1 - c0 : t.worst_cycles;
  t.total_instructions += n;
  ++t.steps;
  plant.advance(now, [](TimeNs sample_at) {
    for (Board& b : boards) {
      b.on_sample(sample_at);
    }
  });
  return tau;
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
  const bool dwt = board::dwt_start();
  board::write(
      "arm-controller: adaptive NTSM on the Omni, CAN master of 3 joint boards (self-test bus)\n");
  arm.boot(0);
  for (std::size_t k = 0; k < kJoints; ++k) {
    boards[k].boot(0);
  }
  dispatch(0);
  StepTiming boot_timing;
  control::FollowerInput<3> in;  // the leader only: a fixed point 3 cm from the start pose
  const Vec3 start = plant.arm.forward_kinematics(plant.q).p;
  in.leader.weight = 1.0;
  in.leader.valid = true;
  in.leader.state.pose.head<3>() = start + Vec3(0.03, 0.0, 0.0);
  int enabled_at = -1;
  TimeNs now = 0;
  for (int p = 1; p <= kBootPeriods && enabled_at < 0; ++p) {
    now = static_cast<TimeNs>(p) * kPeriod;
    in.leader.sent = now;
    period(now, in, dwt, boot_timing);
    enabled_at = arm.all_enabled() ? p : -1;
  }
  const double initial_error =
      (plant.arm.forward_kinematics(plant.q).p - in.leader.state.pose.head<3>()).norm();
  StepTiming timing;
  bool finite = true;
  const std::uint32_t steps_before = arm.counters().control_steps;
  for (int p = 0; p < kPeriods; ++p) {
    now += kPeriod;
    in.leader.sent = now;
    const Vec3 tq = period(now, in, dwt, timing);
    finite = tq.allFinite() && finite;
  }
  const double final_error =
      (plant.arm.forward_kinematics(plant.q).p - in.leader.state.pose.head<3>()).norm();
  const node::ArmControllerCounters& c = arm.counters();

  board::write("  boards enabled after ");
  board::write_int(enabled_at);
  board::write(" periods; ");
  board::write_uint(c.control_steps - steps_before);
  board::write(" control steps, ");
  board::write_uint(c.stale_steps);
  board::write(" stale, ");
  board::write_uint(c.tx_failures);
  board::write(" tx failures, ");
  board::write_uint(bus.frames());
  board::write(" frames\n  tracking error ");
  board::write_fixed(initial_error * 1e3, 2);
  board::write(" mm -> ");
  board::write_fixed(final_error * 1e3, 2);
  board::write(" mm after ");
  board::write_int(kPeriods);
  board::write(" ms\n  control step (node + law): worst ");
  board::write_uint(timing.worst_instructions);
  board::write(" instructions, mean ");
  board::write_uint(timing.total_instructions / timing.steps);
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

  bool ok = check(enabled_at > 0, "joint boards reached operation enabled");
  ok = check(arm.fault() == node::ArmFault::kNone, "no arm fault latched") && ok;
  ok = check(c.control_steps - steps_before == kPeriods && c.stale_steps == 0,
             "every period ran the law on fresh feedback") &&
       ok;
  ok = check(finite, "every torque finite") && ok;
  ok = check(final_error < 1e-3, "tracking error below 1 mm at the end") && ok;
  board::write(ok ? "arm-controller: PASS\n" : "arm-controller: FAIL\n");
  return ok ? 0 : 1;
}
