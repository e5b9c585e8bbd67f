// The inter-agent network link as an agent sees it: non-blocking datagrams, each one encoded
// agent packet (firmware/protocol/agent_packet.hpp), finite queues, receive time stamps. On
// the fast path an agent takes an AgentLink as a template parameter (the concept); wiring
// code may use the virtual AgentLinkPort. Backends: hal/udp (UDP/IP between hosts or
// processes); the SIL's network model (sil/net) carries the same bytes with its delays and
// Gilbert-Elliott loss.
#pragma once

#include <array>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <span>

namespace antsm::hal {

// Larger than the largest agent packet (protocol::kAgentPacketMaxBytes = 377; checked in
// firmware/protocol/instantiations.cpp).
inline constexpr std::size_t kMaxDatagramBytes = 512;

// Where a datagram came from, on transports that have addresses (UDP: IPv4 and port, host
// byte order); known false elsewhere (the SIL's channels are point to point).
struct DatagramSource {
  std::uint32_t ipv4 = 0;
  std::uint16_t port = 0;
  bool known = false;
  friend bool operator==(const DatagramSource&, const DatagramSource&) = default;
};

struct Datagram {
  std::array<std::uint8_t, kMaxDatagramBytes> bytes{};
  std::size_t size = 0;
  std::int64_t timestamp_ns = 0;  // receive time (CLOCK_MONOTONIC or simulation), 0 if unknown
  DatagramSource source{};
};

enum class LinkSendResult : std::uint8_t {
  kQueued,     // handed to every peer's path
  kQueueFull,  // the transmit queue refused it (counted by the backend)
  kTooLong,    // more than kMaxDatagramBytes: not sent
  kDown,       // the link cannot send at all
};

template <typename L>
concept AgentLink = requires(L& l, std::span<const std::uint8_t> bytes, Datagram& out) {
  { l.send(bytes) } -> std::same_as<LinkSendResult>;
  { l.receive(out) } -> std::same_as<bool>;  // false: nothing there
};

// The same contract behind a virtual interface, for set-up and wiring.
class AgentLinkPort {
 public:
  AgentLinkPort() = default;
  AgentLinkPort(const AgentLinkPort&) = delete;
  AgentLinkPort& operator=(const AgentLinkPort&) = delete;
  AgentLinkPort(AgentLinkPort&&) = delete;
  AgentLinkPort& operator=(AgentLinkPort&&) = delete;
  virtual ~AgentLinkPort() = default;

  virtual LinkSendResult send(std::span<const std::uint8_t> bytes) = 0;
  virtual bool receive(Datagram& out) = 0;
};

}  // namespace antsm::hal
