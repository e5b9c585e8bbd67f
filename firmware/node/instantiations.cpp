// Compiles the node applications with the firmware flags (no exceptions, no RTTI, Eigen
// without heap) against the smallest HAL that satisfies the concepts, so a node that does
// not build for the target fails here first. The real compositions live with each image.
#include "firmware/node/arm_controller.hpp"
#include "firmware/node/joint_board.hpp"

namespace antsm::node {
namespace {

struct NullBus {
  std::uint32_t sent = 0;
  hal::BusStatus bus{};
  hal::SendResult send(const hal::Frame& /*f*/) {
    ++sent;
    return hal::SendResult::kQueued;
  }
  std::uint32_t polls = 0;
  bool receive(hal::Frame& out) {
    ++polls;
    out = hal::Frame{};
    return false;
  }
  hal::BusStatus status() const { return bus; }
};

struct NullJoint {
  std::int32_t counts = 0;
  float torque = 0.0F;
  std::int32_t encoder_counts() const { return counts; }
  void apply_torque(float tau) { torque = tau; }
};

struct ZeroRole {
  std::uint32_t steps = 0;
  Vec3 step(const JointSample<3>& /*s*/) {
    ++steps;
    return Vec3::Zero();
  }
};

}  // namespace

template class JointBoard<NullBus, NullJoint>;
template class ArmController<NullBus, 3>;
template Vec3 ArmController<NullBus, 3>::control_step<ZeroRole>(ZeroRole&, TimeNs);

}  // namespace antsm::node
