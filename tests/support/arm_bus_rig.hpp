// One arm's CAN bus for component tests: an arm controller and three joint boards over the
// loopback bus at 1 kHz, fed as a composition feeds them (SYNC at 0, the boards' answers by
// 0.1 ms, feedback by 0.5 ms, the control step at 0.5 ms, commands by 0.8 ms). The joints
// hold what a test puts in their encoders; a board marked not alive hears nothing.
#pragma once

#include "firmware/node/arm_controller.hpp"
#include "firmware/node/joint_board.hpp"
#include "hal/loopback/loopback_bus.hpp"

#include <array>
#include <cmath>
#include <memory>

namespace antsm::test {

struct RigJoint {
  std::int32_t counts = 0;
  float torque = 0.0F;
  std::int32_t encoder_counts() const { return counts; }
  void apply_torque(float t) { torque = t; }
};

// The Omni's three joints (Table 3.4 torques) with 15000-increment encoders.
inline node::ArmControllerConfig<3> rig_config() {
  node::ArmControllerConfig<3> c;
  c.joint_nodes = {0x11, 0x12, 0x13};
  c.rated_torque_nm = {0.30, 0.29, 0.20};
  c.counts_per_rev = {15000, 15000, 15000};
  return c;
}

class ArmBusRig {
 public:
  using Port = hal::loopback::Port;
  static constexpr TimeNs kMs = 1'000'000;
  // Boot (CiA 302 identification and PDO configuration), NMT start and the enable sequence.
  static constexpr int kEnablePeriods = 60;

  explicit ArmBusRig(const node::ArmControllerConfig<3>& c = rig_config()) {
    arm = std::make_unique<node::ArmController<Port, 3>>(master_port, c);
    for (std::size_t k = 0; k < 3; ++k) {
      node::JointBoardDefaults d;
      d.slot = static_cast<std::uint8_t>(k);
      d.rated_torque_mnm = static_cast<std::uint32_t>(std::lround(c.rated_torque_nm[k] * 1e3));
      boards[k] = std::make_unique<node::JointBoard<Port, RigJoint>>(*ports[k], joints[k],
                                                                     c.joint_nodes[k], d);
    }
    arm->boot(0);
    for (auto& b : boards) {
      b->boot(0);
    }
  }

  void deliver(TimeNs t) {
    bus.advance(t);
    hal::Frame f;
    while (master_port.receive(f)) {
      arm->on_frame(f, t);
    }
    for (std::size_t k = 0; k < 3; ++k) {
      while (ports[k]->receive(f)) {
        if (alive[k]) {
          boards[k]->on_frame(f, t);
        }
      }
    }
  }

  // One period with `law`; `mid` runs after the SYNC's answers are sent (at 0.1 ms), e.g. to
  // add a node's frames. Returns the torques commanded.
  template <typename Law, typename Mid>
  Vec3 period(Law& law, Mid&& mid) {
    arm->on_tick(now);
    for (std::size_t k = 0; k < 3; ++k) {
      if (alive[k]) {
        boards[k]->on_tick(now);
      }
    }
    deliver(now + 100'000);
    mid();
    deliver(now + 500'000);
    const Vec3 tau = arm->control_step(law, now + 500'000);
    deliver(now + 800'000);
    now += kMs;
    return tau;
  }
  template <typename Law>
  Vec3 period(Law& law) {
    return period(law, [] {});
  }

  hal::loopback::Bus bus;
  Port& master_port = bus.attach();
  std::array<Port*, 3> ports{&bus.attach(), &bus.attach(), &bus.attach()};
  std::array<RigJoint, 3> joints{};
  std::array<std::unique_ptr<node::JointBoard<Port, RigJoint>>, 3> boards;
  std::unique_ptr<node::ArmController<Port, 3>> arm;
  std::array<bool, 3> alive{true, true, true};
  TimeNs now = 0;
};

}  // namespace antsm::test
