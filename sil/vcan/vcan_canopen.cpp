// antsm-vcan-canopen: the CANopen devices a third-party master meets in tests/canopen, as a
// process on a SocketCAN interface, and the line relay that master talks through.
//   --device joint-board|arm-controller [--boards N] [--node ID]: the devices of
//     sil/canopen/canopen_devices.hpp (the firmware node objects with factory set-ups), each
//     node on its own socket, in real time, until SIGINT/SIGTERM or --seconds; an arm
//     controller runs its three boards 0x11-0x13 in the process unless --boards 0 (then they
//     are another process on the bus);
//   --relay: every ID#DATA line on standard input (sil/canopen/can_lines.hpp) is sent on the
//     interface, every frame received is written to standard output as a line, until end of
//     input; a malformed line is reported on standard error with its number and ignored.
// antsm-canopen-bridge is the same devices behind the lines directly, without a CAN device.
#include "hal/socketcan/socketcan_port.hpp"
#include "sil/canopen/can_lines.hpp"
#include "sil/canopen/canopen_devices.hpp"
#include "sil/vcan/realtime.hpp"

#include <poll.h>
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <array>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using Port = antsm::hal::socketcan::Port;
using antsm::sil::vcan::monotonic_ns;
namespace canopen = antsm::sil::canopen;

struct Options {
  std::string interface = "vcan0";
  std::string device = "joint-board";
  canopen::DeviceSetUp set_up{};
  double seconds = 0.0;  // 0: until a signal
  bool relay = false;
};

std::unique_ptr<Port> open_or_die(const std::string& interface) {
  auto r = antsm::hal::socketcan::open_port({.interface = interface});
  if (!r) {
    throw std::runtime_error(r.error);
  }
  return std::move(r.port);
}

int run_devices(const Options& o) {
  std::vector<std::unique_ptr<Port>> owned;
  std::vector<Port*> ports;
  const std::size_t nodes =
      static_cast<std::size_t>(o.set_up.boards) + (o.set_up.arm_controller ? 1U : 0U);
  for (std::size_t k = 0; k < nodes; ++k) {
    owned.push_back(open_or_die(o.interface));
    ports.push_back(owned.back().get());
  }
  antsm::sil::vcan::install_stop_handlers();
  const std::int64_t t0 = monotonic_ns();
  canopen::CanopenDevices<Port> devices(ports, o.set_up, t0);
  while (!antsm::sil::vcan::stop_requested() &&
         (o.seconds <= 0.0 || monotonic_ns() - t0 < static_cast<std::int64_t>(o.seconds * 1e9))) {
    antsm::sil::vcan::wait_any(ports, devices.next_step());
    antsm::hal::Frame f;
    for (std::size_t k = 0; k < ports.size(); ++k) {
      while (ports[k]->receive(f)) {
        devices.on_frame(k, f, monotonic_ns());
      }
    }
    devices.step_until(monotonic_ns());
  }
  return 0;
}

int run_relay(const Options& o) {
  const auto port = open_or_die(o.interface);
  canopen::LineReader lines;
  std::string out;
  for (;;) {
    std::array<pollfd, 2> fds{{{STDIN_FILENO, POLLIN, 0}, {port->fd(), POLLIN, 0}}};
    if (poll(fds.data(), fds.size(), -1) < 0) {
      continue;  // a signal
    }
    if ((fds[0].revents & (POLLIN | POLLHUP)) != 0) {
      std::array<char, 4096> buf{};
      const ssize_t n = read(STDIN_FILENO, buf.data(), buf.size());
      if (n <= 0) {
        return 0;  // end of input
      }
      lines.feed({buf.data(), static_cast<std::size_t>(n)});
      for (auto line = lines.next(); line; line = lines.next()) {
        std::string why;
        if (const auto f = canopen::parse_line(*line, why)) {
          if (port->send(*f) != antsm::hal::SendResult::kQueued) {
            std::cerr << "antsm-vcan-canopen: line " << lines.number() << " '" << *line
                      << "': not sent on " << o.interface << " (transmit queue full or down)\n";
          }
        } else {
          std::cerr << "antsm-vcan-canopen: line " << lines.number() << " '" << *line
                    << "': " << why << "\n";
        }
      }
    }
    antsm::hal::Frame f;
    while (port->receive(f)) {
      if (!f.extended && !f.remote) {
        canopen::append_line(out, f);
      }
    }
    if (!out.empty()) {
      std::cout.write(out.data(), static_cast<std::streamsize>(out.size()));
      std::cout.flush();
      out.clear();
    }
  }
}

int run(int argc, char** argv) {
  CLI::App app{"antsm-vcan-canopen: the CANopen test devices on SocketCAN, or a line relay"};
  Options o;
  app.add_option("--interface", o.interface, "the CAN interface")->capture_default_str();
  app.add_flag("--relay", o.relay, "relay ID#DATA lines on stdin/stdout to and from the bus");
  app.add_option("--device", o.device, "joint-board or arm-controller")
      ->check(CLI::IsMember({"joint-board", "arm-controller"}));
  o.set_up.first_node = 0;
  app.add_option("--boards", o.set_up.boards,
                 "joint boards in this process, slots 0, 1, 2 (arm controller: 0 or 3, default 3)")
      ->check(CLI::Range(0, 3));
  app.add_option("--node", o.set_up.first_node,
                 "the node-ID (of the first board: the others follow); default 0x11, or 1")
      ->check(CLI::Range(1, 125));
  app.add_option("--seconds", o.seconds, "run time (default: until SIGINT or SIGTERM)")
      ->check(CLI::NonNegativeNumber);
  CLI11_PARSE(app, argc, argv);
  if (o.relay) {
    return run_relay(o);
  }
  o.set_up.arm_controller = o.device == "arm-controller";
  const bool boards_given = app.count("--boards") > 0;
  if (o.set_up.arm_controller) {
    if (!boards_given) {
      o.set_up.boards = 3;
    } else if (o.set_up.boards != 0 && o.set_up.boards != 3) {
      std::cerr << "antsm-vcan-canopen: --boards " << o.set_up.boards
                << ": an arm controller runs its three boards or none; expected 0 or 3\n";
      return 2;
    }
  } else if (o.set_up.boards == 0) {
    std::cerr << "antsm-vcan-canopen: --boards 0: a joint-board device needs 1-3 boards\n";
    return 2;
  }
  if (o.set_up.first_node == 0) {
    o.set_up.first_node = o.set_up.arm_controller ? 0x01 : 0x11;
  }
  if (o.set_up.arm_controller && o.set_up.first_node >= canopen::kFirstArmBoard &&
      o.set_up.first_node <= canopen::kFirstArmBoard + 2) {
    std::cerr << "antsm-vcan-canopen: --node " << o.set_up.first_node
              << ": the arm controller's boards are 0x11-0x13; expected another node-ID\n";
    return 2;
  }
  return run_devices(o);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "antsm-vcan-canopen: " << e.what() << "\n";
  } catch (...) {
    std::cerr << "antsm-vcan-canopen: unknown error\n";
  }
  return 2;
}
