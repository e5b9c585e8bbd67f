// antsm-vcan-joints: the three joint boards of one simulated Phantom Omni on a SocketCAN
// interface, in real time. Each board is its own CAN node (node-IDs 0x11-0x13) with its own
// socket, exactly the firmware/node object the SIL and the targets run; the SIL plant (the
// Omni's rigid-body dynamics, RK4 at --physics-hz) sits behind their joint I/O. The boards
// share one process because the plant couples the joints. A fast loop at the physics rate
// integrates the plant with the torques the boards apply (the arm held by its brakes until
// every drive is enabled), samples the encoders (2^24
// increments per revolution) and ticks the boards; frames are handled as they arrive.
//
// Measured: the latency from each SYNC (its kernel receive stamp) to the torque applied from
// the command PDO answering it (event-driven RPDO), median and max, written with the
// boards' counters to --out as key = value lines.
#include "firmware/model/phantom_omni.hpp"
#include "firmware/node/joint_board.hpp"
#include "firmware/protocol/cob_id.hpp"
#include "hal/socketcan/socketcan_port.hpp"
#include "sil/plant/arm_plant.hpp"
#include "sil/report/atomic_file.hpp"
#include "sil/sim/node_bus.hpp"
#include "sil/vcan/realtime.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

namespace {

using antsm::sil::SimJoint;
using Port = antsm::hal::socketcan::Port;
using Board = antsm::node::JointBoard<Port, SimJoint>;
using antsm::sil::vcan::monotonic_ns;

constexpr std::size_t kJoints = 3;
constexpr double kCountsPerRev = antsm::sil::kIdealCountsPerRev;

struct Options {
  std::string interface = "vcan0";
  double seconds = 5.0;
  double physics_hz = 10'000.0;
  std::string out;
  std::vector<double> q0{0.0, 0.6, -1.2};
};

struct Measurements {
  std::vector<double> sync_to_torque_us;
  std::array<std::int64_t, kJoints> last_sync_ns{};
  std::uint64_t syncs = 0;
};

std::unique_ptr<Port> open_or_die(const std::string& interface) {
  auto r = antsm::hal::socketcan::open_port({.interface = interface});
  if (!r) {
    throw std::runtime_error(r.error);
  }
  return std::move(r.port);
}

void latch(const antsm::Vec3& q, std::array<SimJoint, kJoints>& joints) {
  for (std::size_t k = 0; k < kJoints; ++k) {
    joints[k].counts = static_cast<std::int32_t>(
        std::lround(q(static_cast<int>(k)) * kCountsPerRev / (2.0 * std::numbers::pi)));
  }
}

void handle_frames(std::array<std::unique_ptr<Port>, kJoints>& ports,
                   std::array<std::unique_ptr<Board>, kJoints>& boards, Measurements& m) {
  antsm::hal::Frame f;
  for (std::size_t k = 0; k < kJoints; ++k) {
    while (ports[k]->receive(f)) {
      const std::int64_t now = monotonic_ns();
      boards[k]->on_frame(f, now);
      if (f.id == antsm::protocol::kCobSync && !f.extended) {
        m.last_sync_ns[k] = f.timestamp_ns > 0 ? f.timestamp_ns : now;
        m.syncs += k == 0 ? 1U : 0U;
      } else if (f.id == antsm::protocol::kCobRpdo1 + 1U && m.last_sync_ns[k] > 0 &&
                 boards[k]->power_state() == antsm::protocol::PowerState::kOperationEnabled) {
        // Event-driven RPDO: the torque is applied inside on_frame, now.
        m.sync_to_torque_us.push_back(1e-3 *
                                      static_cast<double>(monotonic_ns() - m.last_sync_ns[k]));
        m.last_sync_ns[k] = 0;
      }
    }
  }
}

std::string report(const Measurements& m, const std::array<std::unique_ptr<Board>, kJoints>& b) {
  const auto s = antsm::sil::vcan::spread_of(m.sync_to_torque_us);
  std::ostringstream o;
  o << "syncs = " << m.syncs << "\n"
    << "latency_samples = " << s.n << "\n"
    << "sync_to_torque_median_us = " << s.median << "\n"
    << "sync_to_torque_max_us = " << s.max << "\n";
  for (std::size_t k = 0; k < kJoints; ++k) {
    const auto& c = b[k]->counters();
    o << "board" << k + 1 << ".commands = " << c.commands << "\n"
      << "board" << k + 1 << ".watchdog_expiries = " << c.watchdog_expiries << "\n"
      << "board" << k + 1 << ".tx_failures = " << c.tx_failures << "\n"
      << "board" << k + 1 << ".rejected_commands = " << c.rejected_commands << "\n"
      << "board" << k + 1 << ".stale_commands = " << c.stale_commands << "\n";
  }
  return o.str();
}

// The Omni's three boards (Table 3.4: torque limits, travel) on `interface`.
antsm::node::JointBoardDefaults omni_board(std::size_t k) {
  const auto limits = antsm::model::PhantomOmni::limits();
  const int j = static_cast<int>(k);
  antsm::node::JointBoardDefaults d;
  d.slot = static_cast<std::uint8_t>(k);
  d.rated_torque_mnm = static_cast<std::uint32_t>(std::lround(1e3 * limits.torque_max(j)));
  d.encoder_counts = static_cast<std::uint32_t>(kCountsPerRev);
  d.position_min = static_cast<std::int32_t>(
      std::floor(limits.position_min(j) * kCountsPerRev / (2 * std::numbers::pi)));
  d.position_max = static_cast<std::int32_t>(
      std::ceil(limits.position_max(j) * kCountsPerRev / (2 * std::numbers::pi)));
  d.rpdo_transmission = antsm::node::od::kTransmissionEventDriven;
  // The hardware: its torque limit, its travel (one increment wider, as the software limits
  // above are the increments that contain it).
  d.rating.peak_torque_mnm = d.rated_torque_mnm;
  const double increment = 2 * std::numbers::pi / kCountsPerRev;
  d.rating.travel_min_rad = static_cast<float>(limits.position_min(j) - increment);
  d.rating.travel_max_rad = static_cast<float>(limits.position_max(j) + increment);
  return d;
}

int run(const Options& o) {
  std::array<std::unique_ptr<Port>, kJoints> ports;
  std::array<Port*, kJoints> raw{};
  std::array<SimJoint, kJoints> joints{};
  std::array<std::unique_ptr<Board>, kJoints> boards;
  for (std::size_t k = 0; k < kJoints; ++k) {
    ports[k] = open_or_die(o.interface);
    raw[k] = ports[k].get();
    boards[k] = std::make_unique<Board>(*ports[k], joints[k], static_cast<std::uint8_t>(0x11 + k),
                                        omni_board(k));
  }
  antsm::sil::ArmPlant<antsm::model::PhantomOmni>::Config pc;
  pc.physics_step_s = 1.0 / o.physics_hz;
  pc.q0 = antsm::Vec3(o.q0[0], o.q0[1], o.q0[2]);
  antsm::sil::ArmPlant<antsm::model::PhantomOmni> plant(pc);
  antsm::sil::vcan::install_stop_handlers();
  Measurements m;
  const std::int64_t t0 = monotonic_ns();
  const auto h_ns = static_cast<std::int64_t>(std::llround(1e9 / o.physics_hz));
  latch(plant.q(), joints);
  std::int64_t clock = t0;  // the drives' output stages time out on it (sim_drive.hpp)
  for (auto& j : joints) {
    j.clock = &clock;
  }
  for (auto& b : boards) {
    b->boot(t0);
  }
  std::int64_t next = t0;
  while (!antsm::sil::vcan::stop_requested() &&
         next - t0 < static_cast<std::int64_t>(o.seconds * 1e9)) {
    antsm::sil::vcan::wait_any(raw, next);
    clock = monotonic_ns();
    handle_frames(ports, boards, m);
    const std::int64_t now = monotonic_ns();
    clock = now;
    if (now < next) {
      continue;
    }
    antsm::Vec3 tau;
    for (std::size_t k = 0; k < kJoints; ++k) {
      tau(static_cast<int>(k)) = static_cast<double>(joints[k].output_nm(now));
    }
    // The joints' holding brakes release when the drives are enabled (as on the Omni's
    // motors with brakes, or a robot under an operator's enable): until then the arm stands.
    const bool released = std::all_of(boards.begin(), boards.end(), [](const auto& b) {
      return b->power_state() == antsm::protocol::PowerState::kOperationEnabled;
    });
    if (released) {
      plant.advance(tau, pc.physics_step_s);
    }
    latch(plant.q(), joints);
    for (auto& b : boards) {
      b->on_sample(now);
      b->on_tick(now);
    }
    next += h_ns;
    if (now - next > 100 * h_ns) {  // far behind (a stalled host): resynchronise
      next = now + h_ns;
    }
  }
  const std::string text = report(m, boards);
  std::cout << text;
  if (!o.out.empty()) {
    antsm::sil::write_file_atomically(o.out, text);
  }
  return 0;
}

int parse_and_run(int argc, char** argv) {
  Options o;
  CLI::App app{"The joint boards of a simulated Phantom Omni on a SocketCAN interface"};
  app.add_option("--if", o.interface, "CAN interface");
  app.add_option("--seconds", o.seconds, "run time")->check(CLI::Range(0.01, 3600.0));
  app.add_option("--physics-hz", o.physics_hz, "plant and fast-loop rate")
      ->check(CLI::Range(1000.0, 100'000.0));
  app.add_option("--q0", o.q0, "initial joint angles, rad")->expected(3);
  app.add_option("--out", o.out, "write the measurements here (key = value lines)");
  CLI11_PARSE(app, argc, argv);
  return run(o);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return parse_and_run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "antsm-vcan-joints: " << e.what() << "\n";
  } catch (...) {
    std::cerr << "antsm-vcan-joints: unknown error\n";
  }
  return 2;
}
