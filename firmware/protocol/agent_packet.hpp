// The agent-link packet family: what an arm controller tells another agent over the
// inter-agent network (UDP on Linux, the SIL's network model in simulation), defined once and
// versioned. One header, one body per message type (agent_messages.hpp), one MAC tag:
//
//   offset  size  field
//   0       2     magic "AN" (0x41 0x4E)
//   2       1     version (kAgentPacketVersion; any other version is rejected)
//   3       1     message type (AgentMessageType; unknown types are rejected)
//   4       1     sender agent index
//   5       1     receiver agent index (the far end of the directed link)
//   6       2     total packet length in bytes, including the tag (fixed per type)
//   8       4     session epoch of the sender (uint32; strictly larger after each restart)
//   12      4     sequence number within the epoch (starts at 0)
//   16      8     sender time stamp, ns (int64)
//   24      n     body of the type: float64 fields, int64 time stamps, uint8 flags (0 or 1)
//   24+n    16    tag: keyed BLAKE2b-128 (RFC 7693) of every byte before it, under the key of
//                 the directed link sender -> receiver (agent_mac.hpp)
// All multi-byte fields little-endian. The decoder checks, in this order, the size, magic,
// version, type (known, then the one the receiver expects), length field, key present, tag
// (constant time), and then every body field (finite numbers, flags 0 or 1) before it hands
// out anything; the inbox (agent_inbox.hpp) then checks sender, receiver, source address,
// epoch, replay window, freshness and plausibility. Nothing in a packet is trusted before its
// tag is. Version 2's CRC-32 is gone: any damage a CRC detects fails the 128-bit tag as well
// (with probability 1 - 2^-128), so it would only cost time. Version 2 (no epoch, no receiver,
// a CRC instead of a tag) is rejected as an unknown version.
#pragma once

#include "firmware/math/types.hpp"
#include "firmware/protocol/agent_mac.hpp"

#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <type_traits>

namespace antsm::protocol {

inline constexpr std::uint8_t kAgentPacketVersion = 3;
inline constexpr std::size_t kAgentHeaderBytes = 24;

enum class AgentMessageType : std::uint8_t {
  kState = 1,         // chapters 4-5: a follower's or the leader's state
  kTeleopMaster = 2,  // chapter 6: master to slave
  kTeleopSlave = 3,   // chapter 6: slave to master
  kSmmsMotion = 4,    // chapter 7: master to leader
  kSmmsWrench = 5,    // chapter 7: leader to master
  kSmmsForward = 6,   // chapter 7: leader to follower
};
inline constexpr std::uint8_t kLastAgentMessageType = 6;

struct AgentHeader {
  AgentMessageType type = AgentMessageType::kState;
  std::uint8_t sender = 0;
  std::uint8_t receiver = 0;
  std::uint32_t epoch = 0;
  std::uint32_t sequence = 0;
  TimeNs sent = 0;
};

// Why a packet was not accepted: the decoder reports kTooShort to kBadFlag and kNoKey, the
// inbox the rest. Every rejection is counted by reason (InboxCounters::by_error).
enum class PacketError : std::uint8_t {
  kNone,
  kTooShort,
  kBadMagic,
  kUnknownVersion,
  kUnknownType,
  kUnexpectedType,  // a valid type, but not the one this receiver takes
  kLengthMismatch,
  kBadTag,  // not made with this link's key: forged, damaged or another link's
  kNonFinite,
  kBadFlag,        // a flag byte other than 0 or 1
  kWrongSender,    // the sender field is not the agent this link's key belongs to
  kWrongReceiver,  // made for another receiver
  kWrongSource,    // (transports with addresses) not from the sender's configured address
  kOldEpoch,       // from a session of the sender older than the one already heard
  kReplayed,       // a sequence number already accepted in this epoch
  kBehindWindow,   // older than the replay window
  kNotFresh,       // sender time stamp older than the freshness bound
  kFromFuture,     // sender time stamp ahead of the receiver's clock by more than the skew
  kBeforeSession,  // sent before this receiver's session began (a capture from before)
  kImplausible,    // decoded state outside the configured plausibility bounds
  kNoKey,          // the link has no key: it accepts nothing
};
inline constexpr std::size_t kPacketErrorKinds = 21;

// Stable names for reports and logs (as in summary.json).
constexpr const char* packet_error_name(PacketError e) {
  constexpr std::array<const char*, kPacketErrorKinds> kNames = {
      "none",         "too_short",       "bad_magic",       "unknown_version",
      "unknown_type", "unexpected_type", "length_mismatch", "bad_tag",
      "non_finite",   "bad_flag",        "wrong_sender",    "wrong_receiver",
      "wrong_source", "old_epoch",       "replayed",        "behind_window",
      "not_fresh",    "from_future",     "before_session",  "implausible",
      "no_key"};
  const auto k = static_cast<std::size_t>(e);
  return k < kNames.size() ? kNames[k] : "unknown";
}

namespace detail {

// Body field visitors: a message's fields(self, visitor) names each field once, in wire order,
// for both directions. Matrices go row by row.
class Writer {
 public:
  explicit Writer(std::span<std::uint8_t> out) : out_(out) {}
  // Past the end of out nothing is written, but size() still counts: the caller compares it.
  void u(std::uint64_t v, std::size_t bytes) {
    for (std::size_t k = 0; k < bytes; ++k, ++at_) {
      if (at_ < out_.size()) {
        out_[at_] = static_cast<std::uint8_t>((v >> (8U * k)) & 0xFFU);
      }
    }
  }
  void operator()(const double& v) {
    // On a little-endian core the wire bytes are the value's own: one copy, not eight shifts.
    if constexpr (std::endian::native == std::endian::little) {
      if (at_ + sizeof v <= out_.size()) {
        std::memcpy(out_.subspan(at_, sizeof v).data(), &v, sizeof v);
        at_ += sizeof v;
        return;
      }
    }
    u(std::bit_cast<std::uint64_t>(v), 8);
  }
  void operator()(const std::int64_t& v) { u(static_cast<std::uint64_t>(v), 8); }
  void operator()(const bool& v) { u(v ? 1U : 0U, 1); }
  template <int R, int C, int O, int MR, int MC>
  void operator()(const Eigen::Matrix<double, R, C, O, MR, MC>& m) {
    for (int r = 0; r < R; ++r) {
      for (int c = 0; c < C; ++c) {
        (*this)(m(r, c));
      }
    }
  }
  std::size_t size() const { return at_; }

 private:
  std::span<std::uint8_t> out_;
  std::size_t at_ = 0;
};

class Reader {
 public:
  explicit Reader(std::span<const std::uint8_t> in) : in_(in) {}
  // Past the end of in a field reads as zero and complete() turns false.
  std::uint64_t u(std::size_t bytes) {
    std::uint64_t v = 0;
    for (std::size_t k = 0; k < bytes; ++k, ++at_) {
      if (at_ < in_.size()) {
        v |= static_cast<std::uint64_t>(in_[at_]) << (8U * k);
      }
    }
    return v;
  }
  void operator()(double& v) {
    if constexpr (std::endian::native == std::endian::little) {
      if (at_ + sizeof v <= in_.size()) {
        std::memcpy(&v, in_.subspan(at_, sizeof v).data(), sizeof v);
        at_ += sizeof v;
        finite_ = finite_ && std::isfinite(v);
        return;
      }
    }
    v = std::bit_cast<double>(u(8));
    finite_ = finite_ && std::isfinite(v);
  }
  void operator()(std::int64_t& v) { v = static_cast<std::int64_t>(u(8)); }
  void operator()(bool& v) {
    const auto b = u(1);
    flags_ok_ = flags_ok_ && b <= 1U;
    v = b == 1U;
  }
  template <int R, int C, int O, int MR, int MC>
  void operator()(Eigen::Matrix<double, R, C, O, MR, MC>& m) {
    for (int r = 0; r < R; ++r) {
      for (int c = 0; c < C; ++c) {
        (*this)(m(r, c));
      }
    }
  }
  bool finite() const { return finite_; }
  bool flags_ok() const { return flags_ok_; }
  bool complete() const { return at_ == in_.size(); }

 private:
  std::span<const std::uint8_t> in_;
  std::size_t at_ = 0;
  bool finite_ = true;
  bool flags_ok_ = true;
};

constexpr std::uint32_t le(std::span<const std::uint8_t> b, std::size_t at, std::size_t n) {
  std::uint32_t v = 0;
  for (std::size_t k = 0; k < n; ++k) {
    v |= static_cast<std::uint32_t>(b[at + k]) << (8U * k);
  }
  return v;
}

}  // namespace detail

// What a message body type provides (agent_messages.hpp).
template <typename M>
concept AgentMessage = requires(M& m, const M& c, detail::Writer& w, detail::Reader& r) {
  { M::kType } -> std::convertible_to<AgentMessageType>;
  { M::kBodyBytes } -> std::convertible_to<std::size_t>;
  M::fields(c, w);
  M::fields(m, r);
};

template <AgentMessage M>
inline constexpr std::size_t kPacketBytes = kAgentHeaderBytes + M::kBodyBytes + kAgentTagBytes;

// Encodes header h (its type is M's) and body m into out and signs it with auth; returns the
// packet length, 0 if out is too small or auth has no key.
template <AgentMessage M>
std::size_t encode_agent_message(const AgentHeader& h, const M& m, const LinkAuth& auth,
                                 std::span<std::uint8_t> out) {
  constexpr std::size_t kLength = kPacketBytes<M>;
  if (out.size() < kLength || !auth.keyed || auth.mac == nullptr) {
    return 0;
  }
  detail::Writer w(out);
  w.u(0x41, 1);
  w.u(0x4E, 1);
  w.u(kAgentPacketVersion, 1);
  w.u(static_cast<std::uint8_t>(M::kType), 1);
  w.u(h.sender, 1);
  w.u(h.receiver, 1);
  w.u(kLength, 2);
  w.u(h.epoch, 4);
  w.u(h.sequence, 4);
  w.u(static_cast<std::uint64_t>(h.sent), 8);
  M::fields(m, w);
  if (w.size() != kLength - kAgentTagBytes) {  // a body whose kBodyBytes is wrong
    return 0;
  }
  AgentTag tag{};
  compute_tag(auth.key, auth.mac, out.first(w.size()), tag);
  for (const std::uint8_t b : tag) {
    w.u(b, 1);
  }
  return kLength;
}

// The header checks every packet passes whatever its type (size, magic, version, a known
// type); on kNone h holds the header fields, not yet authenticated.
inline PacketError peek_agent_header(std::span<const std::uint8_t> in, AgentHeader& h) {
  if (in.size() < kAgentHeaderBytes + kAgentTagBytes) {
    return PacketError::kTooShort;
  }
  if (in[0] != 0x41 || in[1] != 0x4E) {
    return PacketError::kBadMagic;
  }
  if (in[2] != kAgentPacketVersion) {
    return PacketError::kUnknownVersion;
  }
  if (in[3] == 0 || in[3] > kLastAgentMessageType) {
    return PacketError::kUnknownType;
  }
  h.type = static_cast<AgentMessageType>(in[3]);
  h.sender = in[4];
  h.receiver = in[5];
  h.epoch = detail::le(in, 8, 4);
  h.sequence = detail::le(in, 12, 4);
  h.sent = static_cast<TimeNs>(static_cast<std::uint64_t>(detail::le(in, 16, 4)) |
                               (static_cast<std::uint64_t>(detail::le(in, 20, 4)) << 32U));
  return PacketError::kNone;
}

// Decodes and authenticates a packet of type M under the link's auth. On kNone, h and m hold
// the packet; otherwise m is untouched.
template <AgentMessage M>
PacketError decode_agent_message(std::span<const std::uint8_t> in, const LinkAuth& auth,
                                 AgentHeader& h, M& m) {
  AgentHeader head;
  if (const PacketError e = peek_agent_header(in, head); e != PacketError::kNone) {
    return e;
  }
  if (head.type != M::kType) {
    return PacketError::kUnexpectedType;
  }
  constexpr std::size_t kLength = kPacketBytes<M>;
  constexpr std::size_t kSigned = kLength - kAgentTagBytes;
  if (detail::le(in, 6, 2) != kLength || in.size() != kLength) {
    return PacketError::kLengthMismatch;
  }
  if (!auth.keyed || auth.mac == nullptr) {
    return PacketError::kNoKey;
  }
  AgentTag tag{};
  compute_tag(auth.key, auth.mac, in.first(kSigned), tag);
  if (!tags_equal(tag, in.subspan<kSigned, kAgentTagBytes>())) {
    return PacketError::kBadTag;
  }
  M body{};
  detail::Reader r(in.subspan(kAgentHeaderBytes, M::kBodyBytes));
  M::fields(body, r);
  if (!r.complete()) {  // a body whose kBodyBytes is wrong
    return PacketError::kLengthMismatch;
  }
  if (!r.finite()) {
    return PacketError::kNonFinite;
  }
  if (!r.flags_ok()) {
    return PacketError::kBadFlag;
  }
  h = head;
  m = body;
  return PacketError::kNone;
}

}  // namespace antsm::protocol
