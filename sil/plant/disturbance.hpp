// Bounded external joint-torque disturbance tau_d of (3.25), seedable: none, sinusoid
// (amplitude, frequency and phase per joint), or band-limited random (white noise through a
// first-order low-pass of the given bandwidth, then clipped to the bound). Sampled once per
// control period and held, so it does not depend on the physics step. Active only inside
// [from_s, to_s) (default: always), for a burst such as a bump or a loose cable.
#pragma once

#include "firmware/math/types.hpp"
#include "sil/common/random.hpp"

#include <cmath>
#include <cstdint>
#include <numbers>

namespace antsm::sil {

enum class DisturbanceKind : std::uint8_t { kNone, kSinusoid, kRandom };

template <int N>
struct DisturbanceSpec {
  DisturbanceKind kind = DisturbanceKind::kNone;
  Vec<double, N> amplitude = Vec<double, N>::Zero();  // N m; the bound for kRandom
  double frequency_hz = 0.0;                          // sinusoid
  Vec<double, N> phase = Vec<double, N>::Zero();      // rad, sinusoid
  double bandwidth_hz = 1.0;                          // random
  double from_s = 0.0;                                // active window
  double to_s = 1e300;
};

template <int N>
class Disturbance {
 public:
  Disturbance(const DisturbanceSpec<N>& spec, std::uint64_t seed, double period_s)
      : spec_(spec),
        rng_(seed),
        a_(std::exp(-2.0 * std::numbers::pi * spec.bandwidth_hz * period_s)),
        gain_(std::sqrt(1.0 - a_ * a_)) {}  // unit standard deviation before clipping

  Vec<double, N> sample(double t_s) {
    if (t_s < spec_.from_s || t_s >= spec_.to_s) {
      return Vec<double, N>::Zero();
    }
    switch (spec_.kind) {
      case DisturbanceKind::kNone:
        break;
      case DisturbanceKind::kSinusoid: {
        const double w = 2.0 * std::numbers::pi * spec_.frequency_hz;
        return spec_.amplitude.cwiseProduct(
            (Vec<double, N>::Constant(w * t_s) + spec_.phase).array().sin().matrix());
      }
      case DisturbanceKind::kRandom: {
        for (int k = 0; k < N; ++k) {
          state_(k) = a_ * state_(k) + gain_ * rng_.normal();
        }
        // One standard deviation maps to half the bound; clip at the bound.
        return (0.5 * state_.cwiseProduct(spec_.amplitude))
            .cwiseMax(-spec_.amplitude)
            .cwiseMin(spec_.amplitude);
      }
    }
    return Vec<double, N>::Zero();
  }

 private:
  DisturbanceSpec<N> spec_;
  Random rng_;
  double a_;
  double gain_;
  Vec<double, N> state_ = Vec<double, N>::Zero();
};

}  // namespace antsm::sil
