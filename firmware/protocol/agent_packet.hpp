// The agent-link packet: what an arm controller tells its neighbours over the inter-agent
// network (UDP on Linux, the SIL's network model in simulation), defined once and versioned.
//
//   offset  size  field
//   0       2     magic "AN" (0x41 0x4E)
//   2       1     version (kAgentPacketVersion; any other version is rejected)
//   3       1     flags: bit 0 = force parameters present (chapter 6); other bits must be 0
//   4       1     sender agent index
//   5       1     reserved, 0
//   6       2     total packet length in bytes, including the CRC
//   8       4     sequence number (wraps)
//   12      8     sender time stamp, ns (int64)
//   20      168   pose [p; xi] (7), pose rate (7), pose acceleration estimate (7), float64
//   188     32    energy index, Theta_hat, regressor Phi, ||M^+||_1, float64
//   220     216   optional: force parameters Theta_e, 3 x 9 row-major, float64
//   end-4   4     CRC-32 (IEEE 802.3, reflected, as zlib's crc32) of every byte before it
// All multi-byte fields little-endian. The decoder checks everything before trusting a
// byte of the payload, and rejects non-finite numbers.
#pragma once

#include "firmware/control/agent_state.hpp"

#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>

namespace antsm::protocol {

inline constexpr std::uint8_t kAgentPacketVersion = 1;
inline constexpr std::size_t kAgentHeaderBytes = 20;
inline constexpr std::size_t kAgentStateBytes = 21 * 8 + 4 * 8;
inline constexpr std::size_t kForceParameterCount = 27;
inline constexpr std::size_t kAgentPacketBytes = kAgentHeaderBytes + kAgentStateBytes + 4;
inline constexpr std::size_t kAgentPacketMaxBytes = kAgentPacketBytes + kForceParameterCount * 8;
inline constexpr std::uint8_t kFlagForce = 0x01;

struct AgentPacket {
  std::uint8_t sender = 0;
  std::uint32_t sequence = 0;
  TimeNs sent = 0;
  control::AgentState state{};
  bool has_force = false;
  std::array<double, kForceParameterCount> force{};
};

enum class PacketError : std::uint8_t {
  kNone,
  kTooShort,
  kBadMagic,
  kUnknownVersion,
  kUnknownFlags,
  kLengthMismatch,
  kBadChecksum,
  kNonFinite,
};

constexpr std::uint32_t crc32(std::span<const std::uint8_t> bytes) {
  std::uint32_t c = 0xFFFFFFFFU;
  for (std::uint8_t b : bytes) {
    c ^= b;
    for (int k = 0; k < 8; ++k) {
      c = (c & 1U) != 0 ? (c >> 1U) ^ 0xEDB88320U : c >> 1U;
    }
  }
  return ~c;
}

namespace detail {

class Writer {
 public:
  explicit Writer(std::span<std::uint8_t> out) : out_(out) {}
  void u(std::uint64_t v, std::size_t bytes) {
    for (std::size_t k = 0; k < bytes; ++k) {
      out_[at_++] = static_cast<std::uint8_t>((v >> (8U * k)) & 0xFFU);
    }
  }
  void f64(double v) { u(std::bit_cast<std::uint64_t>(v), 8); }
  std::size_t size() const { return at_; }

 private:
  std::span<std::uint8_t> out_;
  std::size_t at_ = 0;
};

class Reader {
 public:
  explicit Reader(std::span<const std::uint8_t> in) : in_(in) {}
  std::uint64_t u(std::size_t bytes) {
    std::uint64_t v = 0;
    for (std::size_t k = 0; k < bytes; ++k) {
      v |= static_cast<std::uint64_t>(in_[at_++]) << (8U * k);
    }
    return v;
  }
  double f64() { return std::bit_cast<double>(u(8)); }

 private:
  std::span<const std::uint8_t> in_;
  std::size_t at_ = 0;
};

}  // namespace detail

// Encodes into out (at least kAgentPacketMaxBytes); returns the packet length.
inline std::size_t encode_agent_packet(const AgentPacket& p,
                                       std::span<std::uint8_t, kAgentPacketMaxBytes> out) {
  const std::size_t length = p.has_force ? kAgentPacketMaxBytes : kAgentPacketBytes;
  detail::Writer w(out);
  w.u(0x41, 1);
  w.u(0x4E, 1);
  w.u(kAgentPacketVersion, 1);
  w.u(p.has_force ? kFlagForce : 0U, 1);
  w.u(p.sender, 1);
  w.u(0, 1);
  w.u(length, 2);
  w.u(p.sequence, 4);
  w.u(static_cast<std::uint64_t>(p.sent), 8);
  for (const Vec7* v : {&p.state.pose, &p.state.pose_rate, &p.state.pose_accel}) {
    for (int k = 0; k < 7; ++k) {
      w.f64((*v)(k));
    }
  }
  w.f64(p.state.energy_index);
  w.f64(p.state.theta_hat);
  w.f64(p.state.regressor);
  w.f64(p.state.inertia_pinv_norm);
  if (p.has_force) {
    for (double v : p.force) {
      w.f64(v);
    }
  }
  const std::uint32_t crc = crc32(std::span<const std::uint8_t>(out.data(), w.size()));
  w.u(crc, 4);
  return w.size();
}

struct DecodedPacket {
  PacketError error = PacketError::kNone;
  AgentPacket packet{};
};

inline DecodedPacket decode_agent_packet(std::span<const std::uint8_t> in) {
  DecodedPacket d;
  if (in.size() < kAgentPacketBytes) {
    d.error = PacketError::kTooShort;
    return d;
  }
  if (in[0] != 0x41 || in[1] != 0x4E) {
    d.error = PacketError::kBadMagic;
    return d;
  }
  if (in[2] != kAgentPacketVersion) {
    d.error = PacketError::kUnknownVersion;
    return d;
  }
  const std::uint8_t flags = in[3];
  if ((flags & ~kFlagForce) != 0 || in[5] != 0) {
    d.error = PacketError::kUnknownFlags;
    return d;
  }
  const std::size_t length =
      static_cast<std::size_t>(in[6]) | (static_cast<std::size_t>(in[7]) << 8U);
  const std::size_t expected = (flags & kFlagForce) != 0 ? kAgentPacketMaxBytes : kAgentPacketBytes;
  if (length != expected || in.size() != expected) {
    d.error = PacketError::kLengthMismatch;
    return d;
  }
  detail::Reader crc_in(in.subspan(length - 4, 4));
  if (crc32(in.first(length - 4)) != static_cast<std::uint32_t>(crc_in.u(4))) {
    d.error = PacketError::kBadChecksum;
    return d;
  }
  detail::Reader r(in.subspan(4));
  AgentPacket& p = d.packet;
  p.sender = static_cast<std::uint8_t>(r.u(1));
  r.u(3);  // reserved, length
  p.sequence = static_cast<std::uint32_t>(r.u(4));
  p.sent = static_cast<TimeNs>(r.u(8));
  for (Vec7* v : {&p.state.pose, &p.state.pose_rate, &p.state.pose_accel}) {
    for (int k = 0; k < 7; ++k) {
      (*v)(k) = r.f64();
    }
  }
  p.state.energy_index = r.f64();
  p.state.theta_hat = r.f64();
  p.state.regressor = r.f64();
  p.state.inertia_pinv_norm = r.f64();
  p.has_force = (flags & kFlagForce) != 0;
  if (p.has_force) {
    for (double& v : p.force) {
      v = r.f64();
    }
  }
  bool finite = p.state.pose.allFinite() && p.state.pose_rate.allFinite() &&
                p.state.pose_accel.allFinite() && std::isfinite(p.state.energy_index) &&
                std::isfinite(p.state.theta_hat) && std::isfinite(p.state.regressor) &&
                std::isfinite(p.state.inertia_pinv_norm);
  for (double v : p.force) {
    finite = finite && std::isfinite(v);
  }
  if (!finite) {
    d.error = PacketError::kNonFinite;
  }
  return d;
}

// Receiver-side ordering: accepts a packet only if its sequence number is newer than the
// last accepted one (serial-number arithmetic, RFC 1982, so the 32-bit counter may wrap).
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
