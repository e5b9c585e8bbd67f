// The arm-controller node application: the CANopen master of one arm's bus. Each period it
//   1. sends SYNC (0x080) at the control rate (on_tick);
//   2. collects the joint boards' feedback TPDOs of that period (on_frame);
//   3. runs the law on the joint state with the latest neighbour states (control_step, called
//      by the composition once all feedback is in or at its deadline) and sends the shared
//      command RPDO with the torques in per mille of each rated torque.
// It boots the boards as a CiA 302 NMT master (arm_boot.hpp: identity and rating checks, the
// PDO configuration when its table says so, NMT start), walks their CiA 402 state machines
// to operation enabled, consumes their heartbeats and watches their feedback and its bus
// (stale feedback, arm_supervision.hpp). On any joint fault (EMCY, fault state, lost
// heartbeat, unexpected boot-up, failed boot) or finding it commands zero torque and reports
// why (ArmFault, latched until reset()). SYNC and commands begin once every board has been
// started; from then on they stop only as 0x1029:01 says on a communication error (by
// default never, so a quick stop reaches the healthy boards). A control step after the next
// SYNC was due is an overrun. The law is an arm role (arm_role.hpp, firmware/node/roles/).
// Its own dictionary (arm_controller_dictionary.hpp) answers SDO on 0x600 + its node-ID (not
// while stopped); each latched fault is an EMCY recorded in 0x1003, EMCY 0x0000 on reset().
#pragma once

#include "firmware/math/types.hpp"
#include "firmware/node/arm_boot.hpp"
#include "firmware/node/arm_controller_config.hpp"
#include "firmware/node/arm_controller_dictionary.hpp"
#include "firmware/node/arm_enable.hpp"
#include "firmware/node/arm_fault.hpp"
#include "firmware/node/arm_joints.hpp"
#include "firmware/node/arm_role.hpp"
#include "firmware/protocol/cia402_power.hpp"
#include "firmware/protocol/cob_id.hpp"
#include "firmware/protocol/emcy.hpp"
#include "firmware/protocol/heartbeat.hpp"
#include "firmware/protocol/joint_pdo.hpp"
#include "firmware/protocol/nmt.hpp"
#include "firmware/protocol/sdo_server.hpp"
#include "hal/can_bus.hpp"

#include <algorithm>
#include <array>
#include <cstdint>

namespace antsm::node {

template <hal::CanBus Bus, int N>
class ArmController {
 public:
  static_assert(N >= 1 && N <= protocol::kSlotsPerCommandPdo,
                "one shared command PDO carries at most three joints");

  ArmController(Bus& bus, const ArmControllerConfig<N>& c)
      : bus_(bus),
        config_(c),
        nmt_(c.node_id),
        sdo_(c.node_id),
        od_(sealed_arm_controller_dictionary(arm_controller_table_of(c), c.node_id)),
        slots_(find_arm_controller_slots(od_)),
        boot_(boot_plans(c), static_cast<TimeNs>(c.sdo_timeout_ms) * 1'000'000,
              static_cast<TimeNs>(c.boot_time_ms) * 1'000'000),
        joints_(c.counts_per_rev),
        supervisor_(c.supervision, torque_limits_nm(c), increments_rad(c)) {
    for (std::size_t k = 0; k < static_cast<std::size_t>(N); ++k) {
      consumer_.configure(
          k, (static_cast<std::uint32_t>(c.joint_nodes[k]) << 16U) | c.joint_heartbeat_timeout_ms);
    }
    producer_.set_period_ms(c.heartbeat_ms);
  }

  void boot(TimeNs now) {
    send(nmt_.boot());
    // The master starts itself (as a CiA 302 NMT master does), then its slaves.
    nmt_.on_frame(protocol::nmt_command_frame(protocol::NmtCommand::kStart, config_.node_id));
    producer_.due(now);
    next_sync_ = now;
    fault_ = ArmFault::kNone;
    joints_.forget_all();
    boot_.restart(now);
    now_ = now;
    boot_error_ = {};
    running_ = false;
    supervisor_.reset();
    if (!od_.ok()) {  // a joint node-ID twice: no board is started
      latch(ArmFault::kBoardBoot);
    }
  }

  // SYNC when due, heartbeat production and consumption.
  void on_tick(TimeNs now) {
    if (producer_.due(now)) {
      send(protocol::heartbeat_frame(config_.node_id, nmt_.state()));
    }
    if (const auto a = sdo_.poll(now)) {
      send(*a);
    }
    consumer_.check(now);
    now_ = now;
    supervise(supervisor_.on_bus(bus_.status()));
    if (od_.ok() && nmt_.state() != protocol::NmtState::kStopped) {
      boot_.tick(now, sender());
      take_boot_error();
    }
    drop_unstarted();
    for (std::size_t k = 0; k < static_cast<std::size_t>(N); ++k) {
      if (consumer_.status(config_.joint_nodes[k]) == protocol::PeerStatus::kLost) {
        latch(ArmFault::kHeartbeatLost);  // persists: re-latched after a reset while lost
      }
    }
    if (now >= next_sync_) {
      period_start_ = now;
      next_sync_ += config_.period;
      if (next_sync_ <= now) {  // fell behind by more than one period
        next_sync_ = now + config_.period;
      }
      running_ = running_ || boot_.all_started();
      if (running_ && nmt_.state() != protocol::NmtState::kStopped) {
        hal::Frame sync;
        sync.id = protocol::kCobSync;
        sync_refused_ = !send(sync);
        ++counters_.syncs;
      }
      ++period_;
    }
  }

  void on_frame(const hal::Frame& f, TimeNs now) {
    if (!f.extended && !f.remote && f.id == protocol::kCobSdoRx + config_.node_id) {
      if (!nmt_.sdo_allowed()) {
        return;  // stopped: no SDO
      }
      if (const auto r = sdo_.handle(f, od_, ArmControllerAccess{&od_, &slots_}, now)) {
        send(*r);
      }
      return;
    }
    const protocol::CobId c = protocol::classify(f);
    const int k = joint_of(c.node);
    if (k < 0) {
      supervisor_.on_foreign_frame(f.id);  // counted against a babbling node
      return;
    }
    // A board's process data and EMCY count once this controller has started it: before,
    // the boot resets and identifies it, and no torque is commanded.
    const bool started = boot_.started(static_cast<std::size_t>(k));
    switch (c.kind) {
      case protocol::CobKind::kHeartbeat:
        on_heartbeat(static_cast<std::size_t>(k), f, now);
        return;
      case protocol::CobKind::kSdoTx:
        if (od_.ok() && nmt_.state() != protocol::NmtState::kStopped) {
          boot_.on_sdo(static_cast<std::size_t>(k), f, now, sender());
          take_boot_error();
        }
        return;
      case protocol::CobKind::kTpdo1:
        if (!started) {
          return;
        }
        if (const auto fb = protocol::decode_feedback(f, c.node);
            fb && !(checks_alive() && joints_.repeats(static_cast<std::size_t>(k), *fb))) {
          joints_.on_feedback(static_cast<std::size_t>(k), *fb, period_);
          const auto s = protocol::decode_state(fb->statusword);
          if (s == protocol::PowerState::kFault ||
              s == protocol::PowerState::kFaultReactionActive) {
            latch(ArmFault::kJointFaultState);
          }
        } else {
          ++counters_.rejected_frames;
        }
        return;
      case protocol::CobKind::kEmcy:
        if (const auto e = protocol::decode_emcy(f);
            started && e && e->code != protocol::emcy_code::kErrorReset) {
          last_emcy_ = *e;
          latch(ArmFault::kJointEmergency, e->node, e->code);
        }
        return;
      default:
        return;
    }
  }

  // True once every joint has reported feedback for the current period.
  bool feedback_complete() const { return joints_.complete(period_); }
  // The joint state of the latest feedback (rad, rad/s).
  Vec<double, N> joint_angles() const { return joints_.angles(); }
  Vec<double, N> joint_velocities() const { return joints_.velocities(); }

  // One control period: the role on the collected joint state, then the command PDO.
  // Returns the torques commanded (zero when faulted or not enabled).
  template <typename Role>
  requires ArmRole<Role, N> Vec<double, N> control_step(Role& role, TimeNs now) {
    ++counters_.control_steps;
    if (now >= next_sync_) {
      ++counters_.overruns;
    }
    if (running_) {
      supervise(supervisor_.on_period(sync_refused_ || !feedback_complete()));
    }
    if (!feedback_complete()) {
      ++counters_.stale_steps;
      if (all_enabled()) {
        latch(ArmFault::kStaleFeedback);
      }
    }
    publish_counters();
    Vec<double, N> tau = Vec<double, N>::Zero();
    if (fault_ == ArmFault::kNone && all_enabled() && feedback_complete()) {
      supervise(supervisor_.on_feedback(joint_angles(), joint_velocities(), joints_.counts(), now));
    }
    const bool run = fault_ == ArmFault::kNone && all_enabled() && feedback_complete();
    if (run) {
      tau = role.step(JointSample<N>{now, joint_angles(), joint_velocities()});
      if (!tau.allFinite()) {
        tau.setZero();
        latch(ArmFault::kNonFiniteCommand);
      }
    }
    if (running_ && nmt_.pdo_allowed()) {
      send_command(tau);
    }
    supervisor_.on_command(tau);
    return tau;
  }

  // Clears a latched fault (an operator's decision): the boards are then re-enabled
  // through fault reset and the enable sequence. EMCY 0x0000 says the error is gone.
  void reset() {
    if (nmt_.state() != protocol::NmtState::kOperational) {  // left by 0x1029
      nmt_.on_frame(protocol::nmt_command_frame(protocol::NmtCommand::kStart, config_.node_id));
    }
    if (fault_ != ArmFault::kNone) {
      send_emcy(protocol::emcy_code::kErrorReset, 0, {});
    }
    boot_.retry(now_);
    drop_unstarted();
    fault_ = ArmFault::kNone;
    od_.publish(slots_.fault, std::uint8_t{0});
    od_.publish(slots_.error_register, std::uint8_t{0});
  }

  ArmFault fault() const { return fault_; }
  const protocol::Emergency& last_emcy() const { return last_emcy_; }
  const ArmControllerCounters& counters() const { return counters_; }
  bool all_enabled() const { return joints_.all_enabled(); }
  std::uint32_t command_cob_id() const { return protocol::kCobRpdo1 + config_.node_id; }
  const ArmControllerDictionary& dictionary() const { return od_; }
  // The first boot error of a board since power-on (node 0: none).
  const BootError& boot_error() const { return boot_error_; }
  BoardBootState board_state(std::size_t k) const { return boot_.state(k); }

 private:
  void on_heartbeat(std::size_t k, const hal::Frame& f, TimeNs now) {
    const auto h = protocol::decode_heartbeat(f);
    if (!h) {
      return;
    }
    if (consumer_.on_heartbeat(*h, now).rebooted && boot_.started(k)) {
      latch(ArmFault::kJointRebooted);
    }
    if (od_.ok() && nmt_.state() != protocol::NmtState::kStopped) {
      boot_.on_state(k, h->state, now, sender());
      take_boot_error();
    }
    drop_unstarted();
  }

  // What a board not started by this controller reported is void (its state, its angles).
  void drop_unstarted() {
    for (std::size_t k = 0; k < static_cast<std::size_t>(N); ++k) {
      if (!boot_.started(k)) {
        joints_.forget(k);
      }
    }
  }

  auto sender() {
    return [this](const hal::Frame& f) { return send(f); };
  }

  // A board's boot failed: kept in 0x2006 (the first since power-on) and latched.
  void take_boot_error() {
    const auto e = boot_.take_error();
    if (!e) {
      return;
    }
    if (boot_error_.node == 0) {
      boot_error_ = *e;
      publish_boot_error(od_, slots_, *e);
    }
    latch(ArmFault::kBoardBoot, e->node, static_cast<std::uint16_t>(e->code));
  }

  void supervise(const SupervisionFinding& f) {
    if (f.fault != ArmFault::kNone) {
      latch(f.fault, f.joint > 0 ? config_.joint_nodes[f.joint - 1U] : std::uint8_t{0}, f.detail);
    }
  }

  int joint_of(std::uint8_t node) const {
    for (int k = 0; k < N; ++k) {
      if (config_.joint_nodes[static_cast<std::size_t>(k)] == node) {
        return k;
      }
    }
    return -1;
  }

  // The first fault is latched, published in 0x2000 and reported by EMCY (the joint's
  // node-ID and EMCY code in the manufacturer bytes when a joint is the cause).
  void latch(ArmFault f, std::uint8_t joint = 0, std::uint16_t joint_code = 0) {
    if (fault_ != ArmFault::kNone) {
      apply_error_behaviour(f);  // a later communication error still counts (CiA 301 0x1029)
      return;
    }
    fault_ = f;
    const ArmEmcy e = arm_controller_emcy(f);
    od_.publish(slots_.fault, static_cast<std::uint8_t>(f));
    od_.publish(slots_.error_register, e.error_register);
    protocol::push_error(od_, slots_.error_count, slots_.error_history, std::uint32_t{e.code});
    send_emcy(e.code, e.error_register,
              {static_cast<std::uint8_t>(f), joint, static_cast<std::uint8_t>(joint_code & 0xFFU),
               static_cast<std::uint8_t>(joint_code >> 8U), 0});
    apply_error_behaviour(f);
  }
  // 0x1029:01: before the command PDO stops, one last command with the quick stop.
  void apply_error_behaviour(ArmFault f) {
    if (const auto cmd = error_behaviour(f, config_.communication_error, nmt_.state())) {
      if (running_ && nmt_.pdo_allowed()) {
        send_command(Vec<double, N>::Zero());
      }
      nmt_.on_frame(protocol::nmt_command_frame(*cmd, config_.node_id));
    }
  }
  void send_emcy(std::uint16_t code, std::uint8_t reg, const std::array<std::uint8_t, 5>& vendor) {
    if (nmt_.emcy_allowed()) {
      send(protocol::emcy_frame(protocol::Emergency{config_.node_id, code, reg, vendor}));
    }
  }
  void publish_counters() {
    od_.publish(slots_.control_steps, counters_.control_steps);
    od_.publish(slots_.overruns, counters_.overruns);
    od_.publish(slots_.stale_steps, counters_.stale_steps);
  }

  bool checks_alive() const { return config_.configure_boards && config_.board_alive_step > 0; }
  std::uint16_t controlword() const {
    return arm_controlword(fault_ != ArmFault::kNone, toggle_reset_, joints_.states());
  }

  void send_command(const Vec<double, N>& tau) {
    protocol::TorqueCommand c;
    for (int k = 0; k < N; ++k) {
      const auto uk = static_cast<std::size_t>(k);
      const protocol::Scaled16 t = protocol::to_permille(tau(k), config_.rated_torque_nm[uk]);
      const auto lim = static_cast<std::int32_t>(config_.max_torque_permille);
      c.torque_permille[uk] =
          static_cast<std::int16_t>(t.value > lim ? lim : (t.value < -lim ? -lim : t.value));
    }
    toggle_reset_ = !toggle_reset_;  // a fault reset needs a rising edge: alternate 0 / 0x80
    // The alive counter in bits 12-15, one step per command (command_freshness.hpp).
    alive_ = static_cast<std::uint8_t>((alive_ + 1U) & 0x0FU);
    c.controlword = static_cast<std::uint16_t>(controlword() | (alive_ << kAliveShift));
    send(protocol::command_frame(command_cob_id(), c));
  }

  bool send(const hal::Frame& f) {
    if (bus_.send(f) != hal::SendResult::kQueued) {
      ++counters_.tx_failures;
      return false;
    }
    return true;
  }

  Bus& bus_;
  ArmControllerConfig<N> config_;
  protocol::NmtSlave nmt_;
  protocol::SdoServer sdo_;
  ArmControllerDictionary od_;
  ArmControllerSlots slots_;
  ArmBoot<N> boot_;
  BootError boot_error_{};
  protocol::HeartbeatProducer producer_{};
  protocol::HeartbeatConsumer<8> consumer_{};
  ArmJoints<N> joints_;
  protocol::Emergency last_emcy_{};
  ArmControllerCounters counters_{};
  ArmFault fault_ = ArmFault::kNone;
  TimeNs next_sync_ = 0;
  TimeNs period_start_ = 0;
  std::uint32_t period_ = 0;
  bool toggle_reset_ = false;
  std::uint8_t alive_ = 0;
  bool running_ = false;
  TimeNs now_ = 0;  // of the last tick, for reset()
  ArmSupervisor<N> supervisor_;
  bool sync_refused_ = false;  // the last SYNC found every mailbox busy
};

}  // namespace antsm::node
