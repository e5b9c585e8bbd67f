// The joint-state estimator of an arm controller (§4.3.1-§4.3.2): the CD-UKF on
// X = [q; q_dot] (L = 2m, (4.24)) with the nominal process model (4.23)
//   X_dot = [q_dot; M_bar^-1 (tau - C_bar q_dot - G_bar)],
// position-only measurement Y = [I 0] X + r (Assumption 4.7), and the inverse-Wishart
// estimates of the measurement noise R (innovation samples (4.32)) and the process noise V
// (state residuals (4.31)). The R estimate replaces R in the filter (adaptation on by
// default); the V estimate is reported and, if asked, used in (4.27). V in (4.27) is an
// intensity (it is added to dP/dt), while the residual (4.31) spans one period, so the
// intensity estimate is omega_V / period (stated here because the thesis leaves it open).
#pragma once

#include "firmware/estimation/cd_ukf.hpp"
#include "firmware/estimation/inverse_wishart.hpp"
#include "firmware/math/ldlt.hpp"
#include "firmware/math/rk4.hpp"
#include "firmware/model/arm_model.hpp"

#include <bit>
#include <cstdint>
#include <utility>

namespace antsm::estimation {

// A model's PositionTerms, or an empty placeholder for models without the split.
struct NoPositionTerms {};
template <typename A>
struct PositionTermsOf {
  using type = NoPositionTerms;
};
template <model::SplitDynamics A>
struct PositionTermsOf<A> {
  using type = typename A::PositionTerms;
};

template <int M>
struct JointEstimatorConfig {
  static constexpr int kL = 2 * M;
  UnscentedParameters unscented{};
  double period_s = 1e-3;
  int substeps = 1;  // RK4 steps of the moment ODEs per period
  Vec<double, M> measurement_variance = Vec<double, M>::Constant(1e-6);  // R, initial guess
  Vec<double, kL> process_intensity = Vec<double, kL>::Zero();           // diag V, rad^2/s ...
  Vec<double, kL> initial_variance = Vec<double, kL>::Constant(1e-4);    // diag P(0)
  bool adapt_measurement_noise = true;
  bool adapt_process_noise = false;
  double prior_shape = 10.0;  // epsilon_0 of both inverse-Wishart priors
  double wishart_p = 1.0;     // p of (4.33)
};

template <model::ArmModel A>
class JointStateEstimator {
 public:
  static constexpr int kDof = A::kDof;
  static constexpr int kL = 2 * kDof;
  using JointVector = typename A::JointVector;
  using State = Vec<double, kL>;
  using Config = JointEstimatorConfig<kDof>;
  using Filter = CdUkf<kL, kDof>;

  JointStateEstimator(A model, const Config& c)
      : model_(std::move(model)),
        config_(c),
        ukf_(c.unscented, measurement_matrix(), State::Zero(), c.initial_variance.asDiagonal()),
        r_(c.measurement_variance.asDiagonal()),
        v_(c.process_intensity.asDiagonal()),
        r_estimator_(c.measurement_variance, c.prior_shape, c.wishart_p),
        v_estimator_(c.process_intensity * c.period_s, c.prior_shape, c.wishart_p) {}

  bool valid() const { return ukf_.valid(); }

  // One control period: predict from the previous posterior with the torque applied since
  // (held), then update with the measured joint angles. The first call initialises the mean
  // at [q_measured; 0].
  bool step(const JointVector& q_measured, const JointVector& tau_applied) {
    if (!q_measured.allFinite() || !tau_applied.allFinite()) {
      ++rejected_;
      return false;
    }
    if (!started_) {
      State x0 = State::Zero();
      x0.template head<kDof>() = q_measured;
      ukf_.reset(x0, config_.initial_variance.asDiagonal());
      started_ = true;
      return true;
    }
    const State previous = ukf_.mean();
    const auto f = [this, &tau_applied](const State& x) { return rate(x, tau_applied); };
    bool ok = ukf_.predict(f, v_, config_.period_s, config_.substeps);
    ok = ukf_.update(q_measured, r_) && ok;
    if (!ok) {
      return false;
    }
    r_estimator_.add(ukf_.innovation());  // (4.32)
    // (4.31): the posterior against the noise-free propagation of the previous posterior.
    const double h = config_.period_s / static_cast<double>(config_.substeps);
    State free = previous;
    for (int k = 0; k < config_.substeps; ++k) {
      free = math::rk4_step([&f](double, const State& x) { return f(x); }, 0.0, free, h);
    }
    v_estimator_.add(ukf_.mean() - free);
    if (config_.adapt_measurement_noise) {
      r_ = r_estimator_.estimate_matrix();
    }
    if (config_.adapt_process_noise) {
      v_ = v_estimator_.estimate_matrix() / config_.period_s;
    }
    return true;
  }

  JointVector position() const { return ukf_.mean().template head<kDof>(); }
  JointVector velocity() const { return ukf_.mean().template tail<kDof>(); }
  const Filter& filter() const { return ukf_; }
  // Current estimates: measurement variances (4.33) and process-noise intensities.
  JointVector measurement_variance() const { return r_estimator_.estimate(); }
  State process_intensity() const { return v_estimator_.estimate() / config_.period_s; }
  std::uint32_t rejected() const { return rejected_; }
  const Config& config() const { return config_; }

 private:
  static Mat<double, kDof, kL> measurement_matrix() {
    Mat<double, kDof, kL> d = Mat<double, kDof, kL>::Zero();
    d.template leftCols<kDof>().setIdentity();
    return d;
  }

  State rate(const State& x, const JointVector& tau) {
    const JointVector q = x.template head<kDof>();
    const JointVector qd = x.template tail<kDof>();
    State out;
    out.template head<kDof>() = qd;
    if constexpr (model::SplitDynamics<A>) {
      // The mean and the 2 kDof sigma points along the velocity directions share one q (a
      // lower-triangular factor moves those in qd only), and the filter evaluates them one
      // after the other (cd_ukf.hpp): M(q), G(q), the factorisation of M and the sines and
      // cosines are computed once per distinct q, L + 1 times instead of 2 L + 1 per
      // stage. The key is q's bits, so the figures are those of dynamics(q, qd).
      if (!position_.holds(q)) {
        position_.q = q;
        model_.position_terms(q, position_.terms);
        position_.m.compute(position_.terms.inertia);
        position_.valid = true;
      }
      const JointVector rhs =
          tau - model_.coriolis_qd(position_.terms, qd) - position_.terms.gravity;
      out.template tail<kDof>() =
          position_.m.ok() ? JointVector(position_.m.solve(rhs)) : JointVector::Zero();
    } else {
      const model::DynamicsTerms<kDof> d = model_.dynamics(q, qd);
      const math::Ldlt<kDof> m(d.inertia);
      out.template tail<kDof>() =
          m.ok() ? JointVector(m.solve(tau - d.coriolis_qd - d.gravity)) : JointVector::Zero();
    }
    return out;
  }

  // The position half of the last q the process model saw (SplitDynamics models).
  struct PositionCache {
    JointVector q = JointVector::Zero();
    typename PositionTermsOf<A>::type terms{};
    math::Ldlt<kDof> m{Mat<double, kDof, kDof>::Identity()};
    bool valid = false;
    // Held for these very bits (-0.0 is not +0.0 here: a sine keeps the sign of its zero).
    bool holds(const JointVector& x) const {
      if (!valid) {
        return false;
      }
      for (int k = 0; k < kDof; ++k) {
        if (std::bit_cast<std::uint64_t>(x(k)) != std::bit_cast<std::uint64_t>(q(k))) {
          return false;
        }
      }
      return true;
    }
  };

  A model_;
  Config config_;
  Filter ukf_;
  Mat<double, kDof, kDof> r_;
  Mat<double, kL, kL> v_;
  InverseWishartEstimator<kDof> r_estimator_;
  InverseWishartEstimator<kL> v_estimator_;
  PositionCache position_{};
  std::uint32_t rejected_ = 0;
  bool started_ = false;
};

}  // namespace antsm::estimation
