// The project's CANopen devices as a third-party master meets them (tests/canopen): the
// firmware node objects with factory set-ups, and a simulated joint behind each board (an
// inertia with viscous friction, J = 1e-3 kg m^2, b = 5e-3 N m s/rad, about the Omni's first
// joint, integrated every millisecond, behind a 15000-count encoder). One composition for
// antsm-canopen-bridge (every node on the one line bus of standard input and output) and
// antsm-vcan-canopen (each node on its own SocketCAN socket): Bus is either's port type.
//  - joint boards: 1-3 boards with node-IDs first_node, first_node + 1, ..., command slots
//    0, 1, 2;
//  - an arm controller (node-ID first_node) and, unless its boards are elsewhere on the bus,
//    its three boards 0x11-0x13 with slot 0 each: it boots them as a CiA 302 master
//    (identity, ratings, their PDO configuration, NMT start) before it produces SYNC; no
//    control law runs, so the boards stay operational and disabled.
#pragma once

#include "firmware/node/arm_controller.hpp"
#include "firmware/node/joint_board.hpp"

#include <cmath>
#include <cstdint>
#include <memory>
#include <numbers>
#include <span>
#include <vector>

namespace antsm::sil::canopen {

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

struct DeviceSetUp {
  bool arm_controller = false;
  int boards = 1;         // joint boards in this process (an arm controller: 0 or 3)
  int first_node = 0x11;  // the first board's node-ID, or the arm controller's
};

// The arm controller's boards (its table's defaults) and its configuration for them.
inline constexpr std::uint8_t kFirstArmBoard = 0x11;

inline node::ArmControllerConfig<3> device_arm_config(std::uint8_t node_id) {
  node::ArmControllerConfig<3> c;
  c.node_id = node_id;
  c.joint_nodes = {kFirstArmBoard, kFirstArmBoard + 1, kFirstArmBoard + 2};
  const node::JointBoardDefaults factory;
  c.rated_torque_nm.fill(1e-3 * factory.rated_torque_mnm);
  c.counts_per_rev.fill(factory.encoder_counts);
  c.configure_boards = true;  // each board leaves the factory with slot 0
  return c;
}

template <hal::CanBus Bus>
class CanopenDevices {
 public:
  using Board = node::JointBoard<Bus, SimulatedJoint>;
  using Arm = node::ArmController<Bus, 3>;
  static constexpr TimeNs kStepNs = 1'000'000;

  // Node k (the arm controller first, then the boards) sends on buses[k], or on buses[0]
  // when there is one bus for all.
  CanopenDevices(std::span<Bus* const> buses, const DeviceSetUp& s, TimeNs now) {
    std::size_t k = 0;
    const auto next_bus = [&]() -> Bus& { return *buses[buses.size() == 1 ? 0 : k++]; };
    int first_board = s.first_node;
    if (s.arm_controller) {
      arm_ = std::make_unique<Arm>(next_bus(),
                                   device_arm_config(static_cast<std::uint8_t>(s.first_node)));
      first_board = kFirstArmBoard;
    }
    for (int b = 0; b < s.boards; ++b) {
      node::JointBoardDefaults d;
      d.slot = static_cast<std::uint8_t>(s.arm_controller ? 0 : b);  // the arm writes the slot
      joints_.push_back(std::make_unique<SimulatedJoint>());
      boards_.push_back(std::make_unique<Board>(next_bus(), *joints_.back(),
                                                static_cast<std::uint8_t>(first_board + b), d));
    }
    if (arm_) {
      arm_->boot(now);
    }
    for (auto& b : boards_) {
      b->boot(now);
    }
    next_step_ = now + kStepNs;
  }

  // The millisecond steps due by `now`: the arm controller's tick, each joint's integration,
  // its board's sample and tick.
  void step_until(TimeNs now) {
    for (; now >= next_step_; next_step_ += kStepNs) {
      if (arm_) {
        arm_->on_tick(next_step_);
      }
      for (std::size_t k = 0; k < boards_.size(); ++k) {
        joints_[k]->step(1e-3);
        boards_[k]->on_sample(next_step_);
        boards_[k]->on_tick(next_step_);
      }
    }
  }
  TimeNs next_step() const { return next_step_; }

  // A frame for node k (as numbered in the constructor), or for every node.
  void on_frame(std::size_t k, const hal::Frame& f, TimeNs now) {
    if (arm_ && k == 0) {
      arm_->on_frame(f, now);
      return;
    }
    boards_[k - (arm_ ? 1U : 0U)]->on_frame(f, now);
  }
  void on_frame_all(const hal::Frame& f, TimeNs now) {
    for (std::size_t k = 0; k < nodes(); ++k) {
      on_frame(k, f, now);
    }
  }
  std::size_t nodes() const { return boards_.size() + (arm_ ? 1U : 0U); }

 private:
  std::vector<std::unique_ptr<SimulatedJoint>> joints_;
  std::vector<std::unique_ptr<Board>> boards_;
  std::unique_ptr<Arm> arm_;
  TimeNs next_step_ = 0;
};

}  // namespace antsm::sil::canopen
