// The agent-link packet family: what an arm controller tells another agent over the
// inter-agent network (UDP on Linux, the SIL's network model in simulation), defined once and
// versioned. One header, one body per message type (agent_messages.hpp), one CRC:
//
//   offset  size  field
//   0       2     magic "AN" (0x41 0x4E)
//   2       1     version (kAgentPacketVersion; any other version is rejected)
//   3       1     message type (AgentMessageType; unknown types are rejected)
//   4       1     sender agent index
//   5       1     reserved, 0
//   6       2     total packet length in bytes, including the CRC (fixed per type)
//   8       4     sequence number (wraps)
//   12      8     sender time stamp, ns (int64)
//   20      n     body of the type: float64 fields, int64 time stamps, uint8 flags (0 or 1)
//   20+n    4     CRC-32 (IEEE 802.3, reflected, as zlib's crc32) of every byte before it
// All multi-byte fields little-endian. The decoder checks, in this order, the size, magic,
// version, type (known, then the one the receiver expects), reserved byte, length field, CRC,
// and then every body field (finite numbers, flags 0 or 1) before it hands out anything.
// Version 1 (one state layout with an optional force block) is gone: version 2 adds the type.
#pragma once

#include "firmware/math/types.hpp"

#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <type_traits>

namespace antsm::protocol {

inline constexpr std::uint8_t kAgentPacketVersion = 2;
inline constexpr std::size_t kAgentHeaderBytes = 20;
inline constexpr std::size_t kAgentCrcBytes = 4;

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
  std::uint32_t sequence = 0;
  TimeNs sent = 0;
};

enum class PacketError : std::uint8_t {
  kNone,
  kTooShort,
  kBadMagic,
  kUnknownVersion,
  kUnknownType,
  kUnexpectedType,  // a valid type, but not the one this receiver takes
  kReservedNotZero,
  kLengthMismatch,
  kBadChecksum,
  kNonFinite,
  kBadFlag,      // a flag byte other than 0 or 1
  kWrongSender,  // (receivers) not the agent this link belongs to
};
inline constexpr std::size_t kPacketErrorKinds = 12;

namespace detail {

// CRC-32 (reflected polynomial 0xEDB88320) four bytes at a time ("slicing by 4"): table k
// holds the remainder of a byte followed by k zero bytes, 4 KiB of flash in all. A packet's
// CRC costs about three instructions a byte on the Cortex-M7 instead of some forty bit by bit.
using Crc32Tables = std::array<std::array<std::uint32_t, 256>, 4>;

constexpr Crc32Tables crc32_tables() {
  Crc32Tables t{};
  for (std::uint32_t b = 0; b < 256; ++b) {
    std::uint32_t c = b;
    for (int k = 0; k < 8; ++k) {
      c = (c & 1U) != 0 ? (c >> 1U) ^ 0xEDB88320U : c >> 1U;
    }
    t[0][b] = c;
  }
  for (std::size_t k = 1; k < t.size(); ++k) {
    for (std::uint32_t b = 0; b < 256; ++b) {
      t[k][b] = (t[k - 1][b] >> 8U) ^ t[0][t[k - 1][b] & 0xFFU];
    }
  }
  return t;
}
inline constexpr Crc32Tables kCrc32Tables = crc32_tables();

}  // namespace detail

constexpr std::uint32_t crc32(std::span<const std::uint8_t> bytes) {
  const auto& t = detail::kCrc32Tables;
  std::uint32_t c = 0xFFFFFFFFU;
  std::size_t at = 0;
  for (; at + 4 <= bytes.size(); at += 4) {
    std::uint32_t word = 0;
    if (!std::is_constant_evaluated() && std::endian::native == std::endian::little) {
      std::memcpy(&word, bytes.subspan(at, sizeof word).data(), sizeof word);  // one load, not four
    } else {
      word = static_cast<std::uint32_t>(bytes[at]) |
             (static_cast<std::uint32_t>(bytes[at + 1]) << 8U) |
             (static_cast<std::uint32_t>(bytes[at + 2]) << 16U) |
             (static_cast<std::uint32_t>(bytes[at + 3]) << 24U);
    }
    c ^= word;
    c = t[3][c & 0xFFU] ^ t[2][(c >> 8U) & 0xFFU] ^ t[1][(c >> 16U) & 0xFFU] ^ t[0][c >> 24U];
  }
  for (; at < bytes.size(); ++at) {
    c = t[0][(c ^ bytes[at]) & 0xFFU] ^ (c >> 8U);
  }
  return ~c;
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
inline constexpr std::size_t kPacketBytes = kAgentHeaderBytes + M::kBodyBytes + kAgentCrcBytes;

// Encodes header h (its type is M's) and body m into out; returns the packet length, 0 if out
// is too small.
template <AgentMessage M>
std::size_t encode_agent_message(const AgentHeader& h, const M& m, std::span<std::uint8_t> out) {
  constexpr std::size_t kLength = kPacketBytes<M>;
  if (out.size() < kLength) {
    return 0;
  }
  detail::Writer w(out);
  w.u(0x41, 1);
  w.u(0x4E, 1);
  w.u(kAgentPacketVersion, 1);
  w.u(static_cast<std::uint8_t>(M::kType), 1);
  w.u(h.sender, 1);
  w.u(0, 1);
  w.u(kLength, 2);
  w.u(h.sequence, 4);
  w.u(static_cast<std::uint64_t>(h.sent), 8);
  M::fields(m, w);
  if (w.size() != kLength - kAgentCrcBytes) {  // a body whose kBodyBytes is wrong
    return 0;
  }
  w.u(crc32(out.first(w.size())), 4);
  return kLength;
}

// The header checks every packet passes whatever its type (size, magic, version, a known type,
// reserved byte); on kNone h holds the header fields.
inline PacketError peek_agent_header(std::span<const std::uint8_t> in, AgentHeader& h) {
  if (in.size() < kAgentHeaderBytes + kAgentCrcBytes) {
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
  h.sequence = detail::le(in, 8, 4);
  h.sent = static_cast<TimeNs>(static_cast<std::uint64_t>(detail::le(in, 12, 4)) |
                               (static_cast<std::uint64_t>(detail::le(in, 16, 4)) << 32U));
  return PacketError::kNone;
}

// Decodes a packet of type M. On kNone, h and m hold the packet; otherwise m is untouched.
template <AgentMessage M>
PacketError decode_agent_message(std::span<const std::uint8_t> in, AgentHeader& h, M& m) {
  AgentHeader head;
  if (const PacketError e = peek_agent_header(in, head); e != PacketError::kNone) {
    return e;
  }
  if (head.type != M::kType) {
    return PacketError::kUnexpectedType;
  }
  if (in[5] != 0) {
    return PacketError::kReservedNotZero;
  }
  constexpr std::size_t kLength = kPacketBytes<M>;
  if (detail::le(in, 6, 2) != kLength || in.size() != kLength) {
    return PacketError::kLengthMismatch;
  }
  if (crc32(in.first(kLength - kAgentCrcBytes)) != detail::le(in, kLength - kAgentCrcBytes, 4)) {
    return PacketError::kBadChecksum;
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

// Receiver-side ordering by sequence number: accepts a packet only if its number is newer
// than the last accepted one (serial-number arithmetic, RFC 1982, so the 32-bit counter may
// wrap).
class SequenceFilter {
 public:
  bool accept(std::uint32_t seq) {
    if (started_ && static_cast<std::int32_t>(seq - last_) <= 0) {
      ++dropped_;
      return false;
    }
    started_ = true;
    last_ = seq;
    return true;
  }
  std::uint32_t dropped() const { return dropped_; }

 private:
  std::uint32_t last_ = 0;
  std::uint32_t dropped_ = 0;
  bool started_ = false;
};

}  // namespace antsm::protocol
