#include "hal/socketcan/socketcan_port.hpp"

#include "hal/socketcan/socketcan_codec.hpp"

#include <linux/can.h>
#include <linux/can/raw.h>
#include <linux/sock_diag.h>
#include <net/if.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <optional>
#include <string_view>
#include <system_error>
#include <utility>

namespace antsm::hal::socketcan {

static_assert(CanBus<Port>, "the fast path takes a Port as a hal::CanBus template argument");

namespace {

// --- receiving: the frame and its control messages (time stamp, socket drops) ----------

constexpr std::size_t cmsg_align(std::size_t n) {
  return (n + sizeof(std::size_t) - 1U) & ~(sizeof(std::size_t) - 1U);  // as CMSG_ALIGN
}
constexpr std::size_t kCmsgHeaderBytes = cmsg_align(sizeof(cmsghdr));
constexpr std::size_t cmsg_space(std::size_t payload) {
  return kCmsgHeaderBytes + cmsg_align(payload);
}
// Room for the two control messages a port asks for, and a little more.
constexpr std::size_t kControlBytes =
    cmsg_space(sizeof(timespec)) + cmsg_space(sizeof(std::uint32_t)) + 64U;

struct Received {
  WireFrame frame{};
  std::int64_t stamp_realtime_ns = 0;  // SCM_TIMESTAMPNS; 0: none came
  bool has_drops = false;
  std::uint32_t drops = 0;  // SO_RXQ_OVFL: the socket's drop count when the frame was queued
  int error_number = 0;
};

void read_control_message(const cmsghdr& header, std::span<const std::byte> payload, Received& rx) {
  if (header.cmsg_level != SOL_SOCKET) {
    return;
  }
  if (header.cmsg_type == SCM_TIMESTAMPNS && payload.size() >= sizeof(timespec)) {
    timespec ts{};
    std::memcpy(&ts, payload.data(), sizeof ts);
    rx.stamp_realtime_ns = static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000LL + ts.tv_nsec;
  } else if (header.cmsg_type == SO_RXQ_OVFL && payload.size() >= sizeof(std::uint32_t)) {
    std::memcpy(&rx.drops, payload.data(), sizeof rx.drops);
    rx.has_drops = true;
  }
}

// Walks the control messages with copies instead of CMSG_FIRSTHDR/CMSG_NXTHDR, whose casts
// and pointer arithmetic the guidelines forbid; the layout is the same (cmsg(3)).
void parse_control(std::span<const std::byte> control, Received& rx) {
  std::size_t offset = 0;
  while (control.size() - offset >= sizeof(cmsghdr)) {
    cmsghdr header{};
    std::memcpy(&header, control.subspan(offset).data(), sizeof header);
    if (header.cmsg_len < kCmsgHeaderBytes || header.cmsg_len > control.size() - offset) {
      return;
    }
    read_control_message(
        header, control.subspan(offset + kCmsgHeaderBytes, header.cmsg_len - kCmsgHeaderBytes), rx);
    offset += std::min(cmsg_align(header.cmsg_len), control.size() - offset);
  }
}

enum class ReadResult : std::uint8_t { kFrame, kEmpty, kFailed, kMalformed };

ReadResult read_frame(int fd, Received& rx) {
  alignas(cmsghdr) std::array<std::byte, kControlBytes> control{};
  iovec iov{};
  iov.iov_base = &rx.frame;
  iov.iov_len = sizeof rx.frame;
  msghdr msg{};
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = control.data();
  msg.msg_controllen = control.size();
  ssize_t n = ::recvmsg(fd, &msg, MSG_DONTWAIT);
  while (n < 0 && errno == EINTR) {
    n = ::recvmsg(fd, &msg, MSG_DONTWAIT);
  }
  if (n < 0) {
    if (errno == EAGAIN) {  // EWOULDBLOCK is the same value on Linux
      return ReadResult::kEmpty;
    }
    rx.error_number = errno;
    return ReadResult::kFailed;
  }
  parse_control(std::span<const std::byte>(control).first(
                    std::min<std::size_t>(msg.msg_controllen, control.size())),
                rx);
  if (static_cast<std::size_t>(n) != sizeof(WireFrame) || (msg.msg_flags & MSG_TRUNC) != 0) {
    return ReadResult::kMalformed;
  }
  return ReadResult::kFrame;
}

std::int64_t clock_ns(clockid_t clock) {
  timespec ts{};
  ::clock_gettime(clock, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000LL + ts.tv_nsec;
}

}  // namespace

// --- the port ----------------------------------------------------------------------------

Port::Port(Key /*key*/, int fd, std::string interface)
    : fd_(fd), interface_(std::move(interface)) {}

Port::~Port() {
  if (fd_ >= 0) {
    ::close(fd_);
  }
}

SendResult Port::send(const Frame& f) {
  if (!is_valid(f)) {
    return SendResult::kInvalid;  // never reaches the socket
  }
  const WireFrame wire = to_wire_frame(f);
  const ssize_t n = ::send(fd_, &wire, sizeof wire, MSG_DONTWAIT);
  if (n == static_cast<ssize_t>(sizeof wire)) {
    return SendResult::kQueued;
  }
  last_errno_ = n < 0 ? errno : EIO;  // CAN_RAW writes a frame whole or not at all
  const SendResult result = send_result_for_errno(last_errno_);
  if (result == SendResult::kMailboxesFull) {
    ++controller_.tx_rejected;
  }
  return result;
}

bool Port::receive(Frame& out) {
  for (;;) {
    Received rx;
    const ReadResult read = read_frame(fd_, rx);
    if (read == ReadResult::kEmpty) {
      refresh_socket_drops();
      return false;
    }
    if (read == ReadResult::kFailed) {
      last_errno_ = rx.error_number;  // e.g. ENETDOWN once when the interface goes down
      return false;
    }
    if (rx.has_drops) {
      note_socket_drops(rx.drops);
    }
    if (read == ReadResult::kMalformed) {
      continue;
    }
    if (is_error_frame(rx.frame)) {
      apply_error_frame(rx.frame, controller_);
      ++error_frames_;
      continue;
    }
    std::int64_t stamp_ns = 0;
    if (rx.stamp_realtime_ns != 0) {
      const std::int64_t realtime_now = clock_ns(CLOCK_REALTIME);
      const std::int64_t monotonic_now = clock_ns(CLOCK_MONOTONIC);
      stamp_ns = realtime_to_monotonic(rx.stamp_realtime_ns, realtime_now, monotonic_now);
    }
    out = from_wire_frame(rx.frame, stamp_ns);
    return true;
  }
}

BusStatus Port::status() const {
  BusStatus s = controller_;
  s.rx_overruns += socket_drops_;
  return s;
}

bool Port::set_filters(std::span<const Filter> filters) {
  if (filters.size() > kMaxFilters) {
    return false;
  }
  std::array<can_filter, kMaxFilters> raw{};
  std::size_t count = 0;
  if (filters.empty()) {
    count = 1;  // can_id 0, mask 0: everything passes (no filter at all would pass nothing)
  } else {
    std::transform(filters.begin(), filters.end(), raw.begin(), to_can_filter);
    count = filters.size();
  }
  const auto length = static_cast<socklen_t>(count * sizeof(can_filter));
  if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, raw.data(), length) != 0) {
    last_errno_ = errno;
    return false;
  }
  return true;
}

bool Port::wait(std::chrono::nanoseconds timeout) const {
  pollfd p{};
  p.fd = fd_;
  p.events = POLLIN;
  timespec limit{};
  const timespec* limit_ptr = nullptr;
  if (timeout.count() >= 0) {
    constexpr std::int64_t kNsPerS = 1'000'000'000;
    limit.tv_sec = static_cast<time_t>(timeout.count() / kNsPerS);
    limit.tv_nsec = static_cast<long>(timeout.count() % kNsPerS);
    limit_ptr = &limit;
  }
  return ::ppoll(&p, 1, limit_ptr, nullptr) > 0;
}

void Port::note_socket_drops(std::uint32_t drops) {
  // The kernel's counter only grows (modulo 2^32); keep the newest value seen.
  if (static_cast<std::int32_t>(drops - socket_drops_) > 0) {
    socket_drops_ = drops;
  }
}

void Port::refresh_socket_drops() {
  std::array<std::uint32_t, SK_MEMINFO_VARS> info{};
  socklen_t length = sizeof info;
  if (::getsockopt(fd_, SOL_SOCKET, SO_MEMINFO, info.data(), &length) == 0 &&
      length >= (SK_MEMINFO_DROPS + 1) * sizeof(std::uint32_t)) {
    note_socket_drops(info[SK_MEMINFO_DROPS]);
  }
}

}  // namespace antsm::hal::socketcan
