// A joint's hardware as its board sees it (hal::JointIo): the latched encoder count, the
// velocity when the scenario's sensor measures it (sensor.velocity = "measured"), and the
// drive's output stage. The output stage keeps the torque last requested only while the
// board keeps refreshing it: once `output_timeout` of node time passes without a request
// (a board that crashed, hangs in a reset or lost its supply) it delivers zero, as real
// amplifiers do with their own command timeout. A live board refreshes it from its fast
// loop and its tick (firmware/node/joint_board.hpp), so the timeout never acts on one.
#pragma once

#include "firmware/math/types.hpp"

#include <cstdint>

namespace antsm::sil {

// The output stage's timeout when the scenario names none: 5 ms, five times the 1 ms tick of
// the slowest board loop that refreshes it.
inline constexpr TimeNs kDefaultOutputTimeout = 5'000'000;

struct SimJoint {
  std::int32_t counts = 0;
  float velocity = 0.0F;
  bool has_velocity = false;
  float torque_nm = 0.0F;
  TimeNs refreshed_at = 0;        // node time of the last request
  const TimeNs* clock = nullptr;  // the node time of the event being handled
  TimeNs output_timeout = kDefaultOutputTimeout;

  std::int32_t encoder_counts() const { return counts; }
  bool velocity_valid() const { return has_velocity; }
  float velocity_rad_s() const { return velocity; }
  void apply_torque(float t) {
    torque_nm = t;
    refreshed_at = clock != nullptr ? *clock : 0;
  }
  // What the output stage delivers at node time `now`, N m.
  float output_nm(TimeNs now) const {
    return now - refreshed_at > output_timeout ? 0.0F : torque_nm;
  }
};

}  // namespace antsm::sil
