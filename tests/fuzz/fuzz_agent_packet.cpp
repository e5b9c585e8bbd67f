// fuzz_agent_packet: every agent-message decoder on arbitrary datagrams, the inbox on them,
// and SequenceFilter on arbitrary sequence numbers. Checks:
//  - each decoder reports the first defect in the documented order (size, magic, version,
//    known type, expected type, reserved byte, length, CRC-32, non-finite number, flag byte),
//    computed here independently from the layout table in agent_messages.hpp;
//  - round trip: whatever decodes re-encodes to exactly the bytes received;
//  - the inbox accepts exactly what its decoder accepts from its sender, holds the newest
//    sender time stamp and counts every rejection once;
//  - SequenceFilter accepts exactly the serial-number-newer packets (RFC 1982), counts the
//    rest, never accepts the last accepted number again nor any number accepted within the
//    last half of the sequence space.
// Input: a mode byte, then the datagram. Mode bit 0 repairs the header (magic, version, a
// known type, reserved byte, length and size for that type), bit 1 the CRC, so that the
// fuzzer also reaches the body checks; the datagram is decoded raw and repaired. The
// datagram's bytes are also read as little-endian u32 sequence numbers.
#include "firmware/protocol/agent_inbox.hpp"
#include "firmware/protocol/agent_messages.hpp"
#include "tests/fuzz/fuzz_support.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <string_view>

namespace antsm::fuzz {
namespace {

using namespace antsm::protocol;

std::uint32_t le32(std::span<const std::uint8_t> b, std::size_t at) {
  return static_cast<std::uint32_t>(b[at]) | (static_cast<std::uint32_t>(b[at + 1]) << 8U) |
         (static_cast<std::uint32_t>(b[at + 2]) << 16U) |
         (static_cast<std::uint32_t>(b[at + 3]) << 24U);
}

// The body of each type as written in agent_messages.hpp: d float64, q int64, b flag byte.
std::string_view layout(std::uint8_t type) {
  static constexpr std::string_view kState = "ddddddddddddddddddddddddd";  // 25
  switch (type) {
    case 1:
      return kState;
    case 2:
      return "dddddddddddddddddddddddddddd";  // 25 + 3
    case 3:
      return "dddddddddddddddqbdddddd";  // Theta 9, x 3, x_dot 3, stamp, valid, f_e 3, q 3
    case 4:
      return "ddddddddddddddddddd";  // 19
    case 5:
      return "ddddddddddddddddddddddddddddddqb";  // Theta 18, X 6, x_dot 6, stamp, valid
    case 6: {
      static const std::string kForward = std::string(19 + 19 + 6, 'd') + "b";  // + valid
      return kForward;
    }
    default:
      return "";
  }
}

std::size_t packet_length(std::uint8_t type) {
  std::size_t n = 0;
  for (char c : layout(type)) {
    n += c == 'b' ? 1 : 8;
  }
  return 20 + n + 4;
}

PacketError expected_error(std::span<const std::uint8_t> b, std::uint8_t want_type) {
  if (b.size() < 24) {
    return PacketError::kTooShort;
  }
  if (b[0] != 'A' || b[1] != 'N') {
    return PacketError::kBadMagic;
  }
  if (b[2] != 2) {
    return PacketError::kUnknownVersion;
  }
  if (b[3] < 1 || b[3] > 6) {
    return PacketError::kUnknownType;
  }
  if (b[3] != want_type) {
    return PacketError::kUnexpectedType;
  }
  if (b[5] != 0) {
    return PacketError::kReservedNotZero;
  }
  const std::size_t want = packet_length(want_type);
  if (static_cast<std::size_t>(b[6] | (b[7] << 8U)) != want || b.size() != want) {
    return PacketError::kLengthMismatch;
  }
  if (crc32(b.first(want - 4)) != le32(b, want - 4)) {
    return PacketError::kBadChecksum;
  }
  bool finite = true;
  bool flags = true;
  std::size_t at = 20;
  for (char c : layout(want_type)) {
    if (c == 'b') {
      flags = flags && b[at] <= 1;
      at += 1;
      continue;
    }
    if (c == 'd') {
      const std::uint64_t bits = le32(b, at) | (static_cast<std::uint64_t>(le32(b, at + 4)) << 32U);
      double v = 0.0;
      std::memcpy(&v, &bits, sizeof v);
      finite = finite && std::isfinite(v);
    }
    at += 8;
  }
  if (!finite) {
    return PacketError::kNonFinite;
  }
  return flags ? PacketError::kNone : PacketError::kBadFlag;
}

template <typename M>
void check_decode(std::span<const std::uint8_t> b) {
  AgentHeader h;
  M m{};
  const PacketError e = decode_agent_message(b, h, m);
  const PacketError want = expected_error(b, static_cast<std::uint8_t>(M::kType));
  FUZZ_CHECK(e == want, "type %d: error %d, expected %d (size %zu)", static_cast<int>(M::kType),
             static_cast<int>(e), static_cast<int>(want), b.size());
  // The inbox of the packet's own sender takes it exactly when the decoder does.
  AgentInbox<M> inbox(b.size() > 4 ? b[4] : 0);
  const InboxResult r = inbox.accept(b);
  FUZZ_CHECK((r == InboxResult::kAccepted) == (e == PacketError::kNone), "inbox: %d, decoder %d",
             static_cast<int>(r), static_cast<int>(e));
  FUZZ_CHECK(inbox.counters().rejected + inbox.counters().accepted == 1, "inbox counted twice");
  if (e != PacketError::kNone) {
    return;
  }
  AgentInbox<M> foreign(static_cast<std::uint8_t>(h.sender + 1));
  FUZZ_CHECK(foreign.accept(b) == InboxResult::kRejected, "another sender's inbox accepted");
  FUZZ_CHECK(inbox.accept(b) == InboxResult::kStale, "the same stamp twice was accepted");
  std::array<std::uint8_t, kAgentPacketMaxBytes> out{};
  const std::size_t n = encode_agent_message(h, m, out);
  FUZZ_CHECK(n == b.size(), "re-encoded %zu bytes of %zu", n, b.size());
  for (std::size_t k = 0; k < n; ++k) {
    FUZZ_CHECK(out[k] == b[k], "re-encoded byte %zu: 0x%02x, received 0x%02x", k, out[k], b[k]);
  }
}

void check_all(std::span<const std::uint8_t> b) {
  check_decode<StateMessage>(b);
  check_decode<TeleopMasterMessage>(b);
  check_decode<TeleopSlaveMessage>(b);
  check_decode<SmmsMotionMessage>(b);
  check_decode<SmmsWrenchMessage>(b);
  check_decode<SmmsForwardMessage>(b);
}

// Rewrites what mode asks for, so that later checks are reachable.
std::size_t repair(std::array<std::uint8_t, kAgentPacketMaxBytes>& p, std::size_t size,
                   std::uint8_t mode) {
  if ((mode & 0x01U) != 0) {
    p[0] = 'A';
    p[1] = 'N';
    p[2] = 2;
    p[3] = static_cast<std::uint8_t>(1 + p[3] % 6);
    p[5] = 0;
    size = packet_length(p[3]);
    p[6] = static_cast<std::uint8_t>(size & 0xFFU);
    p[7] = static_cast<std::uint8_t>(size >> 8U);
  }
  if ((mode & 0x02U) != 0 && size >= 8) {
    const std::uint32_t c = crc32(std::span<const std::uint8_t>(p.data(), size - 4));
    for (std::size_t k = 0; k < 4; ++k) {
      p[size - 4 + k] = static_cast<std::uint8_t>((c >> (8U * k)) & 0xFFU);
    }
  }
  return size;
}

void check_sequence_filter(std::span<const std::uint8_t> b) {
  struct Accepted {
    std::uint32_t seq;
    std::uint64_t unwrapped;  // position on the never-wrapping line
  };
  std::array<Accepted, 64> recent{};
  std::size_t count = 0;
  SequenceFilter filter;
  std::uint32_t dropped = 0;
  std::uint64_t unwrapped = 0;
  for (std::size_t at = 0; at + 4 <= b.size(); at += 4) {
    const std::uint32_t seq = le32(b, at);
    const Accepted* last = count > 0 ? &recent[(count - 1) % recent.size()] : nullptr;
    const auto ahead = last != nullptr ? seq - last->seq : 0U;
    const bool newer = last == nullptr || (ahead != 0 && ahead < 0x80000000U);
    const bool accepted = filter.accept(seq);
    FUZZ_CHECK(accepted == newer, "seq 0x%08x after 0x%08x: accepted %d", seq,
               last != nullptr ? last->seq : 0U, accepted);
    if (!accepted) {
      FUZZ_CHECK(filter.dropped() == ++dropped, "dropped count");
      continue;
    }
    unwrapped += ahead;
    for (std::size_t k = 0; k < count && k < recent.size(); ++k) {
      const bool in_window = unwrapped - recent[k].unwrapped < 0x80000000U;
      FUZZ_CHECK(!(in_window && recent[k].seq == seq), "duplicate 0x%08x accepted", seq);
    }
    recent[count++ % recent.size()] = {seq, unwrapped};
  }
}

}  // namespace
}  // namespace antsm::fuzz

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace antsm::fuzz;
  if (size == 0 || size > 1 + antsm::protocol::kAgentPacketMaxBytes + 64) {
    return -1;  // not worth keeping: datagrams are at most 377 bytes
  }
  const std::uint8_t mode = data[0];
  const std::span<const std::uint8_t> raw(data + 1, size - 1);
  check_all(raw);
  check_sequence_filter(raw);
  std::array<std::uint8_t, antsm::protocol::kAgentPacketMaxBytes> fixed{};
  const std::size_t n = raw.size() < fixed.size() ? raw.size() : fixed.size();
  std::memcpy(fixed.data(), raw.data(), n);
  const std::size_t repaired = repair(fixed, n, mode);
  check_all(std::span<const std::uint8_t>(fixed.data(), repaired));
  return 0;
}
