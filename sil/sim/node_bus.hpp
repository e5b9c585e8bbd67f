// One simulated arm's CAN bus for the SIL: the arm-controller node and one joint-board node
// per joint (firmware/node) on a loopback bus (hal/loopback), with the plant behind each
// board's joint I/O. The same node objects run on vcan0 and on the targets; only this
// composition is SIL-specific.
//
// Between SYNCs each board's fast loop samples its encoder at every physics step (sample():
// the sensor model's angle in increments of 0x608F), so the velocity a board reports is the
// difference of its last two samples, as on a drive with a 10 kHz current loop.
// One control period at sim time t_k (node time t_k + boot offset):
//   1. (the last fast-loop sample was taken at t_k);
//   2. the arm controller sends SYNC; on it each board takes its latest sample and sends its
//      feedback TPDO;
//   3. once every feedback frame has arrived the arm controller runs the law (the law sees
//      time t_k, the instant its state was sampled) and sends the command PDO, which the
//      boards apply on reception (event-driven RPDO, 0x1400 sub 2 = 255);
//   4. the medium runs until it is quiet; the plant then integrates over the period with the
//      previous torques up to the reception of the command and the new ones after it.
// Compared with a direct call of the law this adds what the bus really adds: the bus latency
// before the torque acts (SYNC, the feedback PDOs and the command PDO, about 0.45 ms for three
// joints at 1 Mbit/s), the joint velocity as the boards compute it (angle difference over the
// period, 1 mrad/s units), angles in encoder increments and torques in per mille of the rated
// torque. The nodes boot, are started (NMT) and enabled (CiA 402) before t = 0, with the
// plant held, as an operator enables a robot before an experiment; the arm controller
// identifies each board and writes its PDO configuration and SYNC period first (CiA 302).
#pragma once

#include "firmware/node/arm_controller.hpp"
#include "firmware/node/joint_board.hpp"
#include "hal/loopback/loopback_bus.hpp"
#include "sil/common/hex.hpp"
#include "sil/sim/node_bus_text.hpp"
#include "sil/sim/sim_drive.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>

namespace antsm::sil {

using BusTap = std::function<void(const hal::Frame&)>;

// Encoder increments per revolution when the scenario models an ideal encoder: the largest
// resolution 0x608F accepts, 0.37 urad per increment.
inline constexpr double kIdealCountsPerRev = 16'777'216.0;

template <int N>
struct NodeBusConfig {
  std::array<double, static_cast<std::size_t>(N)> rated_torque_nm{};  // 0x6076
  std::uint16_t max_torque_permille = 1000;                           // 0x6072
  double counts_per_rev = kIdealCountsPerRev;                         // 0x608F
  TimeNs period = 1'000'000;                                          // SYNC period
  double bitrate_bps = 1'000'000.0;
  TimeNs output_timeout = kDefaultOutputTimeout;  // each drive's output stage
  node::ArmSupervisionConfig<N> supervision{};    // the arm controller's checks
};

struct NodeBusStats {
  double load = 0.0;
  std::uint64_t frames = 0;
  std::uint32_t overruns = 0;
  std::uint32_t stale_steps = 0;
  std::uint32_t tx_failures = 0;  // every node's refused sends
  std::uint32_t rx_overruns = 0;  // every port's lost receptions
  std::uint32_t watchdog_expiries = 0;
  std::uint32_t rejected_frames = 0;
  node::ArmFault fault = node::ArmFault::kNone;
};

template <int N>
class NodeBus {
 public:
  using JointVector = Vec<double, N>;
  static constexpr std::uint8_t kArmNode = 1;
  static constexpr std::uint8_t kFirstJointNode = 0x11;
  static constexpr TimeNs kDeadlineMargin = 10'000;  // the law runs at the latest here
  static constexpr int kMaxEventsPerPeriod = 256;

  explicit NodeBus(const NodeBusConfig<N>& c)
      : config_(c), bus_({.bitrate_bps = c.bitrate_bps}), arm_port_(&bus_.attach()) {
    node::ArmControllerConfig<N> ac;
    ac.node_id = kArmNode;
    ac.period = c.period;
    ac.max_torque_permille = c.max_torque_permille;
    // The arm controller writes each board's PDO configuration at boot (CiA 302): the boards
    // start from their factory set-up, with only their ratings and limits built in.
    ac.configure_boards = true;
    ac.board_rpdo_transmission = node::od::kTransmissionEventDriven;
    ac.supervision = c.supervision;
    for (std::size_t k = 0; k < kJoints; ++k) {
      ac.joint_nodes[k] = static_cast<std::uint8_t>(kFirstJointNode + k);
      ac.rated_torque_nm[k] = c.rated_torque_nm[k];
      ac.counts_per_rev[k] = c.counts_per_rev;
      ports_[k] = &bus_.attach();
      joints_[k].clock = &clock_;
      joints_[k].output_timeout = c.output_timeout;
      boards_[k] =
          std::make_unique<Board>(*ports_[k], joints_[k], ac.joint_nodes[k], board_defaults(c, k));
    }
    arm_ = std::make_unique<Arm>(*arm_port_, ac);
    running_.fill(true);
  }

  // Set-up, before boot(): called with every frame on the wire, stamped with the nodes'
  // clock (sim time + boot_offset()), e.g. for a capture file.
  void set_tap(BusTap tap) { bus_.set_tap(std::move(tap)); }
  // Node time at sim time 0: the boot and enable sequence ran before it.
  TimeNs boot_offset() const { return offset_; }

  // Boot-up, NMT start and the enable sequence with the encoders at q; throws if the boards
  // are not enabled within kBootPeriods (a wiring or dictionary error).
  void boot(const JointVector& q, const JointVector* qd) {
    latch(q);
    clock_ = 0;
    arm_->boot(0);
    for (auto& b : boards_) {
      b->boot(0);
    }
    Idle idle;
    for (int p = 0; p < kBootPeriods; ++p) {
      const TimeNs t = static_cast<TimeNs>(p) * config_.period;
      clock_ = t;
      for (auto& b : boards_) {
        b->on_sample(t);
      }
      run_period(t, idle);
      if (arm_->all_enabled() && arm_->fault() == node::ArmFault::kNone) {
        offset_ = static_cast<TimeNs>(p + 1) * config_.period;
        sample(0, q, qd);
        boot_counts_ = counts();  // the run's statistics start here
        boot_busy_ns_ = bus_.stats().busy_ns;
        return;
      }
    }
    throw std::runtime_error("CAN nodes not enabled after " + std::to_string(kBootPeriods) +
                             " periods (arm fault: " + name_of(arm_->fault()) +
                             describe(arm_->boot_error()) + ")");
  }

  struct Period {
    JointVector commanded;  // what the arm controller sent (zero while faulted)
    JointVector before;     // the boards' torques from the start of the period
    JointVector after;      // and from switch_after on
    TimeNs switch_after = 0;
  };

  // A fast-loop sample of every joint at sim time t: the measured angles q and, from a joint
  // velocity sensor, qd (nullptr: none).
  void sample(TimeNs t, const JointVector& q, const JointVector* qd) {
    latch(q);
    for (std::size_t k = 0; k < kJoints; ++k) {
      joints_[k].has_velocity = qd != nullptr;
      joints_[k].velocity = qd != nullptr ? static_cast<float>((*qd)(static_cast<int>(k))) : 0.0F;
    }
    clock_ = t + offset_;
    for (std::size_t k = 0; k < kJoints; ++k) {
      if (running_[k]) {
        boards_[k]->on_sample(clock_);
      }
    }
  }

  // A board's processor stops (crash, hang, loss of its logic supply: false) or starts
  // again from power-on (true), at the node time of the last event. A stopped board handles
  // nothing and sends nothing; its output stage times out on its own (sim_drive.hpp).
  void set_board_running(std::size_t k, bool running) {
    if (k >= kJoints || running_[k] == running) {
      return;
    }
    running_[k] = running;
    if (running) {
      boards_[k]->boot(clock_);
    }
  }
  bool board_running(std::size_t k) const { return k < kJoints && running_[k]; }

  // Steps 2-4 of a period at sim time now; law(s) gets the bus's joint state in s.q, s.qd
  // (s.now = now) and returns the torque.
  template <typename Law>
  Period period(TimeNs now, Law&& law) {
    Adapter<Law> a{law, now};
    Period p;
    p.before = applied_torque();
    command_seen_ = -1;
    p.commanded = run_period(now + offset_, a);
    p.after = applied_torque();
    p.switch_after = command_seen_ < 0 ? 0 : command_seen_ - (now + offset_);
    return p;
  }

  // The torque each drive's output stage delivers now (until the next SYNC), N m.
  JointVector applied_torque() const {
    JointVector t;
    for (std::size_t k = 0; k < kJoints; ++k) {
      t(static_cast<int>(k)) = static_cast<double>(joints_[k].output_nm(clock_));
    }
    return t;
  }

  // The run's statistics (from the end of the enable sequence).
  NodeBusStats stats() const {
    NodeBusStats s = counts();
    s.load = static_cast<double>(bus_.stats().busy_ns - boot_busy_ns_) /
             static_cast<double>(std::max<TimeNs>(1, bus_.stats().elapsed_ns - offset_));
    s.frames -= boot_counts_.frames;
    s.overruns -= boot_counts_.overruns;
    s.stale_steps -= boot_counts_.stale_steps;
    s.tx_failures -= boot_counts_.tx_failures;
    s.rx_overruns -= boot_counts_.rx_overruns;
    s.watchdog_expiries -= boot_counts_.watchdog_expiries;
    s.rejected_frames -= boot_counts_.rejected_frames;
    return s;
  }

 private:
  static constexpr auto kJoints = static_cast<std::size_t>(N);

  NodeBusStats counts() const {
    NodeBusStats s;
    s.frames = bus_.stats().frames;
    s.overruns = arm_->counters().overruns;
    s.stale_steps = arm_->counters().stale_steps;
    s.tx_failures = arm_->counters().tx_failures;
    s.rejected_frames = arm_->counters().rejected_frames;
    s.rx_overruns = arm_port_->status().rx_overruns;
    for (std::size_t k = 0; k < kJoints; ++k) {
      s.tx_failures += boards_[k]->counters().tx_failures;
      s.watchdog_expiries += boards_[k]->counters().watchdog_expiries;
      s.rejected_frames += boards_[k]->counters().rejected_commands;
      s.rx_overruns += ports_[k]->status().rx_overruns;
    }
    s.fault = arm_->fault();
    return s;
  }
  static constexpr int kBootPeriods = 100;
  using Port = hal::loopback::Port;
  using Board = node::JointBoard<Port, SimJoint>;
  using Arm = node::ArmController<Port, N>;

  struct Idle {
    static JointVector step(const node::JointSample<N>& /*s*/) { return JointVector::Zero(); }
  };
  // The role sees the sim time of the period (the nodes' clock runs boot_offset() ahead).
  template <typename Law>
  struct Adapter {
    Law& law;
    TimeNs now;
    JointVector step(node::JointSample<N> s) {
      s.now = now;
      return law(s);
    }
  };

  static node::JointBoardDefaults board_defaults(const NodeBusConfig<N>& c, std::size_t k) {
    node::JointBoardDefaults d;  // the PDOs and the period: written by the arm controller
    d.rated_torque_mnm = static_cast<std::uint32_t>(std::lround(c.rated_torque_nm[k] * 1e3));
    d.max_torque_permille = c.max_torque_permille;
    d.encoder_counts = static_cast<std::uint32_t>(std::lround(c.counts_per_rev));
    d.position_min = std::numeric_limits<std::int32_t>::min();  // the plant's hard stops act
    d.position_max = std::numeric_limits<std::int32_t>::max();
    // The hardware: the scenario's torque limit is the joint's peak, the plant has its stops.
    d.rating.peak_torque_mnm = static_cast<std::uint32_t>(
        (std::uint64_t{d.rated_torque_mnm} * d.max_torque_permille + 999U) / 1000U);
    d.rating.travel_min_rad = -std::numeric_limits<float>::infinity();
    d.rating.travel_max_rad = std::numeric_limits<float>::infinity();
    return d;
  }

  void latch(const JointVector& q) {
    for (std::size_t k = 0; k < kJoints; ++k) {
      const double c = std::nearbyint(q(static_cast<int>(k)) * config_.counts_per_rev /
                                      (2.0 * std::numbers::pi));
      constexpr double kMax = std::numeric_limits<std::int32_t>::max();
      joints_[k].counts = std::isfinite(c) ? static_cast<std::int32_t>(std::clamp(c, -kMax, kMax))
                                           : std::numeric_limits<std::int32_t>::min();
    }
  }

  void dispatch(TimeNs t) {
    clock_ = t;
    hal::Frame f;
    while (arm_port_->receive(f)) {
      arm_->on_frame(f, t);
    }
    for (std::size_t k = 0; k < kJoints; ++k) {
      while (ports_[k]->receive(f)) {
        if (!running_[k]) {
          continue;  // the controller's FIFO is read by nobody; counted as nothing
        }
        boards_[k]->on_frame(f, t);
        if (f.id == arm_->command_cob_id() && command_seen_ < 0) {
          command_seen_ = t;
        }
      }
    }
  }

  template <typename Step>
  JointVector run_period(TimeNs t0, Step& step) {
    bus_.advance(t0);  // the medium is idle up to t0: what is sent now starts at t0
    dispatch(t0);
    arm_->on_tick(t0);
    for (std::size_t k = 0; k < kJoints; ++k) {
      if (running_[k]) {
        boards_[k]->on_tick(t0);
      }
    }
    // Event-driven: from one frame's end (its delivery) to the next; frames the nodes send
    // in reply start at the next advance() at the same instant.
    const TimeNs deadline = t0 + config_.period - kDeadlineMargin;
    bool stepped = false;
    JointVector tau = JointVector::Zero();
    TimeNs t = t0;
    for (int events = 0; events < kMaxEventsPerPeriod; ++events) {
      bus_.advance(t);
      dispatch(t);
      if (!stepped && arm_->feedback_complete()) {
        tau = arm_->control_step(step, t);
        stepped = true;
      }
      if (bus_.idle()) {
        if (stepped) {
          return tau;
        }
        break;  // nothing more will arrive this period
      }
      const TimeNs next = bus_.on_wire_until();
      if (next >= 0) {
        t = std::max(t, next);
      }
      if (t >= deadline) {
        break;
      }
    }
    if (!stepped) {  // the feedback did not all arrive: the controller reports it stale
      tau = arm_->control_step(step, deadline);
    }
    return tau;
  }

  NodeBusConfig<N> config_;
  hal::loopback::Bus bus_;
  Port* arm_port_ = nullptr;
  std::array<Port*, kJoints> ports_{};
  std::array<SimJoint, kJoints> joints_{};
  std::array<std::unique_ptr<Board>, kJoints> boards_{};
  std::unique_ptr<Arm> arm_;
  std::array<bool, kJoints> running_{};  // set in the constructor: every board runs
  TimeNs clock_ = 0;                     // node time of the event being handled (the drives' clock)
  TimeNs offset_ = 0;
  TimeNs command_seen_ = -1;
  NodeBusStats boot_counts_{};
  TimeNs boot_busy_ns_ = 0;  // node time the boards received this period's command
};

}  // namespace antsm::sil
