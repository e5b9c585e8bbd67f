// The joint-board node application (one per joint): a CANopen slave with the NMT state
// machine, heartbeat producer, expedited SDO server over its dictionary
// (joint_board_dictionary.hpp), EMCY producer and a CiA 402 drive in cyclic synchronous
// torque mode. A plain object: the caller delivers frames (on_frame) and time (on_tick);
// it owns no thread and no socket, so it runs unchanged in the SIL, on vcan0 and on the MCU.
//
// The board's fast loop (its current-loop interrupt, typically 10-20 kHz) calls on_sample():
// the encoder is read there and the velocity is the difference of the last two samples over
// their interval, optionally low-passed with the time constant 0x2111. Without a fast loop
// the SYNC handler reads the encoder itself and differences over the cycle period 0x1006.
// A joint with a velocity sensor (hal::JointVelocitySensor) reports that instead.
// One control period, on each SYNC (0x080), in NMT operational:
//   1. take the angle and velocity (of the latest fast-loop sample, or sampled now);
//   2. send the feedback TPDO (position 0x6064, velocity 0x2110, statusword 0x6041);
//   3. watchdog: if no valid command arrived for 0x2120 SYNC periods while operation is
//      enabled, the drive faults (EMCY 0x8250 RPDO timeout) and applies its reaction
//      0x2121: torque off, or a viscous brake tau = -b q_dot capped at 0x2123; the fault is
//      latched until a fault reset (controlword bit 7 rising edge); on_tick applies the same
//      limit in time, (0x2120 + 1) cycle periods, so a master that stops sending SYNC
//      cannot leave a torque applied (torque off there: no SYNC, no velocity for a brake);
//   4. apply the torque (with a synchronous RPDO, 0x1400 sub 2 <= 240: the target received
//      in the previous period; event-driven, 254/255: each target as it arrives, with the
//      angle of the last SYNC for the guard): the target 0x6071 (per mille of 0x6076) clipped to
//      0x6072 in operation enabled, zero otherwise; the position guard 0x607D removes any torque
//      that drives the joint further past a software limit and sends EMCY 0x8612 once per excursion
//      (statusword bit 11 while outside).
// Leaving NMT operational removes the torque, clears the target and disables the drive
// (switch on disabled, as 0x6007 option 2), so a restart needs the enable sequence again.
// Invalid frames are counted and ignored: wrong DLC or out-of-range torques in the command
// PDO (a missing command then shows as a watchdog expiry), malformed NMT, short SDO.
// Parameters are read through typed keys into JointBoardParameters
// (joint_board_parameters.hpp), again whenever the dictionary's revision moves; the process
// data are published through slots found once. Neither path searches the dictionary.
// Single precision (the board is a Cortex-M4F).
#pragma once

#include "firmware/node/joint_board_dictionary.hpp"
#include "firmware/node/joint_board_parameters.hpp"
#include "firmware/node/joint_board_process_data.hpp"
#include "firmware/protocol/cia402_power.hpp"
#include "firmware/protocol/emcy.hpp"
#include "firmware/protocol/heartbeat.hpp"
#include "firmware/protocol/joint_pdo.hpp"
#include "firmware/protocol/nmt.hpp"
#include "firmware/protocol/sdo_server.hpp"
#include "hal/can_bus.hpp"
#include "hal/joint_io.hpp"

#include <cmath>
#include <cstdint>

namespace antsm::node {

struct JointBoardCounters {
  std::uint32_t syncs = 0;
  std::uint32_t commands = 0;
  std::uint32_t rejected_commands = 0;  // wrong DLC or torque out of range
  std::uint32_t watchdog_expiries = 0;
  std::uint32_t limit_events = 0;
  std::uint32_t tx_failures = 0;  // the bus refused a frame (mailboxes full, bus off)
  std::uint32_t emcy_sent = 0;
};

template <hal::CanBus Bus, hal::JointIo Io>
class JointBoard {
 public:
  JointBoard(Bus& bus, Io& io, std::uint8_t node_id, const JointBoardDefaults& d = {})
      : bus_(bus),
        io_(io),
        nmt_(node_id),
        sdo_(node_id),
        od_(sealed_dictionary(node_id, d)),
        pdo_(find_joint_board_process_data(od_)),
        params_(read_joint_board_parameters(od_)),
        params_revision_(od_.revision()),
        dictionary_ok_(protocol::valid_node_id(node_id) && od_.ok() && pdo_.valid() &&
                       params_.complete) {}

  // Power-on or reset: self-test, boot-up message, pre-operational. A failed self-test (bad
  // node-ID or dictionary) keeps the drive in not-ready-to-switch-on and the torque off.
  void boot(TimeNs now) {
    refresh();
    io_.apply_torque(0.0F);
    applied_nm_ = 0.0F;
    last_sync_ns_ = now;
    power_ = protocol::PowerStateMachine{};
    if (dictionary_ok_) {
      power_.initialised();
    }
    send(nmt_.boot());
    heartbeat_.set_period_ms(params_.heartbeat_ms);
    heartbeat_.due(now);  // the boot-up message counts as the first heartbeat
    periods_without_command_ = 0;
    last_counts_valid_ = false;
    sample_valid_ = false;
    publish_statusword();
  }

  void on_frame(const hal::Frame& f, TimeNs now) {
    refresh();
    const protocol::NmtResult n = nmt_.on_frame(f);
    if (n == protocol::NmtResult::kResetNodeRequested ||
        n == protocol::NmtResult::kResetCommRequested) {
      boot(now);
      return;
    }
    if (n != protocol::NmtResult::kNotNmt) {
      if (!nmt_.pdo_allowed()) {
        leave_operational();
      }
      return;
    }
    if (f.extended || f.remote) {
      return;
    }
    if (f.id == protocol::kCobSync && nmt_.pdo_allowed()) {
      on_sync(now);
      return;
    }
    if (f.id == params_.rpdo_cob_id && nmt_.pdo_allowed()) {
      on_command(f, now);
      return;
    }
    if (nmt_.sdo_allowed()) {
      const bool writable = !power_.torque_enabled();
      if (const auto r = sdo_.handle(f, od_, writable)) {
        send(*r);
      }
      refresh();
      // A write may have lowered a limit (0x6072, 0x2123, 0x6076) under the torque applied
      // now, e.g. the watchdog's brake: limits take effect at once, not at the next SYNC.
      if (writable && applied_nm_ != 0.0F && last_counts_valid_) {
        apply_torque(last_counts_, now);
      }
    }
  }

  // Heartbeat production and the time-based watchdog; call at least every millisecond.
  // Without this check a master that stopped sending SYNC would leave the last torque
  // applied, since the period-counting watchdog only advances on SYNC.
  void on_tick(TimeNs now) {
    refresh();
    heartbeat_.set_period_ms(params_.heartbeat_ms);
    if (heartbeat_.due(now)) {
      send(protocol::heartbeat_frame(nmt_.node_id(), nmt_.state()));
    }
    const TimeNs allowed = params_.watchdog_ns;
    if (power_.torque_enabled() && now - last_command_ns_ > allowed) {
      watchdog_expired(now);
    }
    // Without SYNC the velocity is not sampled, so a viscous brake would act on a stale
    // value (and keep pushing once the joint stops): whatever the state, a board that has
    // seen no SYNC for the same time applies no torque.
    if (applied_nm_ != 0.0F &&
        (now - last_command_ns_ > allowed || now - last_sync_ns_ > allowed)) {
      io_.apply_torque(0.0F);
      applied_nm_ = 0.0F;
      publish_statusword();
    }
  }

  // The fast loop: samples the encoder and updates the velocity estimate.
  void on_sample(TimeNs now) {
    refresh();
    const std::int32_t counts = io_.encoder_counts();
    if (sample_valid_ && now > sample_ns_) {
      const float dt = static_cast<float>(now - sample_ns_) * 1e-9F;
      const float raw =
          static_cast<float>(count_delta(counts, sample_counts_)) * params_.counts_to_rad / dt;
      const float tau = params_.velocity_filter_s;
      velocity_ = tau > 0.0F ? velocity_ + (dt / (tau + dt)) * (raw - velocity_) : raw;
    }
    sample_counts_ = counts;
    sample_ns_ = now;
    sample_valid_ = true;
    measured_velocity();
  }

  protocol::NmtState nmt_state() const { return nmt_.state(); }
  protocol::PowerState power_state() const { return power_.state(); }
  const JointBoardCounters& counters() const { return counters_; }
  const JointBoardDictionary& dictionary() const { return od_; }
  JointBoardDictionary& dictionary() { return od_; }
  float applied_torque_nm() const { return applied_nm_; }
  float velocity_rad_s() const { return velocity_; }

 private:
  // Sealed, so the slots found in it stay where they point. A failed build shows in ok(); a
  // bad node-ID fails the self-test first and leaves the dictionary empty (every read 0).
  static JointBoardDictionary sealed_dictionary(std::uint8_t node_id, const JointBoardDefaults& d) {
    JointBoardDictionary od;
    if (protocol::valid_node_id(node_id)) {
      build_joint_board_dictionary(od, d);
    }
    od.seal();
    return od;
  }
  // Any write but the board's own process data moves the revision: only then are the
  // parameters read again, so a write takes effect at the next use without a search per use.
  void refresh() {
    if (od_.revision() != params_revision_) {
      params_ = read_joint_board_parameters(od_);
      params_revision_ = od_.revision();
    }
  }

  void measured_velocity() {
    if constexpr (hal::JointVelocitySensor<Io>) {
      if (io_.velocity_valid()) {
        const float v = io_.velocity_rad_s();
        velocity_ = std::isfinite(v) ? v : 0.0F;
      }
    }
  }

  // The hardware counter wraps: the difference of two readings is taken modulo 2^32.
  static std::int32_t count_delta(std::int32_t now, std::int32_t before) {
    return static_cast<std::int32_t>(static_cast<std::uint32_t>(now) -
                                     static_cast<std::uint32_t>(before));
  }
  void on_command(const hal::Frame& f, TimeNs now) {
    const auto d = protocol::decode_command(f, f.id, params_.max_torque_permille);
    if (d.error != protocol::PdoError::kNone) {
      ++counters_.rejected_commands;
      return;
    }
    ++counters_.commands;
    periods_without_command_ = 0;
    last_command_ns_ = now;
    // 0x6071's range is the set-up maximum, fixed: a target that a raised 0x6072 lets
    // through is not stored there, and the previous target stays.
    od_.publish(pdo_.target_torque, d.command.torque_permille[params_.command_slot]);
    od_.publish(pdo_.controlword, d.command.controlword);
    power_.on_controlword(d.command.controlword);
    // Event-driven targets act at once; so does a controlword that leaves operation enabled
    // (disable operation, shutdown, quick stop), whatever the transmission type.
    // Without an angle from a SYNC yet, the position guard cannot judge: torque off.
    if (last_counts_valid_ && (params_.event_driven || !power_.torque_enabled())) {
      apply_torque(last_counts_, now);
    } else if (!power_.torque_enabled()) {
      io_.apply_torque(0.0F);
      applied_nm_ = 0.0F;
    }
    publish_statusword();
  }

  void on_sync(TimeNs now) {
    ++counters_.syncs;
    last_sync_ns_ = now;
    if (!power_.torque_enabled()) {
      last_command_ns_ = now;  // the time-based watchdog starts with operation enabled
    }
    const TimeNs cycle_ns = params_.cycle_ns;
    std::int32_t counts = 0;
    if (sample_valid_ && now - sample_ns_ <= cycle_ns) {  // the fast loop runs
      counts = sample_counts_;
    } else {
      counts = io_.encoder_counts();
      velocity_ = last_counts_valid_ ? static_cast<float>(count_delta(counts, last_counts_)) *
                                           params_.counts_to_rad / params_.cycle_s
                                     : 0.0F;
      measured_velocity();
    }
    last_counts_ = counts;
    last_counts_valid_ = true;
    od_.publish(pdo_.position_actual, counts);
    const protocol::Scaled16 v = protocol::to_velocity_units(velocity_);
    od_.publish(pdo_.velocity, v.value);
    watchdog(now);
    apply_torque(counts, now);
    publish_statusword();
    send(protocol::feedback_frame(nmt_.node_id(), {counts, v.value, od_.get(pdo_.statusword)}));
  }

  // NMT left operational (stop, pre-operational): no process data means no torque. As with
  // abort connection option code 2 (0x6007, disable voltage) the drive goes to switch on
  // disabled and forgets its target, so a later start needs the enable sequence again.
  void leave_operational() {
    io_.apply_torque(0.0F);
    applied_nm_ = 0.0F;
    od_.publish(pdo_.target_torque, 0);
    if (power_.state() != protocol::PowerState::kFault &&
        power_.state() != protocol::PowerState::kFaultReactionActive) {
      power_.on_controlword(protocol::controlword::kDisableVoltageCmd);
    }
    publish_statusword();
  }

  void watchdog(TimeNs now) {
    if (!power_.torque_enabled()) {
      periods_without_command_ = 0;
      return;
    }
    if (++periods_without_command_ <= params_.watchdog_periods) {
      return;
    }
    watchdog_expired(now);
  }

  void watchdog_expired(TimeNs now) {
    ++counters_.watchdog_expiries;
    power_.fault();
    emergency(protocol::emcy_code::kRpdoTimeout,
              protocol::error_register::kGeneric | protocol::error_register::kCommunication, now);
    power_.fault_reacted();  // the reaction below is applied in this same period
  }

  void apply_torque(std::int32_t counts, TimeNs now) {
    float tau = 0.0F;
    if (power_.torque_enabled()) {
      const float max_nm = params_.max_nm;
      tau = protocol::from_permille(od_.get(pdo_.target_torque), params_.rated_nm);
      tau = tau > max_nm ? max_nm : (tau < -max_nm ? -max_nm : tau);
    } else if (power_.state() == protocol::PowerState::kFault && params_.brake) {
      const float cap = params_.brake_cap_nm;
      tau = params_.brake_gain * velocity_;
      tau = tau > cap ? cap : (tau < -cap ? -cap : tau);
    }
    const bool below = counts < params_.position_min;
    const bool above = counts > params_.position_max;
    outside_limit_ = below || above;
    if ((below && tau < 0.0F) || (above && tau > 0.0F)) {
      tau = 0.0F;  // never push further out
    }
    if (outside_limit_ && !limit_reported_) {
      ++counters_.limit_events;
      emergency(protocol::emcy_code::kPositionLimit, protocol::error_register::kGeneric, now);
    }
    limit_reported_ = outside_limit_;
    applied_nm_ = tau;
    od_.publish(pdo_.torque_actual, protocol::to_permille(tau, params_.rated_nm).value);
    io_.apply_torque(tau);
    if (power_.state() == protocol::PowerState::kQuickStopActive) {
      power_.quick_stop_done();  // option code 2: torque is off now, so the stop is complete
    }
  }

  void publish_statusword() {
    std::uint16_t info = protocol::statusword::kRemote;
    if (outside_limit_) {
      info |= protocol::statusword::kInternalLimit;
    }
    od_.publish(pdo_.statusword, power_.statusword(info));
    od_.publish(pdo_.error_register,
                power_.state() == protocol::PowerState::kFault ? error_register_ : std::uint8_t{0});
  }

  void emergency(std::uint16_t code, std::uint8_t reg, TimeNs /*now*/) {
    error_register_ = reg;
    od_.publish(pdo_.error_register, reg);
    if (!nmt_.emcy_allowed()) {
      return;
    }
    protocol::Emergency e;
    e.node = nmt_.node_id();
    e.code = code;
    e.error_register = reg;
    e.vendor[0] = params_.command_slot;
    ++counters_.emcy_sent;
    send(protocol::emcy_frame(e));
  }

  void send(const hal::Frame& f) {
    if (bus_.send(f) != hal::SendResult::kQueued) {
      ++counters_.tx_failures;
    }
  }

  Bus& bus_;
  Io& io_;
  protocol::NmtSlave nmt_;
  protocol::SdoServer sdo_;
  protocol::PowerStateMachine power_{};
  protocol::HeartbeatProducer heartbeat_{};
  JointBoardDictionary od_;
  JointBoardProcessData pdo_;
  JointBoardParameters params_;
  std::uint32_t params_revision_;
  JointBoardCounters counters_{};
  std::int32_t last_counts_ = 0;
  std::int32_t sample_counts_ = 0;
  TimeNs sample_ns_ = 0;
  bool sample_valid_ = false;
  TimeNs last_command_ns_ = 0;
  TimeNs last_sync_ns_ = 0;
  std::int32_t periods_without_command_ = 0;
  float velocity_ = 0.0F;
  float applied_nm_ = 0.0F;
  std::uint8_t error_register_ = 0;
  bool last_counts_valid_ = false;
  bool outside_limit_ = false;
  bool limit_reported_ = false;
  bool dictionary_ok_ = false;
};

}  // namespace antsm::node
