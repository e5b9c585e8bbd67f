// NMT of CiA 301 §7.2.8.2: the NMT slave state machine of a node, the node-control command
// frame (COB-ID 0x000, 2 bytes: command specifier, node-ID or 0 for all) and the boot-up /
// heartbeat frame (COB-ID 0x700 + node-ID, 1 byte: the state). The node application owns
// the resets: on reset node / reset communication it re-initialises and calls boot() again.
//   initialising --(boot-up sent)--> pre-operational <--> operational <--> stopped
// Services allowed per state (Table 84): SDO and EMCY in pre-operational and operational,
// PDO only in operational, heartbeat and NMT always.
#pragma once

#include "firmware/protocol/can_frame.hpp"
#include "firmware/protocol/cob_id.hpp"

#include <cstdint>
#include <optional>

namespace antsm::protocol {

enum class NmtState : std::uint8_t {
  kInitialising = 0x00,  // the boot-up message carries this value
  kStopped = 0x04,
  kOperational = 0x05,
  kPreOperational = 0x7F,
};

enum class NmtCommand : std::uint8_t {
  kStart = 0x01,
  kStop = 0x02,
  kEnterPreOperational = 0x80,
  kResetNode = 0x81,
  kResetCommunication = 0x82,
};

constexpr bool known_nmt_command(std::uint8_t cs) {
  return cs == 0x01 || cs == 0x02 || cs == 0x80 || cs == 0x81 || cs == 0x82;
}

constexpr CanFrame nmt_command_frame(NmtCommand cs, std::uint8_t node) {
  CanFrame f;
  f.id = kCobNmt;
  f.dlc = 2;
  f.data[0] = static_cast<std::uint8_t>(cs);
  f.data[1] = node;
  return f;
}

constexpr CanFrame heartbeat_frame(std::uint8_t node, NmtState s) {
  CanFrame f;
  f.id = kCobHeartbeat + node;
  f.dlc = 1;
  f.data[0] = static_cast<std::uint8_t>(s);
  return f;
}

struct Heartbeat {
  std::uint8_t node = 0;
  NmtState state = NmtState::kInitialising;
};

// A heartbeat or boot-up frame, or nothing if f is not one (wrong COB-ID, DLC != 1, toggle
// bit set, or an undefined state value).
constexpr std::optional<Heartbeat> decode_heartbeat(const CanFrame& f) {
  const CobId c = classify(f);
  if (c.kind != CobKind::kHeartbeat || f.dlc != 1) {
    return std::nullopt;
  }
  const std::uint8_t v = f.data[0];
  if (v != 0x00 && v != 0x04 && v != 0x05 && v != 0x7F) {
    return std::nullopt;
  }
  return Heartbeat{c.node, static_cast<NmtState>(v)};
}

enum class NmtResult : std::uint8_t {
  kNotNmt,              // another COB-ID: not for this decoder
  kOtherNode,           // a valid command addressed to another node
  kApplied,             // state changed (or unchanged, if already there)
  kResetNodeRequested,  // the application must reset itself and boot() again
  kResetCommRequested,  // the communication state must be reset and boot() again
  kRejected,            // malformed: wrong DLC, unknown command specifier
};

class NmtSlave {
 public:
  explicit NmtSlave(std::uint8_t node_id) : node_(node_id) {}

  std::uint8_t node_id() const { return node_; }
  NmtState state() const { return state_; }

  // Initialisation finished: the boot-up frame to send; the node is pre-operational.
  CanFrame boot() {
    state_ = NmtState::kPreOperational;
    ++boots_;
    return heartbeat_frame(node_, NmtState::kInitialising);
  }

  NmtResult on_frame(const CanFrame& f) {
    if (f.extended || f.remote || f.id != kCobNmt) {
      return NmtResult::kNotNmt;
    }
    if (f.dlc != 2 || !known_nmt_command(f.data[0])) {
      ++rejected_;
      return NmtResult::kRejected;
    }
    if (f.data[1] != 0 && f.data[1] != node_) {
      return NmtResult::kOtherNode;
    }
    if (state_ == NmtState::kInitialising) {
      return NmtResult::kApplied;  // not booted yet: commands take effect after boot-up
    }
    switch (static_cast<NmtCommand>(f.data[0])) {
      case NmtCommand::kStart:
        state_ = NmtState::kOperational;
        return NmtResult::kApplied;
      case NmtCommand::kStop:
        state_ = NmtState::kStopped;
        return NmtResult::kApplied;
      case NmtCommand::kEnterPreOperational:
        state_ = NmtState::kPreOperational;
        return NmtResult::kApplied;
      case NmtCommand::kResetNode:
        state_ = NmtState::kInitialising;
        return NmtResult::kResetNodeRequested;
      case NmtCommand::kResetCommunication:
        state_ = NmtState::kInitialising;
        return NmtResult::kResetCommRequested;
    }
    return NmtResult::kRejected;
  }

  // A transition of the node's own (an error behaviour, CiA 301 7.5.2.32): to
  // pre-operational or stopped only, never out of initialising.
  void enter(NmtState s) {
    if (state_ != NmtState::kInitialising &&
        (s == NmtState::kPreOperational || s == NmtState::kStopped)) {
      state_ = s;
    }
  }

  bool pdo_allowed() const { return state_ == NmtState::kOperational; }
  bool sdo_allowed() const {
    return state_ == NmtState::kOperational || state_ == NmtState::kPreOperational;
  }
  bool emcy_allowed() const { return sdo_allowed(); }
  std::uint32_t rejected() const { return rejected_; }
  std::uint32_t boots() const { return boots_; }

 private:
  std::uint8_t node_;
  NmtState state_ = NmtState::kInitialising;
  std::uint32_t rejected_ = 0;
  std::uint32_t boots_ = 0;
};

}  // namespace antsm::protocol
