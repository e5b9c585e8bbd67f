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
//  3. configure, when the controller's table says so: read 0x1006, write the command
//     watchdog 0x1400:05 and the SYNC period 0x1006 in the order the board's rule lets
//     through from the period it had, disable the command RPDO (0x1400:01 bit 31), write
//     its mapping for the board's slot (0x1600:00 = 0, :01-:04, :00 = 4), its transmission
//     type and COB-ID, the feedback TPDO's transmission type (every SYNC) and the heartbeat
//     0x1017 (any refusal is error J with the board's abort code);
//  4. NMT start.
// A board that fails is not started and the error is kept (BootError: node, code, object,
// expected and read value, abort code) for the controller to report; retry() lets a failed
// or rebooted board boot again at its next heartbeat. A board heard operational or stopped that
// this controller has not booted is sent NMT reset communication (CiA 302-2's "reset communication
// allowed"), so no board runs unidentified. The boards boot in parallel, each over its own SDO
// client.
#pragma once

#include "firmware/node/joint_board_access.hpp"
#include "firmware/node/joint_board_dictionary.hpp"
#include "firmware/protocol/nmt.hpp"
#include "firmware/protocol/sdo_client.hpp"

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>

namespace antsm::node {

// What the controller expects of a board (0x1F84-0x1F88 of CiA 302; 0: not compared).
struct BoardIdentity {
  std::uint32_t device_type = od::kDeviceTypeServoDrive;
  std::uint32_t vendor_id = 0;
  std::uint32_t product_code = JointBoardDefaults{}.product_code;
  std::uint32_t revision = 0;
  std::uint32_t serial = 0;
};

// CiA 302-2 boot error codes (R is this project's: a rating differs).
enum class BootErrorCode : std::uint8_t {
  kNone = 0,
  kNoResponse = 'B',
  kDeviceType = 'C',
  kVendor = 'D',
  kConfiguration = 'J',
  kProductCode = 'M',
  kRevision = 'N',
  kSerial = 'O',
  kRating = 'R',
};

struct BootError {
  std::uint8_t node = 0;
  BootErrorCode code = BootErrorCode::kNone;
  std::uint16_t index = 0;
  std::uint8_t sub = 0;
  std::uint32_t expected = 0;    // the value compared with, or the value written
  std::uint32_t read = 0;        // the board's value (a failed comparison)
  std::uint32_t abort_code = 0;  // the SDO abort (a failed transfer), 0 otherwise
};

// One board's part of the controller's table.
struct BoardBootPlan {
  std::uint8_t node = 0;
  BoardIdentity identity{};
  std::uint32_t rated_torque_mnm = 0;
  std::uint32_t encoder_increments = 0;
  bool configure = false;
  std::uint8_t slot = 0;
  std::uint32_t command_cob_id = 0;
  std::uint8_t rpdo_transmission = od::kTransmissionSynchronous;
  std::uint32_t period_us = 1000;
  std::uint16_t heartbeat_ms = 100;
  std::uint8_t watchdog_periods = 3;
};

struct BootOp {
  bool upload = true;
  std::uint16_t index = 0;
  std::uint8_t sub = 0;
  std::uint32_t value = 0;  // written, or expected (check)
  std::uint8_t bytes = 4;
  bool check = false;
  BootErrorCode code = BootErrorCode::kConfiguration;
};

inline constexpr std::size_t kBootSteps = 22;

// Step `s` of a board's boot (nullopt: skipped). `cycle_read` is the board's 0x1006 as read
// at step 8.
constexpr std::optional<BootOp> board_boot_op(const BoardBootPlan& p, std::size_t s,
                                              std::uint32_t cycle_read) {
  using enum BootErrorCode;
  const auto read = [](std::uint16_t i, std::uint8_t sub, std::uint32_t want, BootErrorCode c) {
    return std::optional<BootOp>{BootOp{true, i, sub, want, 4, want != 0 || c == kRating, c}};
  };
  const auto write = [](std::uint16_t i, std::uint8_t sub, std::uint32_t v, std::uint8_t bytes) {
    return std::optional<BootOp>{BootOp{false, i, sub, v, bytes, false, kConfiguration}};
  };
  const std::uint16_t timer = rpdo_event_timer_ms(p.watchdog_periods, p.period_us);
  // The board checks a new period against its timer and a new timer against its period.
  const bool timer_first = watchdog_from_event_timer(timer, cycle_read).result == OdResult::kOk;
  switch (s) {
    case 0:
      return read(od::kDeviceType, 0, p.identity.device_type, kDeviceType);
    case 1:
      return p.identity.vendor_id != 0 ? read(od::kIdentity, 1, p.identity.vendor_id, kVendor)
                                       : std::nullopt;
    case 2:
      return p.identity.product_code != 0
                 ? read(od::kIdentity, 2, p.identity.product_code, kProductCode)
                 : std::nullopt;
    case 3:
      return p.identity.revision != 0 ? read(od::kIdentity, 3, p.identity.revision, kRevision)
                                      : std::nullopt;
    case 4:
      return p.identity.serial != 0 ? read(od::kIdentity, 4, p.identity.serial, kSerial)
                                    : std::nullopt;
    case 5:
      return read(od::kRatedTorque, 0, p.rated_torque_mnm, kRating);
    case 6:
      return read(od::kEncoderResolution, 1, p.encoder_increments, kRating);
    case 7:
      return read(od::kEncoderResolution, 2, 1, kRating);
    default:
      break;
  }
  if (!p.configure) {
    return std::nullopt;
  }
  switch (s) {
    case 8:
      return std::optional<BootOp>{BootOp{true, od::kCyclePeriod, 0, 0, 4, false, kConfiguration}};
    case 9:
      return timer_first ? write(od::kRpdo1Communication, 5, timer, 2)
                         : write(od::kCyclePeriod, 0, p.period_us, 4);
    case 10:
      return timer_first ? write(od::kCyclePeriod, 0, p.period_us, 4)
                         : write(od::kRpdo1Communication, 5, timer, 2);
    case 11:
      return write(od::kRpdo1Communication, 1, od::kCobInvalid | p.command_cob_id, 4);
    case 12:
      return write(od::kRpdo1Mapping, 0, 0, 1);
    case 13:
    case 14:
    case 15:
    case 16: {
      const auto sub = static_cast<std::uint8_t>(s - 12);
      return write(od::kRpdo1Mapping, sub, rpdo1_default_map(p.slot, sub), 4);
    }
    case 17:
      return write(od::kRpdo1Mapping, 0, kRpdo1MappedObjects, 1);
    case 18:
      return write(od::kRpdo1Communication, 2, p.rpdo_transmission, 1);
    case 19:
      return write(od::kRpdo1Communication, 1, p.command_cob_id, 4);
    case 20:
      return write(od::kTpdo1Communication, 2, 1, 1);
    case 21:
      return write(od::kProducerHeartbeat, 0, p.heartbeat_ms, 2);
    default:
      return std::nullopt;
  }
}

enum class BoardBootState : std::uint8_t { kWaiting, kBooting, kStarting, kStarted, kFailed };

template <int N>
class ArmBoot {
 public:
  static constexpr auto kBoards = static_cast<std::size_t>(N);

  ArmBoot(const std::array<BoardBootPlan, kBoards>& plans, TimeNs sdo_timeout_ns)
      : plans_(plans), timeout_ns_(sdo_timeout_ns) {
    restart();
  }

  // Power-on of the controller: every board waits for its boot-up or a heartbeat.
  void restart() {
    for (Board& b : boards_) {
      b = Board{};
      b.client = protocol::SdoClient(timeout_ns_);
    }
    error_.reset();
  }

  // Board k reported NMT state `s` (boot-up or heartbeat). Send: bool(const CanFrame&).
  template <typename Send>
  void on_state(std::size_t k, protocol::NmtState s, TimeNs now, Send&& send) {
    using protocol::NmtState;
    Board& b = boards_[k];
    const bool boot_up = s == NmtState::kInitialising;
    if (boot_up && (b.state == BoardBootState::kBooting || b.state == BoardBootState::kStarting)) {
      forget(b);  // rebooted while booted: it forgot the transfer too; begin again
    }
    b.last = s;
    if (b.state == BoardBootState::kWaiting) {
      if (boot_up || s == NmtState::kPreOperational) {
        b.state = BoardBootState::kBooting;
        advance(k, now, send);
      } else {  // running, but not booted by this controller
        send(
            protocol::nmt_command_frame(protocol::NmtCommand::kResetCommunication, plans_[k].node));
      }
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
  // Boards that failed, and started boards that have since rebooted or left operational,
  // boot again at their next heartbeat (the operator cleared the fault).
  void retry() {
    for (Board& b : boards_) {
      if (b.state == BoardBootState::kFailed ||
          (b.state == BoardBootState::kStarted && b.last != protocol::NmtState::kOperational)) {
        forget(b);
      }
    }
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
  std::array<Board, kBoards> boards_{};
  std::optional<BootError> error_;
};

}  // namespace antsm::node
