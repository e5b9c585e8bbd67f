// antsm-canopen-bridge: the project's CANopen devices, the firmware objects themselves, behind
// a line-based CAN interface on standard input and output, so that a third-party CANopen
// master (tests/canopen: node-canopen) can use them without a CAN device. One line per
// frame, both ways, in candump's compact form: `ID#DATA` (sil/canopen/can_lines.hpp).
// `--device joint-board` (the default): 1-3 joint boards; `--device arm-controller`: an arm
// controller with its three boards 0x11-0x13 on the same bus, which it boots as a CiA 302
// master before it produces SYNC (sil/canopen/canopen_devices.hpp says what each runs).
// Every frame a node sends reaches the other nodes of the process as well as standard
// output, as on one bus. Time is the process's monotonic clock: heartbeats, watchdogs and
// SDO timeouts run in real time, as on a bus. A malformed line is reported on standard
// error (with its number and what was expected) and ignored; end of input ends the process.
// The same devices on a SocketCAN interface: antsm-vcan-canopen (sil/vcan).
#include "hal/can_bus.hpp"
#include "sil/canopen/can_lines.hpp"
#include "sil/canopen/canopen_devices.hpp"

#include <poll.h>
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <array>
#include <chrono>
#include <cstdint>
#include <iostream>
#include <string>
#include <vector>

namespace {

using antsm::TimeNs;
using antsm::hal::Frame;
namespace canopen = antsm::sil::canopen;

// Frames the nodes send: a line each on standard output at the end of each pass, and a copy
// for the process's other nodes.
struct LineBus {
  std::string* out = nullptr;
  std::vector<Frame>* local = nullptr;
  antsm::hal::SendResult send(const Frame& f) const {
    local->push_back(f);
    canopen::append_line(*out, f);
    return antsm::hal::SendResult::kQueued;
  }
  static bool receive(Frame& /*out*/) { return false; }
  static antsm::hal::BusStatus status() { return {}; }
};

class Bridge {
 public:
  explicit Bridge(const canopen::DeviceSetUp& s) : devices_(buses_, s, now_ns()) {}

  // One pass: wait for input until the next millisecond step, step the nodes up to now,
  // deliver whole lines, then what the nodes sent to each other; write what they sent.
  // False at the end of input.
  bool pass() {
    const bool open = read_input();
    devices_.step_until(now_ns());
    deliver_lines();
    deliver_local();
    if (!out_.empty()) {
      std::cout.write(out_.data(), static_cast<std::streamsize>(out_.size()));
      std::cout.flush();
      out_.clear();
    }
    return open;
  }

 private:
  static constexpr int kMaxRounds = 64;

  TimeNs now_ns() const {
    return static_cast<TimeNs>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                   std::chrono::steady_clock::now() - start_)
                                   .count());
  }

  bool read_input() {
    pollfd p{STDIN_FILENO, POLLIN, 0};
    const TimeNs wait = devices_.next_step() - now_ns();
    const int timeout_ms = wait > 0 ? static_cast<int>((wait + 999'999) / 1'000'000) : 0;
    if (poll(&p, 1, timeout_ms) <= 0) {
      return true;
    }
    std::array<char, 4096> buf{};
    const ssize_t n = read(STDIN_FILENO, buf.data(), buf.size());
    if (n <= 0) {
      return false;
    }
    lines_.feed({buf.data(), static_cast<std::size_t>(n)});
    return true;
  }

  void deliver_lines() {
    for (auto line = lines_.next(); line; line = lines_.next()) {
      std::string why;
      if (const auto f = canopen::parse_line(*line, why)) {
        devices_.on_frame_all(*f, now_ns());
      } else {
        std::cerr << "antsm-canopen-bridge: line " << lines_.number() << " '" << *line
                  << "': " << why << "\n";
      }
    }
  }

  // What the nodes sent, to the other nodes (a node ignores its own frames), until quiet.
  void deliver_local() {
    for (int round = 0; round < kMaxRounds && !local_.empty(); ++round) {
      std::vector<Frame> frames;
      frames.swap(local_);
      for (const Frame& f : frames) {
        devices_.on_frame_all(f, now_ns());
      }
    }
    local_.clear();  // a node that answers forever is cut off here
  }

  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::string out_;
  std::vector<Frame> local_;
  LineBus bus_{&out_, &local_};
  std::array<LineBus*, 1> buses_{&bus_};
  canopen::CanopenDevices<LineBus> devices_;
  canopen::LineReader lines_;
};

int run(int argc, char** argv) {
  CLI::App app{"antsm-canopen-bridge: CANopen devices behind ID#DATA lines on stdin/stdout"};
  std::string device = "joint-board";
  app.add_option("--device", device, "joint-board or arm-controller")
      ->check(CLI::IsMember({"joint-board", "arm-controller"}));
  canopen::DeviceSetUp s;
  s.first_node = 0;
  app.add_option("--boards", s.boards,
                 "joint boards, command slots 0, 1, 2 (an arm controller has its three)")
      ->check(CLI::Range(1, 3));
  app.add_option("--node", s.first_node,
                 "the node-ID (of the first board: the others follow); default 0x11, or 1")
      ->check(CLI::Range(1, 125));
  CLI11_PARSE(app, argc, argv);
  s.arm_controller = device == "arm-controller";
  if (s.first_node == 0) {
    s.first_node = s.arm_controller ? 0x01 : 0x11;  // the bundled arm's node-IDs
  }
  if (s.arm_controller) {
    if (s.first_node >= 0x11 && s.first_node <= 0x13) {
      std::cerr << "antsm-canopen-bridge: --node " << s.first_node
                << ": the arm controller's boards are 0x11-0x13; expected another node-ID\n";
      return 2;
    }
    s.boards = 3;
  }
  Bridge bridge(s);
  while (bridge.pass()) {
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "antsm-canopen-bridge: " << e.what() << "\n";
  } catch (...) {
    std::cerr << "antsm-canopen-bridge: unknown error\n";
  }
  return 2;
}
