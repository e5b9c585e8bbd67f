#include "hal/udp/udp_link.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>

namespace antsm::hal::udp {

namespace {

using SockaddrBytes = std::array<std::uint8_t, 16>;
static_assert(sizeof(sockaddr_in) == sizeof(SockaddrBytes));

std::string describe(const Endpoint& e) {
  return e.address + ":" + std::to_string(e.port);
}

std::string errno_text(int e) {
  return {std::strerror(e)};
}

bool to_sockaddr(const Endpoint& e, sockaddr_in& out) {
  out = sockaddr_in{};
  out.sin_family = AF_INET;
  out.sin_port = htons(e.port);
  return inet_pton(AF_INET, e.address.c_str(), &out.sin_addr) == 1;
}

SockaddrBytes to_bytes(const sockaddr_in& a) {
  SockaddrBytes b{};
  std::memcpy(b.data(), &a, sizeof a);
  return b;
}

std::int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

}  // namespace

OpenResult open_link(const LinkOptions& options) {
  OpenResult r;
  sockaddr_in local{};
  if (!to_sockaddr(options.local, local)) {
    r.error = "udp: local address '" + options.local.address + "' is not a dotted IPv4 address";
    return r;
  }
  std::vector<SockaddrBytes> peers;
  for (const Endpoint& p : options.peers) {
    sockaddr_in a{};
    if (!to_sockaddr(p, a) || p.port == 0) {
      r.error = "udp: peer '" + describe(p) + "' is not a dotted IPv4 address with a port 1-65535";
      return r;
    }
    peers.push_back(to_bytes(a));
  }
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    r.error = "udp: cannot open a UDP socket: " + errno_text(errno);
    return r;
  }
  // NOLINTNEXTLINE(cppcoreguidelines-pro-type-reinterpret-cast): bind() takes a sockaddr
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&local), sizeof local) != 0) {
    const int e = errno;
    ::close(fd);
    r.error = "udp: cannot bind " + describe(options.local) + ": " + errno_text(e) +
              "; expected a free local port on an address of this host";
    return r;
  }
  r.link = std::make_unique<Link>(Link::Key{}, fd, std::move(peers));
  return r;
}

Link::Link(Key /*key*/, int fd, std::vector<std::array<std::uint8_t, 16>> peers)
    : fd_(fd), peers_(std::move(peers)) {}

Link::~Link() {
  if (fd_ >= 0) {
    ::close(fd_);
  }
}

LinkSendResult Link::send(std::span<const std::uint8_t> bytes) {
  if (bytes.size() > kMaxDatagramBytes) {
    return LinkSendResult::kTooLong;
  }
  LinkSendResult result = LinkSendResult::kQueued;
  for (const SockaddrBytes& p : peers_) {
    sockaddr_in to{};
    std::memcpy(&to, p.data(), sizeof to);
    // NOLINTNEXTLINE(cppcoreguidelines-pro-type-reinterpret-cast): sendto() takes a sockaddr
    const auto* address = reinterpret_cast<const sockaddr*>(&to);
    const ssize_t n = ::sendto(fd_, bytes.data(), bytes.size(), MSG_DONTWAIT, address, sizeof to);
    if (n < 0) {
      const bool full = errno == EAGAIN || errno == ENOBUFS;
      counters_.refused += full ? 1U : 0U;
      result = full ? LinkSendResult::kQueueFull : LinkSendResult::kDown;
      continue;
    }
    ++counters_.sent;
  }
  return result;
}

bool Link::receive(Datagram& out) {
  for (;;) {
    // MSG_TRUNC: the return value is the datagram's real length, so an oversize one is seen.
    sockaddr_in from{};
    socklen_t from_len = sizeof from;
    // NOLINTNEXTLINE(cppcoreguidelines-pro-type-reinterpret-cast): recvfrom() takes a sockaddr
    auto* from_address = reinterpret_cast<sockaddr*>(&from);
    const ssize_t n = ::recvfrom(fd_, out.bytes.data(), out.bytes.size(), MSG_DONTWAIT | MSG_TRUNC,
                                 from_address, &from_len);
    if (n < 0) {
      return false;  // EAGAIN: nothing there; other errors: nothing usable either
    }
    if (static_cast<std::size_t>(n) > out.bytes.size()) {
      ++counters_.truncated;
      continue;
    }
    out.size = static_cast<std::size_t>(n);
    out.timestamp_ns = monotonic_ns();
    // The source, kept for the inbox to check against the sender's configured address.
    out.source = DatagramSource{};
    if (from_len == sizeof from && from.sin_family == AF_INET) {
      out.source = DatagramSource{ntohl(from.sin_addr.s_addr), ntohs(from.sin_port), true};
    }
    ++counters_.received;
    return true;
  }
}

std::optional<DatagramSource> source_of(const Endpoint& e) {
  sockaddr_in a{};
  if (!to_sockaddr(e, a)) {
    return std::nullopt;
  }
  return DatagramSource{ntohl(a.sin_addr.s_addr), e.port, true};
}

std::uint16_t Link::local_port() const {
  sockaddr_in a{};
  socklen_t len = sizeof a;
  // NOLINTNEXTLINE(cppcoreguidelines-pro-type-reinterpret-cast): getsockname() takes a sockaddr
  if (::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len) != 0) {
    return 0;
  }
  return ntohs(a.sin_port);
}

}  // namespace antsm::hal::udp
