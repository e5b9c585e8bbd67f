// What an arm controller knows of its joints: each board's latest feedback PDO (position in
// increments, velocity in 1 mrad/s, statusword) and the period it came in, with the joint
// state in SI units for the law and the boards' CiA 402 states for the enable sequence.
// A board whose feedback is void (not started by this controller, or rebooted) counts as
// not ready to switch on.
#pragma once

#include "firmware/math/types.hpp"
#include "firmware/node/command_freshness.hpp"
#include "firmware/protocol/cia402_power.hpp"
#include "firmware/protocol/joint_pdo.hpp"

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <numbers>

namespace antsm::node {

template <int N>
class ArmJoints {
 public:
  static constexpr auto kJoints = static_cast<std::size_t>(N);

  explicit ArmJoints(const std::array<double, kJoints>& counts_per_rev)
      : counts_per_rev_(counts_per_rev) {}

  void on_feedback(std::size_t k, const protocol::JointFeedback& fb, std::uint32_t period) {
    joints_[k] = Joint{fb, period, true};
  }
  void forget(std::size_t k) { joints_[k] = Joint{}; }
  // Whether `fb` repeats the alive counter of the board's last feedback (statusword bits
  // 14-15, command_freshness.hpp): a stuck board or a replay, not a new sample.
  bool repeats(std::size_t k, const protocol::JointFeedback& fb) const {
    return joints_[k].valid &&
           feedback_alive_step(joints_[k].feedback.statusword, fb.statusword) == 0;
  }
  void forget_all() { joints_.fill(Joint{}); }

  // True once every joint has reported feedback in `period`.
  bool complete(std::uint32_t period) const {
    return std::ranges::all_of(joints_,
                               [period](const Joint& j) { return j.valid && j.period == period; });
  }
  bool all_enabled() const {
    return std::ranges::all_of(joints_, [](const Joint& j) {
      return j.valid && protocol::decode_state(j.feedback.statusword) ==
                            protocol::PowerState::kOperationEnabled;
    });
  }
  std::array<protocol::PowerState, kJoints> states() const {
    std::array<protocol::PowerState, kJoints> s{};
    for (std::size_t k = 0; k < kJoints; ++k) {
      s[k] = joints_[k].valid ? protocol::decode_state(joints_[k].feedback.statusword)
                              : protocol::PowerState::kNotReadyToSwitchOn;
    }
    return s;
  }

  std::array<std::int32_t, kJoints> counts() const {
    std::array<std::int32_t, kJoints> c{};
    for (std::size_t k = 0; k < kJoints; ++k) {
      c[k] = joints_[k].feedback.position_counts;
    }
    return c;
  }
  // The joint state of the latest feedback (rad, rad/s).
  Vec<double, N> angles() const {
    Vec<double, N> q;
    for (std::size_t k = 0; k < kJoints; ++k) {
      q(static_cast<int>(k)) = static_cast<double>(joints_[k].feedback.position_counts) * 2.0 *
                               std::numbers::pi / counts_per_rev_[k];
    }
    return q;
  }
  Vec<double, N> velocities() const {
    Vec<double, N> qd;
    for (std::size_t k = 0; k < kJoints; ++k) {
      qd(static_cast<int>(k)) =
          protocol::from_velocity_units<double>(joints_[k].feedback.velocity_mrad_s);
    }
    return qd;
  }

 private:
  struct Joint {
    protocol::JointFeedback feedback{};
    std::uint32_t period = 0;
    bool valid = false;
  };
  std::array<double, kJoints> counts_per_rev_;
  std::array<Joint, kJoints> joints_{};
};

}  // namespace antsm::node
