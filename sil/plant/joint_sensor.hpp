// What the controller measures of a joint: the encoder angle with additive Gaussian noise
// and quantisation to the encoder resolution (configurable; both off by default), and an
// optional noise burst: the noise scaled by burst_factor inside [burst_from_s, burst_to_s)
// (a failing encoder or a noisy cable, the "noisy neighbour" of §4.3).
#pragma once

#include "firmware/math/types.hpp"
#include "sil/common/random.hpp"

#include <cmath>
#include <cstdint>
#include <numbers>

namespace antsm::sil {

template <int N>
struct SensorSpec {
  double counts_per_rev = 0.0;                        // 0: no quantisation
  Vec<double, N> noise_std = Vec<double, N>::Zero();  // rad
  double burst_factor = 1.0;
  double burst_from_s = 0.0;
  double burst_to_s = 0.0;
};

template <int N>
class JointSensor {
 public:
  JointSensor(const SensorSpec<N>& spec, std::uint64_t seed)
      : spec_(spec),
        rng_(seed),
        resolution_(spec.counts_per_rev > 0.0 ? 2.0 * std::numbers::pi / spec.counts_per_rev
                                              : 0.0) {}

  Vec<double, N> measure(const Vec<double, N>& q, double t_s = 0.0) {
    Vec<double, N> m = q;
    const double scale =
        t_s >= spec_.burst_from_s && t_s < spec_.burst_to_s ? spec_.burst_factor : 1.0;
    for (int k = 0; k < N; ++k) {
      if (spec_.noise_std(k) > 0.0) {
        m(k) += scale * spec_.noise_std(k) * rng_.normal();
      }
      if (resolution_ > 0.0) {
        m(k) = resolution_ * std::round(m(k) / resolution_);
      }
    }
    return m;
  }

  double resolution() const { return resolution_; }
  // Joint k's noise standard deviation at its largest (in a burst), rad.
  double largest_noise_std(int k) const {
    return spec_.noise_std(k) * (spec_.burst_factor > 1.0 ? spec_.burst_factor : 1.0);
  }

 private:
  SensorSpec<N> spec_;
  Random rng_;
  double resolution_;
};

}  // namespace antsm::sil
