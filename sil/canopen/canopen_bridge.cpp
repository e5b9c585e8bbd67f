// antsm-canopen-bridge: the project's CANopen devices, the firmware objects themselves, behind
// a line-based CAN interface on standard input and output, so that a third-party CANopen
// master (tests/canopen: node-canopen) can use them without a CAN device. One line per
// frame, both ways, in candump's compact form: `ID#DATA` (hex, `ID` 3 digits, DATA 0-8 bytes).
// `--device joint-board` (the default): 1-3 joint boards, each with a simulated joint: an
// inertia with viscous friction (J = 1e-3 kg m^2, b = 5e-3 N m s/rad; about the Omni's first
// joint) integrated every millisecond, behind a 15000-count encoder. `--device
// arm-controller`: an arm controller with its three boards 0x11-0x13 on the same bus, which
// it boots as a CiA 302 master (identity, ratings, PDO configuration, NMT start) before it
// produces SYNC; no control law runs, so the boards stay operational and disabled. Every
// frame a node sends reaches the other nodes of the process as well as standard output, as
// on one bus. Time is the process's monotonic clock: the boards' heartbeats,
// watchdogs and SDO timeouts run in real time, as on a bus. A malformed line is reported on
// standard error (with its number and what was expected) and ignored; end of input ends the
// process.
#include "firmware/node/arm_controller.hpp"
#include "firmware/node/joint_board.hpp"
#include "hal/can_bus.hpp"

#include <poll.h>
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace {

using antsm::TimeNs;
using antsm::hal::Frame;

void put_hex(std::string& out, unsigned v, int digits) {
  constexpr std::string_view kDigits = "0123456789ABCDEF";
  for (int k = digits - 1; k >= 0; --k) {
    out.push_back(kDigits[(v >> (4U * static_cast<unsigned>(k))) & 0xFU]);
  }
}

// Frames the boards send, collected as lines and written at the end of each pass.
struct LineBus {
  std::string* out = nullptr;
  std::vector<Frame>* local = nullptr;  // for the process's other nodes
  antsm::hal::SendResult send(const Frame& f) const {
    local->push_back(f);
    put_hex(*out, f.id, 3);
    out->push_back('#');
    for (std::size_t k = 0; k < f.dlc; ++k) {
      put_hex(*out, f.data[k], 2);
    }
    out->push_back('\n');
    return antsm::hal::SendResult::kQueued;
  }
  static bool receive(Frame& /*out*/) { return false; }
  static antsm::hal::BusStatus status() { return {}; }
};

struct SimulatedJoint {
  static constexpr double kInertia = 1e-3;  // kg m^2
  static constexpr double kDamping = 5e-3;  // N m s / rad
  static constexpr double kCountsPerRad = 15000.0 / (2.0 * std::numbers::pi);
  double q = 0.0;
  double qd = 0.0;
  float tau = 0.0F;
  std::int32_t encoder_counts() const {
    return static_cast<std::int32_t>(std::lround(q * kCountsPerRad));
  }
  void apply_torque(float t) { tau = t; }
  void step(double dt) {
    qd += dt * (static_cast<double>(tau) - kDamping * qd) / kInertia;
    q += dt * qd;
  }
};

using Board = antsm::node::JointBoard<LineBus, SimulatedJoint>;
using Arm = antsm::node::ArmController<LineBus, 3>;

int hex_digit(char c) {
  if (c >= '0' && c <= '9') {
    return c - '0';
  }
  if (c >= 'A' && c <= 'F') {
    return c - 'A' + 10;
  }
  if (c >= 'a' && c <= 'f') {
    return c - 'a' + 10;
  }
  return -1;
}

// `ID#DATA`, or nothing with the reason in `why`.
std::optional<Frame> parse_line(const std::string& line, std::string& why) {
  const auto hash = line.find('#');
  if (hash == std::string::npos || hash == 0 || hash > 3) {
    why = "expected ID#DATA with a 1-3 digit hex ID";
    return std::nullopt;
  }
  Frame f;
  f.id = 0;
  for (std::size_t k = 0; k < hash; ++k) {
    const int d = hex_digit(line[k]);
    if (d < 0) {
      why = "the ID is not hex";
      return std::nullopt;
    }
    f.id = (f.id << 4U) | static_cast<std::uint32_t>(d);
  }
  const std::size_t digits = line.size() - hash - 1;
  if (f.id > 0x7FF || digits % 2 != 0 || digits > 16) {
    why = "expected an 11-bit ID and 0-8 data bytes as hex pairs";
    return std::nullopt;
  }
  f.dlc = static_cast<std::uint8_t>(digits / 2);
  for (std::size_t k = 0; k < f.dlc; ++k) {
    const int hi = hex_digit(line[hash + 1 + 2 * k]);
    const int lo = hex_digit(line[hash + 2 + 2 * k]);
    if (hi < 0 || lo < 0) {
      why = "a data byte is not hex";
      return std::nullopt;
    }
    f.data[k] = static_cast<std::uint8_t>((hi << 4) | lo);
  }
  return f;
}

class Bridge {
 public:
  Bridge(bool arm_controller, int boards, int first_node) {
    if (arm_controller) {
      antsm::node::ArmControllerConfig<3> c;
      c.node_id = static_cast<std::uint8_t>(first_node);
      c.joint_nodes = {0x11, 0x12, 0x13};
      const antsm::node::JointBoardDefaults factory;
      c.rated_torque_nm.fill(1e-3 * factory.rated_torque_mnm);
      c.counts_per_rev.fill(factory.encoder_counts);
      c.configure_boards = true;  // the boards below leave the factory with slot 0 each
      arm_ = std::make_unique<Arm>(bus_, c);
      arm_->boot(now_ns());
      boards = 3;
      first_node = 0x11;
    }
    for (int k = 0; k < boards; ++k) {
      antsm::node::JointBoardDefaults d;
      d.slot = static_cast<std::uint8_t>(arm_ ? 0 : k);  // the arm controller writes the slot
      joints_.push_back(std::make_unique<SimulatedJoint>());
      nodes_.push_back(std::make_unique<Board>(bus_, *joints_.back(),
                                               static_cast<std::uint8_t>(first_node + k), d));
    }
    for (auto& n : nodes_) {
      n->boot(now_ns());
    }
  }

  // One pass: wait for input until the next millisecond step, deliver whole lines, step the
  // joints and boards up to now, write what they sent. False at the end of input.
  bool pass() {
    const bool open = read_input();
    // The steps due first, then the frames at the present time: the nodes see time advance.
    for (const TimeNs t = now_ns(); t >= next_step_; next_step_ += kStepNs) {
      if (arm_) {
        arm_->on_tick(next_step_);
      }
      for (std::size_t k = 0; k < nodes_.size(); ++k) {
        joints_[k]->step(1e-3);
        nodes_[k]->on_sample(next_step_);
        nodes_[k]->on_tick(next_step_);
      }
    }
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
  static constexpr TimeNs kStepNs = 1'000'000;

  TimeNs now_ns() const {
    return static_cast<TimeNs>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                   std::chrono::steady_clock::now() - start_)
                                   .count());
  }

  bool read_input() {
    pollfd p{STDIN_FILENO, POLLIN, 0};
    const TimeNs wait = next_step_ - now_ns();
    const int timeout_ms = wait > 0 ? static_cast<int>((wait + 999'999) / 1'000'000) : 0;
    if (poll(&p, 1, timeout_ms) <= 0) {
      return true;
    }
    std::array<char, 4096> buf{};
    const ssize_t n = read(STDIN_FILENO, buf.data(), buf.size());
    if (n <= 0) {
      return false;
    }
    pending_.append(buf.data(), static_cast<std::size_t>(n));
    return true;
  }

  void deliver_lines() {
    for (auto nl = pending_.find('\n'); nl != std::string::npos; nl = pending_.find('\n')) {
      std::string line = pending_.substr(0, nl);
      pending_.erase(0, nl + 1);
      ++line_number_;
      if (!line.empty() && line.back() == '\r') {
        line.pop_back();
      }
      if (line.empty()) {
        continue;
      }
      std::string why;
      if (const auto f = parse_line(line, why)) {
        if (arm_) {
          arm_->on_frame(*f, now_ns());
        }
        for (auto& n : nodes_) {
          n->on_frame(*f, now_ns());
        }
      } else {
        std::cerr << "antsm-canopen-bridge: line " << line_number_ << " '" << line << "': " << why
                  << "\n";
      }
    }
  }

  // What the nodes sent, to the other nodes (a node ignores its own frames), until quiet.
  void deliver_local() {
    for (int round = 0; round < kMaxRounds && !local_.empty(); ++round) {
      std::vector<Frame> frames;
      frames.swap(local_);
      for (const Frame& f : frames) {
        if (arm_) {
          arm_->on_frame(f, now_ns());
        }
        for (auto& n : nodes_) {
          n->on_frame(f, now_ns());
        }
      }
    }
    local_.clear();  // a node that answers forever is cut off here
  }

  static constexpr int kMaxRounds = 64;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::string out_;
  std::vector<Frame> local_;
  LineBus bus_{&out_, &local_};
  std::vector<std::unique_ptr<SimulatedJoint>> joints_;
  std::vector<std::unique_ptr<Board>> nodes_;
  std::unique_ptr<Arm> arm_;
  TimeNs next_step_ = kStepNs;
  std::string pending_;
  long line_number_ = 0;
};

int run(int argc, char** argv) {
  CLI::App app{"antsm-canopen-bridge: CANopen devices behind ID#DATA lines on stdin/stdout"};
  std::string device = "joint-board";
  app.add_option("--device", device, "joint-board or arm-controller")
      ->check(CLI::IsMember({"joint-board", "arm-controller"}));
  int boards = 1;
  int first_node = 0;
  app.add_option("--boards", boards,
                 "joint boards, command slots 0, 1, 2 (an arm controller has its three)")
      ->check(CLI::Range(1, 3));
  app.add_option("--node", first_node,
                 "the node-ID (of the first board: the others follow); default 0x11, or 1")
      ->check(CLI::Range(1, 125));
  CLI11_PARSE(app, argc, argv);
  const bool arm = device == "arm-controller";
  if (first_node == 0) {
    first_node = arm ? 0x01 : 0x11;  // the bundled arm's node-IDs
  }
  if (arm && (first_node >= 0x11 && first_node <= 0x13)) {
    std::cerr << "antsm-canopen-bridge: --node " << first_node
              << ": the arm controller's boards are 0x11-0x13; expected another node-ID\n";
    return 2;
  }
  Bridge bridge(arm, boards, first_node);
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
