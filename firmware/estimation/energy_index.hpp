// The mechanical energy index of §4.3.3 that an agent attaches to its outgoing packets.
// Stored energy over the window [t_p, t_p+1] of length T_ns, per joint, from the energy
// balance of Lemma 4.1 with linear joint damping xi (the dissipated power q_dot xi q_dot):
//   E_k(t_p+1) = int_{t_p}^{t_p+1} (q_dot_hat_k tau_k - xi_k q_dot_hat_k^2) dt      (4.34)
// and its normalisation
//   varpi = (E_M - sat(||E||)) / (E_M - E_m),   0 <= varpi <= 1                   (4.35)
// with sat clipping ||E|| to [E_m, E_M]. Seed typos corrected here: (4.34) prints the
// dissipation as B ||q_dot_hat|| outside the integral (Lemma 4.1 integrates the dissipated
// power), and (4.35) prints the numerator as sat(||E||) - E_M, which lies in [-1, 0];
// Remark 4.9 (varpi -> 0 for large stored energy, -> 1 for little) fixes the sign.
// The index holds its last value between window ends; before the first window closes it
// is 1 (nothing stored yet).
#pragma once

#include "firmware/math/types.hpp"

#include <algorithm>
#include <cstdint>

namespace antsm::estimation {

template <int M>
struct EnergyIndexConfig {
  TimeNs window = 100'000'000;                      // T_ns
  Vec<double, M> damping = Vec<double, M>::Zero();  // xi, N m s / rad
  double energy_min = 0.0;                          // E_m, J
  double energy_max = 1.0;                          // E_M, J (> E_m)
};

template <int M>
class EnergyIndex {
 public:
  using Vector = Vec<double, M>;

  explicit EnergyIndex(const EnergyIndexConfig<M>& c) : config_(c) {}

  // Adds the power of one control period of length dt ending at `now` (the torque held
  // over it and the velocity estimate at its end). Returns true when a window closed.
  bool accumulate(TimeNs now, const Vector& qd_hat, const Vector& tau, double dt_s) {
    if (!started_) {
      started_ = true;
      window_start_ = now;
    }
    if (qd_hat.allFinite() && tau.allFinite() && dt_s > 0.0) {
      energy_ += dt_s * (qd_hat.cwiseProduct(tau) -
                         config_.damping.cwiseProduct(qd_hat.cwiseProduct(qd_hat)));
    } else {
      ++rejected_;
    }
    if (now - window_start_ < config_.window) {
      return false;
    }
    last_energy_ = energy_;
    index_ = normalise(energy_.norm());
    energy_.setZero();
    window_start_ = now;
    return true;
  }

  // (4.35); E_M > E_m is the caller's contract (the scenario reader checks it).
  double normalise(double stored) const {
    const double span = config_.energy_max - config_.energy_min;
    if (!(span > 0.0)) {
      return 0.0;
    }
    const double e = std::clamp(stored, config_.energy_min, config_.energy_max);
    return (config_.energy_max - e) / span;
  }

  double index() const { return index_; }
  const Vector& last_energy() const { return last_energy_; }
  std::uint32_t rejected() const { return rejected_; }

 private:
  EnergyIndexConfig<M> config_;
  Vector energy_ = Vector::Zero();
  Vector last_energy_ = Vector::Zero();
  TimeNs window_start_ = 0;
  double index_ = 1.0;
  std::uint32_t rejected_ = 0;
  bool started_ = false;
};

}  // namespace antsm::estimation
