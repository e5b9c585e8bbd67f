// The joint-board node application (one per joint): a CANopen slave (NMT, heartbeat, SDO
// over joint_board_dictionary.hpp with the rules of joint_board_access.hpp, EMCY with
// joint_board_errors.hpp) and a CiA 402 drive in cyclic synchronous torque mode. A plain
// object (the caller delivers frames, time, fast-loop samples), unchanged in the SIL, on vcan0
// and on the MCU; its period, watchdog, reactions, limits: firmware/node/README.md. Parameters
// are read again when the dictionary's revision moves; process data go through slots.
#pragma once

#include "firmware/node/command_freshness.hpp"
#include "firmware/node/joint_board_access.hpp"
#include "firmware/node/joint_board_dictionary.hpp"
#include "firmware/node/joint_board_errors.hpp"
#include "firmware/node/joint_board_parameters.hpp"
#include "firmware/node/joint_board_process_data.hpp"
#include "firmware/node/joint_velocity.hpp"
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

template <hal::CanBus Bus, hal::JointIo Io>
class JointBoard {
 public:
  JointBoard(Bus& bus, Io& io, std::uint8_t node_id, const JointBoardDefaults& d = {})
      : bus_(bus),
        io_(io),
        nmt_(node_id),
        sdo_(node_id),
        defaults_(d),
        od_(sealed_joint_board_dictionary(node_id, d)),
        pdo_(find_joint_board_process_data(od_)),
        params_(read_joint_board_parameters(od_)),
        params_revision_(od_.revision()),
        dictionary_ok_(protocol::valid_node_id(node_id) && od_.ok() && pdo_.valid() &&
                       params_.complete && joint_board_set_up_valid(d)) {}

  // Power-on or reset: self-test, boot-up message, pre-operational. A failed self-test (bad
  // node-ID or dictionary) keeps the drive in not-ready-to-switch-on and the torque off.
  void boot(TimeNs now) {
    refresh();
    io_.apply_torque(0.0F);
    applied_nm_ = 0.0F;
    sdo_.abandon();
    last_sync_ns_ = now;
    last_command_ns_ = now;
    power_ = protocol::PowerStateMachine{};
    if (dictionary_ok_) {
      power_.initialised();
    }
    send(nmt_.boot());
    heartbeat_.set_period_ms(params_.heartbeat_ms);
    heartbeat_.due(now);  // the boot-up message counts as the first heartbeat
    periods_without_command_ = 0;
    syncs_since_feedback_ = 0;
    fresh_.restart();
    last_counts_valid_ = false;
    velocity_.reset();
    publish_statusword();
  }

  void on_frame(const hal::Frame& f, TimeNs now) {
    refresh();
    const protocol::NmtResult n = nmt_.on_frame(f);
    if (n == protocol::NmtResult::kResetNodeRequested ||
        n == protocol::NmtResult::kResetCommRequested) {
      restore_power_on_values(od_, defaults_, nmt_.node_id(),
                              n == protocol::NmtResult::kResetCommRequested);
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
    if (f.id == params_.sync_cob_id && nmt_.pdo_allowed()) {
      on_sync(now);
      return;
    }
    if (f.id == params_.rpdo_cob_id && params_.rpdo_active && nmt_.pdo_allowed()) {
      on_command(f, now);
      return;
    }
    if (nmt_.sdo_allowed()) {
      if (const auto r = sdo_.handle(f, od_, Access{this}, now)) {
        send(*r);
      }
      refresh();
      // A lowered limit (0x6072, 0x2123, 0x6076) acts at once, e.g. on the watchdog's brake.
      if (!power_.torque_enabled() && applied_nm_ != 0.0F && last_counts_valid_) {
        apply_torque(last_counts_, now);
      }
    }
  }

  // Heartbeat and the time-based watchdog (the counting one needs SYNC); call every ms.
  void on_tick(TimeNs now) {
    refresh();
    heartbeat_.set_period_ms(params_.heartbeat_ms);
    if (heartbeat_.due(now)) {
      send(protocol::heartbeat_frame(nmt_.node_id(), nmt_.state()));
    }
    if (!nmt_.sdo_allowed()) {
      sdo_.abandon();  // stopped: no SDO, not even an abort
    } else if (const auto a = sdo_.poll(now)) {
      send(*a);
    }
    // No command, or no SYNC (an event-driven command would otherwise re-apply torque on a
    // stale angle after every zeroing below), for (0x2120 + 1) periods faults the drive.
    const TimeNs allowed = params_.watchdog_ns;
    if (power_.torque_enabled() && now - last_command_ns_ > allowed) {
      watchdog_expired(now, protocol::emcy_code::kRpdoTimeout);
    } else if (power_.torque_enabled() && now - last_sync_ns_ > allowed) {
      watchdog_expired(now, protocol::emcy_code::kSyncLost);
    }
    // Without SYNC no velocity is sampled, and a brake would push on a stale one: whatever
    // the state, a board without SYNC (or command) for as long applies no torque.
    if (applied_nm_ != 0.0F &&
        (now - last_command_ns_ > allowed || now - last_sync_ns_ > allowed)) {
      applied_nm_ = 0.0F;
      publish_statusword();
    }
    io_.apply_torque(applied_nm_);  // the output stage's own timeout needs a refresh
  }

  // The fast loop: samples the encoder and updates the velocity estimate.
  void on_sample(TimeNs now) {
    refresh();
    velocity_.sample(io_.encoder_counts(), now, params_.counts_to_rad, params_.velocity_filter_s);
    velocity_.measure(io_);
    io_.apply_torque(applied_nm_);  // the current loop refreshes the output stage
  }

  protocol::NmtState nmt_state() const { return nmt_.state(); }
  protocol::PowerState power_state() const { return power_.state(); }
  const JointBoardCounters& counters() const { return counters_; }
  const JointBoardDictionary& dictionary() const { return od_; }
  JointBoardDictionary& dictionary() { return od_; }
  float applied_torque_nm() const { return applied_nm_; }
  float velocity_rad_s() const { return velocity_.rad_s(); }

 private:
  // What a client's write changes elsewhere (joint_board_access.hpp; 0x1003:00 = 0 clears).
  void after_write(const protocol::OdEntry& e) {
    if (e.index == od::kPreDefinedErrors) {
      protocol::clear_errors(od_, pdo_.error_history);
    } else if (e.index == od::kControlword) {
      on_controlword(static_cast<std::uint16_t>(e.value));
      publish_statusword();
    }
    follow_write(od_, e);
  }
  // The board's say on a client's reads and writes (joint_board_access.hpp).
  struct Access {
    JointBoard* board;
    OdResult may_read(const protocol::OdEntry& e) const {
      return joint_board_may_read(board->od_, e);
    }
    OdResult may_write(const protocol::OdEntry& e, std::int64_t v) const {
      return joint_board_may_write(board->od_, board->defaults_.rating, e, v,
                                   board->power_.torque_enabled());
    }
    void written(const protocol::OdEntry& e) const { board->after_write(e); }
  };

  // Any write but the board's own process data moves the revision: parameters read again.
  void refresh() {
    if (od_.revision() != params_revision_) {
      params_ = read_joint_board_parameters(od_);
      params_revision_ = od_.revision();
    }
  }

  void on_command(const hal::Frame& f, TimeNs now) {
    const auto d = protocol::decode_command(f, f.id, params_.max_torque_permille);
    if (d.error != protocol::PdoError::kNone) {
      reject_command(d.error == protocol::PdoError::kLength ? protocol::emcy_code::kPdoLengthError
                                                            : protocol::emcy_code::kCommandRejected,
                     now);
      return;
    }
    rejected_in_row_ = 0;
    // A stale command stores nothing: a later SYNC applies the last fresh target.
    const bool late = params_.sync_window_ns > 0 && now - last_sync_ns_ > params_.sync_window_ns;
    if (fresh_.judge(d.command.controlword, params_.alive_step, late) != CommandVerdict::kFresh) {
      ++counters_.stale_commands;  // not applied, and the watchdog goes on counting
      return;
    }
    od_.publish(pdo_.target_torque, d.command.torque_permille[params_.command_slot]);  // +-0x6072
    ++counters_.commands;
    periods_without_command_ = 0;
    last_command_ns_ = now;
    od_.publish(pdo_.controlword, d.command.controlword);
    on_controlword(d.command.controlword);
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

  // From the command PDO or an SDO write of 0x6040 (a command: allowed in every state).
  void on_controlword(std::uint16_t cw) {
    const bool faulted = power_.state() == protocol::PowerState::kFault;
    power_.on_controlword(cw);
    if (faulted && power_.state() != protocol::PowerState::kFault) {
      error_reset();
    }
  }

  void on_sync(TimeNs now) {
    ++counters_.syncs;
    last_sync_ns_ = now;
    if (!power_.torque_enabled()) {
      last_command_ns_ = now;  // the time-based watchdog starts with operation enabled
    }
    const std::int32_t counts =
        velocity_.at_sync(io_, now, params_.cycle_ns, last_counts_, last_counts_valid_,
                          params_.counts_to_rad, params_.cycle_s);
    last_counts_ = counts;
    last_counts_valid_ = true;
    od_.publish(pdo_.position_actual, counts);
    const protocol::Scaled16 v = protocol::to_velocity_units(velocity_.rad_s());
    od_.publish(pdo_.velocity, v.value);
    od_.publish(pdo_.velocity_actual, increments_per_s(velocity_.rad_s(), params_.counts_to_rad));
    watchdog(now);
    if (!nmt_.pdo_allowed()) {
      return;  // the watchdog's error behaviour 0x1029 left operational
    }
    apply_torque(counts, now);
    publish_statusword();
    if (params_.tpdo_active && ++syncs_since_feedback_ >= params_.tpdo_every) {
      syncs_since_feedback_ = 0;
      ++feedback_alive_;  // statusword bits 14-15 (command_freshness.hpp)
      publish_statusword();
      hal::Frame fb =
          protocol::feedback_frame(nmt_.node_id(), {counts, v.value, od_.get(pdo_.statusword)});
      fb.id = params_.tpdo_cob_id;
      send(fb);
    }
  }

  // NMT left operational: no process data, no torque. As abort connection option 2 (0x6007)
  // the drive goes to switch on disabled and forgets its target: a start needs enabling.
  void leave_operational() {
    io_.apply_torque(0.0F);
    applied_nm_ = 0.0F;
    syncs_since_feedback_ = 0;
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
    watchdog_expired(now, protocol::emcy_code::kRpdoTimeout);
  }

  // A command that cannot be applied (wrong length, a torque beyond 0x6072) is not, and the
  // previous target stays; 0x2125 of them in a row fault the drive like a lost command.
  void reject_command(std::uint16_t code, TimeNs now) {
    ++counters_.rejected_commands;
    od_.publish(pdo_.rejected_commands, static_cast<std::uint16_t>(std::min<std::uint32_t>(
                                            counters_.rejected_commands, 0xFFFFU)));
    const bool ready =
        !power_.faulted() && power_.state() != protocol::PowerState::kNotReadyToSwitchOn;
    if (++rejected_in_row_ >= params_.reject_limit && ready) {
      rejected_in_row_ = 0;
      ++counters_.command_faults;
      communication_fault(now, code);
    }
  }

  void watchdog_expired(TimeNs now, std::uint16_t code) {
    ++counters_.watchdog_expiries;
    communication_fault(now, code);
  }

  void communication_fault(TimeNs now, std::uint16_t code) {
    power_.fault();
    emergency(code, protocol::error_register::kGeneric | protocol::error_register::kCommunication,
              now);
    power_.fault_reacted();  // the reaction below is applied in this same period
    // A communication error: 0x1029:1 (CiA 301 7.5.2.32), 0 from operational, 2 from any.
    const std::uint8_t behaviour = params_.communication_error;
    const bool operational = nmt_.state() == protocol::NmtState::kOperational;
    if (behaviour == od::kErrorToStopped ||
        (behaviour == od::kErrorToPreOperational && operational)) {
      nmt_.enter(behaviour == od::kErrorToStopped ? protocol::NmtState::kStopped
                                                  : protocol::NmtState::kPreOperational);
      leave_operational();
    }
  }

  void apply_torque(std::int32_t counts, TimeNs now) {
    float tau = drive_torque(params_, power_, od_.get(pdo_.target_torque), velocity_.rad_s());
    outside_limit_ = counts < params_.position_min || counts > params_.position_max;
    tau = guard_position(params_, counts, tau);
    if (outside_limit_ && !limit_reported_) {
      ++counters_.limit_events;
      emergency(protocol::emcy_code::kPositionLimit, protocol::error_register::kGeneric, now);
    } else if (!outside_limit_ && limit_reported_ &&
               power_.state() != protocol::PowerState::kFault) {
      error_reset();  // back inside the limits: the error is gone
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
    publish_drive_state(od_, pdo_, power_, outside_limit_, error_register_, feedback_alive_);
  }

  void emergency(std::uint16_t code, std::uint8_t reg, TimeNs /*now*/) {
    error_register_ = reg;
    od_.publish(pdo_.error_register, reg);
    record_error(od_, pdo_, code, params_.command_slot);
    send_emcy(code, reg);
  }
  // A fault reset: EMCY 0x0000, error register 0 (CiA 301 7.2.7.1); the history stays.
  void error_reset() {
    error_register_ = 0;
    od_.publish(pdo_.error_register, std::uint8_t{0});
    send_emcy(protocol::emcy_code::kErrorReset, 0);
  }
  void send_emcy(std::uint16_t code, std::uint8_t reg) {
    if (nmt_.emcy_allowed() && params_.emcy_valid) {
      ++counters_.emcy_sent;
      send(emcy_frame(params_, nmt_.node_id(), code, reg));
    }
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
  JointBoardDefaults defaults_;  // the power-on values an NMT reset restores
  JointBoardDictionary od_;
  JointBoardProcessData pdo_;
  JointBoardParameters params_;
  std::uint32_t params_revision_;
  JointBoardCounters counters_{};
  std::int32_t last_counts_ = 0;
  TimeNs last_command_ns_ = 0;
  TimeNs last_sync_ns_ = 0;
  std::int32_t periods_without_command_ = 0;
  std::uint32_t rejected_in_row_ = 0;
  std::uint32_t syncs_since_feedback_ = 0;
  JointVelocity velocity_{};
  CommandFreshness fresh_{};
  std::uint8_t feedback_alive_ = 0;
  float applied_nm_ = 0.0F;
  std::uint8_t error_register_ = 0;
  bool last_counts_valid_ = false;
  bool outside_limit_ = false;
  bool limit_reported_ = false;
  bool dictionary_ok_ = false;
};

}  // namespace antsm::node
