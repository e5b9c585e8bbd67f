// The joint board's velocity estimate from its encoder. With a fast loop (the current-loop
// interrupt, typically 10-20 kHz, calling sample()): the difference of the last two samples
// over their interval, optionally low-passed with the time constant 0x2111. Without one, on
// each SYNC: the difference of two SYNC readings over the cycle period 0x1006. A joint
// with a velocity sensor overrides either (measured()). Single precision (a Cortex-M4F).
#pragma once

#include "firmware/math/types.hpp"
#include "hal/joint_io.hpp"

#include <cmath>
#include <cstdint>

namespace antsm::node {

class JointVelocity {
 public:
  void reset() { sample_valid_ = false; }

  // A fast-loop sample of the encoder at `now`.
  void sample(std::int32_t counts, TimeNs now, float counts_to_rad, float filter_s) {
    if (sample_valid_ && now > sample_ns_) {
      const float dt = static_cast<float>(now - sample_ns_) * 1e-9F;
      const float raw =
          static_cast<float>(count_delta(counts, sample_counts_)) * counts_to_rad / dt;
      velocity_ = filter_s > 0.0F ? velocity_ + (dt / (filter_s + dt)) * (raw - velocity_) : raw;
    }
    sample_counts_ = counts;
    sample_ns_ = now;
    sample_valid_ = true;
  }
  // Whether the fast loop sampled within the last cycle (its sample is then the SYNC's).
  bool fast_loop_running(TimeNs now, TimeNs cycle_ns) const {
    return sample_valid_ && now - sample_ns_ <= cycle_ns;
  }
  std::int32_t last_sample() const { return sample_counts_; }

  // Without a fast loop: the SYNC's reading against the previous SYNC's (if any).
  void from_sync(std::int32_t counts, std::int32_t previous, bool previous_valid,
                 float counts_to_rad, float cycle_s) {
    velocity_ = previous_valid
                    ? static_cast<float>(count_delta(counts, previous)) * counts_to_rad / cycle_s
                    : 0.0F;
  }
  // The angle of a SYNC: the fast loop's latest sample while it runs, else a reading now
  // (differenced against the previous SYNC's, `previous`); the velocity follows.
  template <hal::JointIo Io>
  std::int32_t at_sync(Io& io, TimeNs now, TimeNs cycle_ns, std::int32_t previous,
                       bool previous_valid, float counts_to_rad, float cycle_s) {
    if (fast_loop_running(now, cycle_ns)) {
      return last_sample();
    }
    const std::int32_t counts = io.encoder_counts();
    from_sync(counts, previous, previous_valid, counts_to_rad, cycle_s);
    measure(io);
    return counts;
  }
  // A velocity sensor's value (non-finite reads 0).
  void measured(float v) { velocity_ = std::isfinite(v) ? v : 0.0F; }
  // The joint's own velocity, if it measures one and it is valid now.
  template <hal::JointIo Io>
  void measure(Io& io) {
    if constexpr (hal::JointVelocitySensor<Io>) {
      if (io.velocity_valid()) {
        measured(io.velocity_rad_s());
      }
    }
  }

  float rad_s() const { return velocity_; }

 private:
  // The hardware counter wraps: the difference of two readings is taken modulo 2^32.
  static std::int32_t count_delta(std::int32_t now, std::int32_t before) {
    return static_cast<std::int32_t>(static_cast<std::uint32_t>(now) -
                                     static_cast<std::uint32_t>(before));
  }

  std::int32_t sample_counts_ = 0;
  TimeNs sample_ns_ = 0;
  bool sample_valid_ = false;
  float velocity_ = 0.0F;
};

}  // namespace antsm::node
