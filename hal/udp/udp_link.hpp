// The UDP backend of the agent link: one non-blocking UDP socket bound to a local IPv4
// address and port, sending every datagram to a fixed list of peers (the agent's neighbours
// in the communication graph). Host code only; firmware sees hal::AgentLink.
// Receive time stamps are CLOCK_MONOTONIC read when receive() takes the datagram (the clock
// of the Linux HAL; the agents' packets carry their own sender stamps). A datagram longer than
// kMaxDatagramBytes is rejected before any system call; EAGAIN/ENOBUFS are kQueueFull and counted;
// a truncated reception is dropped and counted, never handed out. Every datagram handed out
// carries its source address (Datagram::source) so that the receiving inbox can bind each
// sender to its configured endpoint (protocol::InboxPolicy::source, from source_of()).
#pragma once

#include "hal/agent_link.hpp"

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace antsm::hal::udp {

struct Endpoint {
  std::string address = "127.0.0.1";  // dotted IPv4
  std::uint16_t port = 0;
};

struct LinkOptions {
  Endpoint local{};             // port 0: any free port (see Link::local_port())
  std::vector<Endpoint> peers;  // where send() goes
};

struct LinkCounters {
  std::uint64_t sent = 0;
  std::uint64_t refused = 0;  // kQueueFull
  std::uint64_t received = 0;
  std::uint64_t truncated = 0;  // longer than kMaxDatagramBytes on reception: dropped
};

class Link;

struct OpenResult {
  std::unique_ptr<Link> link;  // null on failure
  std::string error;           // names the endpoint, the errno text and what was expected
  explicit operator bool() const { return link != nullptr; }
};

[[nodiscard]] OpenResult open_link(const LinkOptions& options);

// The DatagramSource a datagram from e carries; nullopt if e's address is not dotted IPv4.
[[nodiscard]] std::optional<DatagramSource> source_of(const Endpoint& e);

class Link final : public AgentLinkPort {
  struct Key {
    explicit Key() = default;
  };

 public:
  Link(Key key, int fd, std::vector<std::array<std::uint8_t, 16>> peers);
  Link(const Link&) = delete;
  Link& operator=(const Link&) = delete;
  Link(Link&&) = delete;
  Link& operator=(Link&&) = delete;
  ~Link() override;

  LinkSendResult send(std::span<const std::uint8_t> bytes) override;
  bool receive(Datagram& out) override;
  std::uint16_t local_port() const;
  int fd() const { return fd_; }
  const LinkCounters& counters() const { return counters_; }

 private:
  friend OpenResult open_link(const LinkOptions& options);
  int fd_ = -1;
  std::vector<std::array<std::uint8_t, 16>> peers_;  // struct sockaddr_in, as bytes
  LinkCounters counters_{};
};

}  // namespace antsm::hal::udp
