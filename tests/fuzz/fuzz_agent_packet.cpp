// fuzz_agent_packet: every authenticated agent-message decoder on arbitrary datagrams, the
// inbox on them, and ReplayWindow on arbitrary (epoch, sequence) counters. Checks:
//  - each decoder reports the first defect in the documented order (size, magic, version,
//    known type, expected type, length, tag, non-finite number, flag byte), computed here from
//    the layout table in agent_messages.hpp and the link's key;
//  - round trip: whatever decodes re-encodes to exactly the bytes received;
//  - an inbox with open time and plausibility bounds accepts exactly what its decoder accepts
//    from its sender for its receiver, counts every rejection once, and rejects the same bytes
//    again (replay); with the default bounds whatever it accepts is plausible;
//  - ReplayWindow accepts a counter exactly when it is newer than the newest accepted or within
//    the window and not accepted before (a reference model of every counter accepted).
// Input: a mode byte, then the datagram. Mode bit 0 repairs the header (magic, version, a
// known type, length and size for that type), bit 1 re-signs it with the test key, so that the
// fuzzer also reaches the body checks; the datagram is decoded raw and repaired. The
// datagram's bytes are also read as (epoch, sequence) pairs near the sequence wrap.
#include "firmware/protocol/agent_inbox.hpp"
#include "firmware/protocol/agent_messages.hpp"
#include "tests/fuzz/fuzz_support.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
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
  return 24 + n + 16;
}

LinkAuth fuzz_auth() {
  LinkAuth a;
  a.key.fill(0xA5);
  a.keyed = true;
  return a;
}

bool tag_ok(std::span<const std::uint8_t> b, std::size_t length) {
  std::array<std::uint8_t, 16> tag{};
  blake2b(fuzz_auth().key, b.first(length - 16), tag);
  return std::equal(tag.begin(), tag.end(), b.begin() + static_cast<std::ptrdiff_t>(length - 16));
}

PacketError expected_error(std::span<const std::uint8_t> b, std::uint8_t want_type) {
  if (b.size() < 40) {
    return PacketError::kTooShort;
  }
  if (b[0] != 'A' || b[1] != 'N') {
    return PacketError::kBadMagic;
  }
  if (b[2] != 3) {
    return PacketError::kUnknownVersion;
  }
  if (b[3] < 1 || b[3] > 6) {
    return PacketError::kUnknownType;
  }
  if (b[3] != want_type) {
    return PacketError::kUnexpectedType;
  }
  const std::size_t want = packet_length(want_type);
  if (static_cast<std::size_t>(b[6] | (b[7] << 8U)) != want || b.size() != want) {
    return PacketError::kLengthMismatch;
  }
  if (!tag_ok(b, want)) {
    return PacketError::kBadTag;
  }
  bool finite = true;
  bool flags = true;
  std::size_t at = 24;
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

InboxPolicy open_policy(std::uint8_t receiver) {
  InboxPolicy p;
  p.auth = fuzz_auth();
  p.receiver = receiver;
  p.max_age_ns = std::numeric_limits<TimeNs>::max();
  p.max_lead_ns = std::numeric_limits<TimeNs>::max();
  constexpr double kAny = std::numeric_limits<double>::infinity();
  p.bounds = PlausibilityBounds{kAny, kAny, kAny, kAny, kAny, kAny, kAny};
  return p;
}

template <typename M>
void check_decode(std::span<const std::uint8_t> b) {
  AgentHeader h;
  M m{};
  const PacketError e = decode_agent_message(b, fuzz_auth(), h, m);
  const PacketError want = expected_error(b, static_cast<std::uint8_t>(M::kType));
  FUZZ_CHECK(e == want, "type %d: error %d, expected %d (size %zu)", static_cast<int>(M::kType),
             static_cast<int>(e), static_cast<int>(want), b.size());
  // The inbox of the packet's own sender and receiver takes it exactly when the decoder does.
  const std::uint8_t sender = b.size() > 5 ? b[4] : 0;
  const std::uint8_t receiver = b.size() > 5 ? b[5] : 0;
  const TimeNs now = e == PacketError::kNone ? h.sent : 0;
  AgentInbox<M> inbox(sender, open_policy(receiver));
  const InboxResult r = inbox.accept(b, now);
  FUZZ_CHECK((r == InboxResult::kAccepted) == (e == PacketError::kNone), "inbox: %d, decoder %d",
             static_cast<int>(r), static_cast<int>(e));
  FUZZ_CHECK(inbox.counters().rejected + inbox.counters().accepted == 1, "inbox counted twice");
  if (e != PacketError::kNone) {
    return;
  }
  AgentInbox<M> foreign(static_cast<std::uint8_t>(h.sender + 1), open_policy(receiver));
  FUZZ_CHECK(foreign.accept(b, now) == InboxResult::kRejected, "another sender's inbox accepted");
  AgentInbox<M> elsewhere(sender, open_policy(static_cast<std::uint8_t>(receiver + 1)));
  FUZZ_CHECK(elsewhere.accept(b, now) == InboxResult::kRejected, "another receiver accepted");
  FUZZ_CHECK(inbox.accept(b, now) == InboxResult::kRejected, "a replay was accepted");
  InboxPolicy bounded = open_policy(receiver);
  bounded.bounds = PlausibilityBounds{};
  AgentInbox<M> checked(sender, bounded);
  if (checked.accept(b, now) == InboxResult::kAccepted) {
    FUZZ_CHECK(plausible(checked.message(), PlausibilityBounds{}), "implausible state accepted");
  }
  std::array<std::uint8_t, kAgentPacketMaxBytes> out{};
  const std::size_t n = encode_agent_message(h, m, fuzz_auth(), out);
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
    p[2] = 3;
    p[3] = static_cast<std::uint8_t>(1 + p[3] % 6);
    size = packet_length(p[3]);
    p[6] = static_cast<std::uint8_t>(size & 0xFFU);
    p[7] = static_cast<std::uint8_t>(size >> 8U);
  }
  if ((mode & 0x02U) != 0 && size >= 16) {
    std::array<std::uint8_t, 16> tag{};
    blake2b(fuzz_auth().key, std::span<const std::uint8_t>(p.data(), size - 16), tag);
    std::copy(tag.begin(), tag.end(), p.begin() + static_cast<std::ptrdiff_t>(size - 16));
  }
  return size;
}

// Pairs of bytes as (epoch 0-3, sequence 2^32 - 64 + b, wrapping): reordering, duplicates,
// the window's edge, the wrap and epoch changes all within a few hundred counters.
void check_replay_window(std::span<const std::uint8_t> b) {
  std::array<std::uint64_t, 256> accepted{};
  std::size_t count = 0;
  std::uint64_t top = 0;
  ReplayWindow w;
  for (std::size_t at = 0; at + 2 <= b.size() && count < accepted.size(); at += 2) {
    const auto epoch = static_cast<std::uint32_t>(b[at] & 3U);
    const std::uint32_t seq = 0xFFFFFFC0U + b[at + 1];
    const std::uint64_t c = ReplayWindow::counter(epoch, seq);
    bool seen = false;
    for (std::size_t k = 0; k < count; ++k) {
      seen = seen || accepted[k] == c;
    }
    const bool fresh = count == 0 || c > top || (top - c < ReplayWindow::kWindow && !seen);
    const PacketError e = w.check(epoch, seq);
    FUZZ_CHECK((e == PacketError::kNone) == fresh, "counter %llu (top %llu): %d",
               static_cast<unsigned long long>(c), static_cast<unsigned long long>(top),
               static_cast<int>(e));
    if (e == PacketError::kNone) {
      w.commit(epoch, seq);
      accepted[count++] = c;
      top = c > top || count == 1 ? c : top;
    }
  }
}

}  // namespace
}  // namespace antsm::fuzz

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace antsm::fuzz;
  if (size == 0 || size > 1 + antsm::protocol::kAgentPacketMaxBytes + 64) {
    return -1;  // not worth keeping: datagrams are at most 393 bytes
  }
  const std::uint8_t mode = data[0];
  const std::span<const std::uint8_t> raw(data + 1, size - 1);
  check_all(raw);
  check_replay_window(raw);
  std::array<std::uint8_t, antsm::protocol::kAgentPacketMaxBytes> fixed{};
  const std::size_t n = raw.size() < fixed.size() ? raw.size() : fixed.size();
  std::memcpy(fixed.data(), raw.data(), n);
  const std::size_t repaired = repair(fixed, n, mode);
  check_all(std::span<const std::uint8_t>(fixed.data(), repaired));
  return 0;
}
