// The arm controller's "boot slave" process (CiA 302-2 §4.2, in the part an arm needs) for
// each of its joint boards, run when the board reports boot-up or pre-operational and
// before the NMT start:
//  1. identify: read 0x1000 (the board is there: no valid answer is error B) and compare it
//     with the expected device type (error C), then 0x1018:01-04 with vendor, product code,
//     revision and serial number (errors D, M, N, O), each compared only when the expected
//     value is not 0, as CiA 302 0x1F84-0x1F88 say;
//  2. check the ratings the controller scales its numbers by: 0x6076 against its rated
//     torque, 0x608F:01/02 against its encoder increments per one revolution (error R, this
//     project's: a torque in per mille of another rating would be a wrong torque);
//  3. configure, when the controller's table says so (otherwise verify that the board
//     already has the command PDO's COB-ID 0x1400:01 and its slot 0x2124, error J): read
//     0x1006, write the command
//     watchdog 0x1400:05 and the SYNC period 0x1006 in the order the board's rule lets
//     through from the period it had, disable the command RPDO (0x1400:01 bit 31), write
//     its mapping for the board's slot (0x1600:00 = 0, :01-:04, :00 = 4), its transmission
//     type and COB-ID, the feedback TPDO's transmission type (every SYNC) and the heartbeat
//     0x1017 (any refusal is error J with the board's abort code);
//  4. NMT start.
// A board that fails is not started and the error is kept (BootError: node, code, object,
// expected and read value, abort code) for the controller to report; retry() lets a failed
// board boot again at its next heartbeat, and a board that reboots is identified again at
// once. A board heard operational or stopped that this controller has not booted (or is
// booting) is sent NMT reset communication (CiA 302-2's "reset communication allowed"), so
// no board runs unidentified. A board not heard within the boot time is error B. The boards
// boot in parallel, each over its own SDO client. The steps: arm_boot_plan.hpp.
#pragma once

#include "firmware/node/arm_boot_plan.hpp"
#include "firmware/protocol/nmt.hpp"
#include "firmware/protocol/sdo_client.hpp"

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>

namespace antsm::node {

enum class BoardBootState : std::uint8_t { kWaiting, kBooting, kStarting, kStarted, kFailed };

template <int N>
class ArmBoot {
 public:
  static constexpr auto kBoards = static_cast<std::size_t>(N);

  // boot_time_ns: how long a board may stay unheard before it is error B (CiA 302 0x1F89).
  ArmBoot(const std::array<BoardBootPlan, kBoards>& plans, TimeNs sdo_timeout_ns,
          TimeNs boot_time_ns)
      : plans_(plans), timeout_ns_(sdo_timeout_ns), boot_time_ns_(boot_time_ns) {
    restart(0);
  }

  // Power-on of the controller: every board waits for its boot-up or a heartbeat.
  void restart(TimeNs now) {
    for (Board& b : boards_) {
      b = Board{};
      b.client = protocol::SdoClient(timeout_ns_);
    }
    error_.reset();
    arm_deadline(now);
  }

  // Board k reported NMT state `s` (boot-up or heartbeat). Send: bool(const CanFrame&).
  template <typename Send>
  void on_state(std::size_t k, protocol::NmtState s, TimeNs now, Send&& send) {
    using protocol::NmtState;
    Board& b = boards_[k];
    const bool boot_up = s == NmtState::kInitialising;
    const bool running = s == NmtState::kOperational || s == NmtState::kStopped;
    if (boot_up && b.state != BoardBootState::kWaiting && b.state != BoardBootState::kFailed) {
      forget(b);  // rebooted: it forgot its transfer and its set-up; identify it again
    }
    b.last = s;
    if (running && (b.state == BoardBootState::kWaiting || b.state == BoardBootState::kBooting ||
                    b.state == BoardBootState::kFailed)) {
      // Running, but not (yet) booted by this controller: back to its boot-up.
      if (b.state == BoardBootState::kBooting) {
        forget(b);
      }
      send(protocol::nmt_command_frame(protocol::NmtCommand::kResetCommunication, plans_[k].node));
      return;
    }
    if (b.state == BoardBootState::kWaiting && (boot_up || s == NmtState::kPreOperational)) {
      b.state = BoardBootState::kBooting;
      advance(k, now, send);
    }
  }

  // An SDO response from board k (COB-ID 0x580 + its node-ID).
  template <typename Send>
  void on_sdo(std::size_t k, const protocol::CanFrame& f, TimeNs now, Send&& send) {
    Board& b = boards_[k];
    if (const auto r = b.client.on_frame(f, now)) {
      send(*r);
    }
    settle(k, now, send);
  }

  // The SDO timeouts and what could not be sent before; call every period.
  template <typename Send>
  void tick(TimeNs now, Send&& send) {
    if (deadline_armed_ && now - since_ > boot_time_ns_) {
      deadline_armed_ = false;
      for (std::size_t k = 0; k < kBoards; ++k) {
        if (boards_[k].state == BoardBootState::kWaiting) {  // never heard
          fail(boards_[k],
               BootError{plans_[k].node, BootErrorCode::kNoResponse, od::kDeviceType, 0,
                         plans_[k].identity.device_type, 0, protocol::sdo_abort::kTimeout});
        }
      }
    }
    for (std::size_t k = 0; k < kBoards; ++k) {
      if (const auto a = boards_[k].client.poll(now)) {
        send(*a);
      }
      settle(k, now, send);
    }
  }

  bool started(std::size_t k) const { return boards_[k].state == BoardBootState::kStarted; }
  bool all_started() const {
    return std::ranges::all_of(boards_,
                               [](const Board& b) { return b.state == BoardBootState::kStarted; });
  }
  BoardBootState state(std::size_t k) const { return boards_[k].state; }
  // A board's failure not yet taken by the controller (the first, if several).
  std::optional<BootError> take_error() {
    const auto e = error_;
    error_.reset();
    return e;
  }
  // Boards that failed, and started boards that have since left operational, boot again at
  // their next heartbeat, within a new boot time (the operator cleared the fault).
  void retry(TimeNs now) {
    for (Board& b : boards_) {
      if (b.state == BoardBootState::kFailed ||
          (b.state == BoardBootState::kStarted && b.last != protocol::NmtState::kOperational)) {
        forget(b);
      }
    }
    arm_deadline(now);
  }

 private:
  struct Board {
    protocol::SdoClient client{0};
    BoardBootState state = BoardBootState::kWaiting;
    std::size_t step = 0;
    std::uint32_t cycle_read = 0;
    BootOp op{};                                                  // the step's transfer in progress
    protocol::NmtState last = protocol::NmtState::kInitialising;  // as last reported
  };

  void arm_deadline(TimeNs now) {
    since_ = now;
    deadline_armed_ = std::ranges::any_of(
        boards_, [](const Board& b) { return b.state == BoardBootState::kWaiting; });
  }

  static void forget(Board& b) {
    b.client.abandon();
    b.state = BoardBootState::kWaiting;
    b.step = 0;
    b.cycle_read = 0;
  }

  // Board k's transfer has ended (its result is taken, the client idle again) or could not
  // be sent: go on with the next step.
  template <typename Send>
  void settle(std::size_t k, TimeNs now, Send&& send) {
    Board& b = boards_[k];
    if (b.client.busy() ||
        (b.state != BoardBootState::kBooting && b.state != BoardBootState::kStarting)) {
      return;
    }
    if (b.client.state() != protocol::SdoClientState::kIdle) {
      finished(k);
      b.client.abandon();
    }
    advance(k, now, send);
  }

  // The transfer of board k's current step ended: check it, or fail the board.
  void finished(std::size_t k) {
    Board& b = boards_[k];
    const BootOp& op = b.op;
    const protocol::SdoTransferResult& r = b.client.result();
    BootError e{plans_[k].node, op.code, op.index, op.sub, op.value, 0, 0};
    if (b.client.state() == protocol::SdoClientState::kFailed) {
      e.code = b.step == 0 ? BootErrorCode::kNoResponse : op.code;
      e.abort_code = r.abort_code;
      fail(b, e);
      return;
    }
    if (op.upload && op.index == od::kCyclePeriod) {
      b.cycle_read = r.value;
    }
    if (op.check && r.value != op.value) {
      e.read = r.value;
      fail(b, e);
      return;
    }
    ++b.step;
  }

  void fail(Board& b, const BootError& e) {
    b.state = BoardBootState::kFailed;
    if (!error_) {
      error_ = e;
    }
  }

  // Issue board k's next step, or start it when none is left.
  template <typename Send>
  void advance(std::size_t k, TimeNs now, Send&& send) {
    Board& b = boards_[k];
    const BoardBootPlan& p = plans_[k];
    if (b.state != BoardBootState::kBooting && b.state != BoardBootState::kStarting) {
      return;
    }
    std::optional<BootOp> op;
    for (; b.step < kBootSteps; ++b.step) {  // skipped steps are nullopt
      op = board_boot_op(p, b.step, b.cycle_read);
      if (op) {
        break;
      }
    }
    if (!op) {
      b.state = BoardBootState::kStarting;
      if (send(protocol::nmt_command_frame(protocol::NmtCommand::kStart, p.node))) {
        b.state = BoardBootState::kStarted;
      }
      return;  // a start no mailbox took is sent again at the next tick
    }
    b.op = *op;
    const protocol::CanFrame f =
        op->upload ? b.client.upload(p.node, op->index, op->sub, now)
                   : b.client.download(p.node, op->index, op->sub, op->value, op->bytes, now);
    if (!send(f)) {
      b.client.abandon();  // sent again at the next tick
    }
  }

  std::array<BoardBootPlan, kBoards> plans_;
  TimeNs timeout_ns_;
  TimeNs boot_time_ns_;
  TimeNs since_ = 0;
  bool deadline_armed_ = false;
  std::array<Board, kBoards> boards_{};
  std::optional<BootError> error_;
};

}  // namespace antsm::node
