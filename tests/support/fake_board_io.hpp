// A joint board's CAN bus and joint for unit tests of the node: the bus records what the board
// sends (up to `mailboxes` frames between two take() calls) and receives nothing; the joint
// holds an encoder count and the last torque applied.
#pragma once

#include "hal/can_bus.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace antsm::test {

struct FakeBus {
  std::vector<hal::Frame> sent;
  std::size_t mailboxes = 1000;
  hal::SendResult send(const hal::Frame& f) {
    if (sent.size() >= mailboxes) {
      return hal::SendResult::kMailboxesFull;
    }
    sent.push_back(f);
    return hal::SendResult::kQueued;
  }
  bool receive(hal::Frame& /*out*/) { return false; }
  hal::BusStatus status() const { return {}; }
  std::vector<hal::Frame> take() {
    std::vector<hal::Frame> out;
    out.swap(sent);
    return out;
  }
};

struct FakeJoint {
  std::int32_t counts = 0;
  float torque = 0.0F;
  std::int32_t encoder_counts() const { return counts; }
  void apply_torque(float t) { torque = t; }
};

}  // namespace antsm::test
