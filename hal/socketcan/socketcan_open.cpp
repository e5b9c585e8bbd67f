// open_port(): the CAN_RAW socket of a SocketCAN interface, configured (filters, error
// frames, time stamps, loopback, buffers) and bound, or the reason it could not be, with the
// interface's name and the errno text (socketcan_port.hpp).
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

namespace {

// --- failures of open_port() -------------------------------------------------------------

struct Failure {
  int error_number = 0;
  std::string text;
};

// "No such device (ENODEV)".
std::string errno_text(int error_number) {
  std::string text = std::system_category().message(error_number);
  if (const char* name = ::strerrorname_np(error_number); name != nullptr) {
    text += " (";
    text += name;
    text += ")";
  }
  return text;
}

Failure failure(const std::string& interface, std::string_view what, int error_number,
                std::string_view expected) {
  std::string text = "socketcan: interface '" + interface + "': ";
  text += what;
  text += ": " + errno_text(error_number) + "; expected ";
  text += expected;
  return Failure{error_number, std::move(text)};
}

std::optional<Failure> check_options(const PortOptions& o) {
  if (o.interface.empty() || o.interface.size() >= IFNAMSIZ) {
    return failure(o.interface,
                   "the interface name has " + std::to_string(o.interface.size()) + " characters",
                   EINVAL, "1 to " + std::to_string(IFNAMSIZ - 1) + " characters, e.g. vcan0");
  }
  if (o.send_buffer_bytes < 0 || o.receive_buffer_bytes < 0) {
    return failure(o.interface,
                   "send_buffer_bytes " + std::to_string(o.send_buffer_bytes) +
                       ", receive_buffer_bytes " + std::to_string(o.receive_buffer_bytes),
                   EINVAL, "0 (the kernel's default) or a size in bytes");
  }
  return std::nullopt;
}

Failure socket_failure(const std::string& interface, int error_number) {
  constexpr std::string_view kWhat = "cannot open a CAN_RAW socket";
  switch (error_number) {
    case EAFNOSUPPORT:
      return failure(interface, kWhat, error_number,
                     "a kernel with SocketCAN (CONFIG_CAN, module 'can'); this kernel has no CAN "
                     "support (on such a host, run SocketCAN code in a VM)");
    case EPROTONOSUPPORT:
      return failure(interface, kWhat, error_number,
                     "the CAN_RAW protocol in the kernel (CONFIG_CAN_RAW, module 'can_raw')");
    case EACCES:
    case EPERM:
      return failure(interface, "cannot open a CAN_RAW socket (permission denied)", error_number,
                     "a process allowed to open CAN sockets (no seccomp, LSM or container "
                     "policy forbidding AF_CAN)");
    default:
      return failure(interface, kWhat, error_number, "socket(PF_CAN, SOCK_RAW, CAN_RAW) to work");
  }
}

// --- the socket --------------------------------------------------------------------------

// Owns a file descriptor until it is handed to a Port.
class UniqueFd {
 public:
  explicit UniqueFd(int fd) : fd_(fd) {}
  UniqueFd(const UniqueFd&) = delete;
  UniqueFd& operator=(const UniqueFd&) = delete;
  UniqueFd(UniqueFd&&) = delete;
  UniqueFd& operator=(UniqueFd&&) = delete;
  ~UniqueFd() {
    if (fd_ >= 0) {
      ::close(fd_);
    }
  }
  int get() const { return fd_; }
  int release() { return std::exchange(fd_, -1); }

 private:
  int fd_ = -1;
};

template <typename T>
bool set_option(int fd, int level, int name, const T& value) {
  return ::setsockopt(fd, level, name, &value, sizeof(T)) == 0;
}

struct IntOption {
  int level = 0;
  int name = 0;
  int value = 0;
  std::string_view what;
};

std::optional<Failure> configure(int fd, const PortOptions& o) {
  const std::array<IntOption, 4> always{{
      {SOL_CAN_RAW, CAN_RAW_LOOPBACK, 1, "setsockopt(CAN_RAW_LOOPBACK, 1)"},
      {SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, o.receive_own_frames ? 1 : 0,
       "setsockopt(CAN_RAW_RECV_OWN_MSGS)"},
      {SOL_SOCKET, SO_TIMESTAMPNS, 1, "setsockopt(SO_TIMESTAMPNS, 1)"},
      {SOL_SOCKET, SO_RXQ_OVFL, 1, "setsockopt(SO_RXQ_OVFL, 1)"},
  }};
  for (const IntOption& opt : always) {
    if (!set_option(fd, opt.level, opt.name, opt.value)) {
      return failure(o.interface, opt.what, errno, "a SocketCAN kernel that supports it");
    }
  }
  if (!set_option(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, kErrorMask)) {
    return failure(o.interface, "setsockopt(CAN_RAW_ERR_FILTER)", errno,
                   "a SocketCAN kernel that supports error frames");
  }
  const std::array<IntOption, 2> sizes{{
      {SOL_SOCKET, SO_SNDBUF, o.send_buffer_bytes, "setsockopt(SO_SNDBUF)"},
      {SOL_SOCKET, SO_RCVBUF, o.receive_buffer_bytes, "setsockopt(SO_RCVBUF)"},
  }};
  for (const IntOption& opt : sizes) {
    if (opt.value > 0 && !set_option(fd, opt.level, opt.name, opt.value)) {
      return failure(o.interface, std::string(opt.what) + " = " + std::to_string(opt.value), errno,
                     "a buffer size the kernel accepts");
    }
  }
  return std::nullopt;
}

// The one place the BSD socket API needs a cast: bind() takes the generic struct sockaddr,
// which struct sockaddr_can extends (same leading address-family field, as POSIX specifies
// for every sockaddr_* type); the kernel reads it back as sockaddr_can by that family.
int bind_can(int fd, const sockaddr_can& address) {
  // NOLINTNEXTLINE(cppcoreguidelines-pro-type-reinterpret-cast): bind() takes a sockaddr
  return ::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address);
}

std::optional<Failure> bind_to_interface(int fd, const std::string& interface) {
  const unsigned index = ::if_nametoindex(interface.c_str());
  if (index == 0) {
    const int err = errno;
    return failure(interface, "the interface does not exist", err,
                   "an existing CAN interface, e.g. `ip link add dev " + interface +
                       " type vcan && ip link set up " + interface + "`");
  }
  sockaddr_can address{};
  address.can_family = AF_CAN;
  address.can_ifindex = static_cast<int>(index);
  if (bind_can(fd, address) != 0) {
    const int err = errno;
    if (err == ENODEV) {
      return failure(interface, "bind() refused: it is not a CAN interface", err,
                     "a CAN or vcan interface (ip -details link show " + interface + ")");
    }
    return failure(interface, "bind()", err, "the socket to bind to the interface");
  }
  // The kernel binds to a down interface and reports it as a pending socket error.
  int pending = 0;
  socklen_t length = sizeof pending;
  if (::getsockopt(fd, SOL_SOCKET, SO_ERROR, &pending, &length) == 0 && pending != 0) {
    return failure(interface, pending == ENETDOWN ? "the interface is down" : "after bind()",
                   pending, "an interface that is up (ip link set up " + interface + ")");
  }
  return std::nullopt;
}

// --- receiving ---------------------------------------------------------------------------

OpenResult fail(Failure f) {
  OpenResult result;
  result.error_number = f.error_number;
  result.error = std::move(f.text);
  return result;
}
}  // namespace

OpenResult open_port(const PortOptions& options) {
  if (auto f = check_options(options)) {
    return fail(std::move(*f));
  }
  UniqueFd fd{::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW)};
  if (fd.get() < 0) {
    return fail(socket_failure(options.interface, errno));
  }
  if (auto f = configure(fd.get(), options)) {
    return fail(std::move(*f));
  }
  if (auto f = bind_to_interface(fd.get(), options.interface)) {
    return fail(std::move(*f));
  }
  OpenResult result;
  result.port = std::make_unique<Port>(Port::Key{}, fd.release(), options.interface);
  return result;
}

}  // namespace antsm::hal::socketcan
