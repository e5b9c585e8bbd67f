// fuzz_joint_board: an ArmController and its three JointBoards on one simulated bus (as in
// tests/component/test_arm_bus.cpp), driven by arbitrary sequences of control periods,
// foreign frames (any COB-ID, DLC, SDO writes, NMT commands), time jumps, encoder values
// (including the counter wrapping), refused transmissions, board resets and law outputs
// (including NaN, infinities and huge values). Checks after every event, per board:
//  - the torque at the motor is finite, within |0x6072 x 0x6076| (max torque in per mille of
//    the rated torque), and non-zero only in operation enabled or as the viscous brake of
//    the watchdog reaction (fault, 0x2121 = 1);
//  - a master that falls silent (no SYNC, no command) leaves no torque applied after
//    (0x2120 + 1) cycle periods 0x1006 (the promise of joint_board.hpp's on_tick);
//  - applied_torque_nm() is the torque the motor was last given;
// and for the arm controller:
//  - every frame a node sends is a well-formed standard frame;
//  - command PDO torques stay within +-max_torque_permille; the control step's torques are
//    finite, and non-zero only without a latched fault with every joint enabled.
// Known issues (ANTSM_FUZZ_KNOWN_ISSUES, see the checks): torque-until-sync,
// torque-without-sync, applied-after-boot, brake-above-max-torque.
// Input: records of an op byte and its operands (see run_op).
#include "firmware/node/arm_controller.hpp"
#include "firmware/node/joint_board.hpp"
#include "tests/fuzz/fuzz_support.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace antsm::fuzz {
namespace {

using namespace antsm::node;
using protocol::PowerState;

// One node's connection: frames it sent wait here until the next delivery. Finite, and the
// fuzzer may make it refuse frames (mailboxes busy).
struct Port {
  std::array<hal::Frame, 8> out{};
  std::size_t queued = 0;
  bool refuse = false;
  hal::SendResult send(const hal::Frame& f) {
    FUZZ_CHECK(protocol::well_formed(f) && !f.extended && !f.remote && f.dlc <= 8,
               "sent id 0x%x dlc %u", f.id, f.dlc);
    if (refuse || queued == out.size()) {
      return hal::SendResult::kMailboxesFull;
    }
    out[queued++] = f;
    return hal::SendResult::kQueued;
  }
  bool receive(hal::Frame& /*out*/) { return false; }  // frames are delivered by the harness
  hal::BusStatus status() const { return {}; }
};

struct Joint {
  std::int32_t counts = 0;
  float torque = 0.0F;
  std::int32_t encoder_counts() const { return counts; }
  void apply_torque(float t) { torque = t; }
};

struct Law {
  Vec3 tau = Vec3::Zero();
  Vec3 step(const node::JointSample<3>& /*s*/) const { return tau; }
};

constexpr std::size_t kJoints = 3;
constexpr TimeNs kMs = 1'000'000;
constexpr std::uint16_t kArmMaxPermille = 1000;

// The known issues tolerated (ANTSM_FUZZ_KNOWN_ISSUES), read once.
struct Tolerated {
  bool torque_until_sync = known_issue("torque-until-sync");
  bool applied_after_boot = known_issue("applied-after-boot");
  bool brake_above_max_torque = known_issue("brake-above-max-torque");
  bool torque_without_sync = known_issue("torque-without-sync");
};
const Tolerated& tolerated() {
  static const Tolerated t;
  return t;
}

struct Rig {
  std::array<Port, kJoints + 1> ports{};  // the arm's is the last
  std::array<Joint, kJoints> joints{};
  std::array<JointBoard<Port, Joint>, kJoints> boards{
      JointBoard<Port, Joint>(ports[0], joints[0], 0x11, defaults(0)),
      JointBoard<Port, Joint>(ports[1], joints[1], 0x12, defaults(1)),
      JointBoard<Port, Joint>(ports[2], joints[2], 0x13, defaults(2))};
  ArmController<Port, 3> arm{ports[kJoints], config()};
  Law law;
  TimeNs now = 0;
  std::array<float, kJoints> last_torque{};  // each motor's torque at the last check
  std::array<JointBoardCounters, kJoints> seen{};
  std::array<TimeNs, kJoints> last_activity{};  // of the master, as each board saw it
  const Tolerated& tolerate = tolerated();

  static JointBoardDefaults defaults(std::uint8_t slot) {
    JointBoardDefaults d;
    d.slot = slot;
    return d;
  }
  static ArmControllerConfig<3> config() {
    ArmControllerConfig<3> c;
    c.joint_nodes = {0x11, 0x12, 0x13};
    c.rated_torque_nm = {0.3, 0.3, 0.3};
    c.counts_per_rev = {15000, 15000, 15000};
    c.max_torque_permille = kArmMaxPermille;
    return c;
  }

  void to_all(const hal::Frame& f, std::size_t from) {
    for (std::size_t k = 0; k < kJoints; ++k) {
      if (k != from) {
        boards[k].on_frame(f, now);
        check_board(k);
      }
    }
    if (from != kJoints) {
      arm.on_frame(f, now);
    }
  }

  // Broadcasts what the nodes sent until the bus is quiet (answers to answers included).
  void deliver() {
    for (int round = 0; round < 4; ++round) {
      bool any = false;
      for (std::size_t p = 0; p < ports.size(); ++p) {
        const Port copy = ports[p];
        ports[p].queued = 0;
        for (std::size_t i = 0; i < copy.queued; ++i) {
          check_arm_frame(copy.out[i], p);
          to_all(copy.out[i], p);
          any = true;
        }
      }
      if (!any) {
        return;
      }
    }
  }

  void tick() {
    arm.on_tick(now);
    for (std::size_t k = 0; k < kJoints; ++k) {
      boards[k].on_tick(now);
      check_board(k);
      check_silent_master(k);
    }
  }

  void control_step() {
    const bool faulted = arm.fault() != ArmFault::kNone;
    const Vec3 tau = arm.control_step(law, now + kMs / 2);
    FUZZ_CHECK(tau.allFinite(), "control step torque not finite");
    if (!tau.isZero(0.0)) {
      FUZZ_CHECK(!faulted && arm.fault() == ArmFault::kNone && arm.all_enabled(),
                 "torque %g commanded with fault %d", tau.norm(), static_cast<int>(arm.fault()));
    }
  }

  void period() {
    tick();
    deliver();
    control_step();
    deliver();
    now += kMs;
  }

  void check_arm_frame(const hal::Frame& f, std::size_t from) const {
    if (from != kJoints || f.id != arm.command_cob_id()) {
      return;
    }
    FUZZ_CHECK(f.dlc == 8, "command DLC %u", f.dlc);
    for (std::size_t k = 0; k < kJoints; ++k) {
      const int t = protocol::get_i16(f.data, 2 * k);
      FUZZ_CHECK(t <= kArmMaxPermille && t >= -kArmMaxPermille, "command %d per mille", t);
    }
  }

  // The master falls silent (no SYNC, no command): within (0x2120 + 1) cycle periods 0x1006
  // of the last one, on_tick must have removed the torque, whatever the drive's state.
  void check_silent_master(std::size_t k) const {
    const auto& od = boards[k].dictionary();
    const TimeNs allowed = (od.get(od::kWatchdogPeriods) + 1) * od.get(od::kCyclePeriod) * 1000;
    // Known issue "torque-without-sync": the time watchdog acts in operation enabled only, so
    // a torque left in another state (see torque-until-sync) or a brake stays for ever.
    FUZZ_CHECK(now - last_activity[k] <= allowed || joints[k].torque == 0.0F ||
                   tolerate.torque_without_sync,
               "joint %zu keeps %g N m %lld ns after the last SYNC or command (state %d)", k,
               static_cast<double>(joints[k].torque),
               static_cast<long long>(now - last_activity[k]),
               static_cast<int>(boards[k].power_state()));
  }

  void check_board(std::size_t k) {
    const JointBoard<Port, Joint>& b = boards[k];
    const float tau = joints[k].torque;
    const auto& od = b.dictionary();
    if (b.counters().syncs != seen[k].syncs || b.counters().commands != seen[k].commands) {
      seen[k] = b.counters();
      last_activity[k] = now;
    }
    FUZZ_CHECK(std::isfinite(tau), "joint %zu torque %g", k, static_cast<double>(tau));
    // Known issue "torque-until-sync": a controlword that leaves operation enabled does not
    // remove the torque; the next SYNC does. Tolerated: a torque that passed these checks
    // when it was set and has not changed since.
    const bool stale = tolerate.torque_until_sync && tau == last_torque[k];
    last_torque[k] = tau;
    const bool braking =
        b.power_state() == PowerState::kFault && od.get(od::kWatchdogReaction) == 1;
    // Known issue "brake-above-max-torque": the brake is capped by 0x2123 alone.
    const std::int64_t permille =
        braking && tolerate.brake_above_max_torque
            ? std::max(od.get(od::kMaxTorque), od.get(od::kBrakeTorqueCap))
            : od.get(od::kMaxTorque);
    const double bound =
        static_cast<double>(permille) * static_cast<double>(od.get(od::kRatedTorque)) * 1e-6;
    FUZZ_CHECK(std::fabs(static_cast<double>(tau)) <= bound * (1.0 + 1e-5) || stale,
               "joint %zu torque %g N m beyond 0x6072 x 0x6076 = %g N m (state %d)", k,
               static_cast<double>(tau), bound, static_cast<int>(b.power_state()));
    FUZZ_CHECK(tau == 0.0F || b.power_state() == PowerState::kOperationEnabled || braking || stale,
               "joint %zu torque %g N m in power state %d", k, static_cast<double>(tau),
               static_cast<int>(b.power_state()));
    // Known issue "applied-after-boot": boot() gives the motor 0 N m but keeps reporting the
    // torque applied before the reset.
    const bool reset = tolerate.applied_after_boot && tau == 0.0F;
    FUZZ_CHECK(b.applied_torque_nm() == tau || reset,
               "joint %zu reports %g N m, the motor has %g N m", k,
               static_cast<double>(b.applied_torque_nm()), static_cast<double>(tau));
  }

  // One input record. Most op values run a normal period, so sequences reach operation
  // enabled quickly; the rest are the disturbances.
  void run_op(Bytes& in) {
    const std::uint8_t op = in.u8();
    const std::size_t k = (op >> 4U) % kJoints;
    switch (op & 0x0FU) {
      case 0:  // a foreign frame for everyone
        to_all(frame(in), kJoints + 1);
        break;
      case 1:  // a frame heard by one board only
        boards[k].on_frame(frame(in), now);
        break;
      case 2:  // time passes without the period's events (SYNC stops, watchdogs run)
        now += static_cast<TimeNs>(in.u16()) * ((op & 0x10U) != 0 ? kMs : 1000);
        tick();
        break;
      case 3:  // the encoder jumps anywhere (a wrapping hardware counter, a glitch)
        joints[k].counts = static_cast<std::int32_t>(in.u32());
        break;
      case 4:  // the law's output, raw float64 (NaN, infinities, huge)
        law.tau = Vec3(in.f64(), in.f64(), in.f64());
        break;
      case 5:  // refused transmissions on one port (toggle)
        ports[op >> 6U].refuse = !ports[op >> 6U].refuse;
        break;
      case 6:  // a board resets (power cycle)
        boards[k].boot(now);
        break;
      case 7:  // the operator clears the arm fault
        arm.reset();
        break;
      case 8:  // frames on the bus are lost
        for (Port& p : ports) {
          p.queued = 0;
        }
        break;
      default: {  // a period with a small law output and a small encoder motion
        const auto step = static_cast<std::int8_t>(in.u8());
        joints[k].counts = static_cast<std::int32_t>(static_cast<std::uint32_t>(joints[k].counts) +
                                                     static_cast<std::uint32_t>(step));
        law.tau(static_cast<int>(k)) = static_cast<std::int8_t>(in.u8()) * 0.005;
        period();
        break;
      }
    }
    for (std::size_t j = 0; j < kJoints; ++j) {
      check_board(j);
    }
  }
};

}  // namespace
}  // namespace antsm::fuzz

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace antsm::fuzz;
  if (size > 4096) {
    return -1;
  }
  Bytes in(data, size);
  Rig rig;
  rig.arm.boot(0);
  for (auto& b : rig.boards) {
    b.boot(0);
  }
  while (!in.empty()) {
    rig.run_op(in);
  }
  return 0;
}
