// Continuous-discrete unscented Kalman filter of §4.3.1 [97] for a state X of dimension L
// and a linear measurement Y = D X + r of dimension Ny (Assumption 4.7: D = [I 0], joint
// positions only).
//
// Prediction: the mean and covariance ODEs (4.26)-(4.27),
//   dX/dt = F(chi) W_m,   dP/dt = chi W_mc F(chi)^T + F(chi) W_mc chi^T + V,
// with the sigma points chi = [X, X + c chol(P), X - c chol(P)] re-drawn from the current
// (X, P) at every stage, integrated over [t_k, t_k+1] by RK4 with a fixed number of
// sub-steps (the input tau held, as the joint boards hold it).
// Update: chi^- from the predicted moments; Y_hat = D chi^- W_m, Py = (D chi^-) W_mc (D
// chi^-)^T + R (4.28), Pxy = chi^- W_mc (D chi^-)^T, K = Pxy Py^-1, X+ = X- + K (Y - Y_hat).
//
// Safeguard for the covariance (the thesis's mu = 1e-3 gives w0 = -1e6, so rounding is
// amplified by 1e6 in every weighted sum): (1) P is symmetrised after every stage and
// update; (2) the update uses the Joseph form (I - K D) P- (I - K D)^T + K R K^T, which for
// the linear measurement equals the thesis's P- - K Py K^T in exact arithmetic and stays
// positive semi-definite in floating point; (3) if chol(P) still fails after a step (a
// state without process noise drives its variance to zero, as the thesis's
// V = diag(0.01 I, 0) does for the velocities, and rounding takes it below), P is repaired
// by conditioned() and the repair counted, so the stored P is always positive definite; if
// P is not finite it is reset to its initial value and the reset is counted. Non-finite inputs are
// rejected and counted; the state is then kept.
#pragma once

#include "firmware/estimation/unscented_weights.hpp"
#include "firmware/math/cholesky.hpp"
#include "firmware/math/symmetric_eigen.hpp"

#include <cstdint>
#include <utility>

namespace antsm::estimation {

struct UkfCounters {
  std::uint32_t covariance_repairs = 0;   // diagonal loading applied before chol(P)
  std::uint32_t covariance_resets = 0;    // P reset to its initial value
  std::uint32_t rejected_inputs = 0;      // non-finite tau, measurement or noise matrix
  std::uint32_t skipped_updates = 0;      // Py not positive definite
  std::uint32_t non_finite_dynamics = 0;  // the process model returned non-finite rates
};

template <int L, int Ny>
class CdUkf {
 public:
  static constexpr int kPoints = 2 * L + 1;
  using State = Vec<double, L>;
  using Covariance = Mat<double, L, L>;
  using Measurement = Vec<double, Ny>;
  using MeasurementCovariance = Mat<double, Ny, Ny>;
  using MeasurementMatrix = Mat<double, Ny, L>;
  using SigmaPoints = Mat<double, L, kPoints>;

  CdUkf(const UnscentedParameters& params, MeasurementMatrix d, State x0, const Covariance& p0)
      : w_(UnscentedWeights<L>::make(params)),
        d_(std::move(d)),
        x_(std::move(x0)),
        p_(p0),
        p0_(p0) {}

  bool valid() const { return w_.valid; }
  const State& mean() const { return x_; }
  const Covariance& covariance() const { return p_; }
  const UnscentedWeights<L>& weights() const { return w_; }
  const UkfCounters& counters() const { return counters_; }
  // The last update's innovation Y - Y_hat and predicted measurement Y_hat.
  const Measurement& innovation() const { return innovation_; }
  const Measurement& predicted_measurement() const { return y_hat_; }

  void reset(const State& x0, const Covariance& p0) {
    x_ = x0;
    p_ = p0;
    p0_ = p0;
  }

  // Integrates (4.26)-(4.27) over period_s in `substeps` RK4 steps. f(x) returns dX/dt of
  // the noise-free process model (4.23) with the input held; v is the intensity V.
  template <typename F>
  bool predict(F&& f, const Covariance& v, double period_s, int substeps) {
    if (!v.allFinite() || !(period_s > 0.0) || substeps < 1) {
      ++counters_.rejected_inputs;
      return false;
    }
    const double h = period_s / static_cast<double>(substeps);
    dynamics_failed_ = false;
    const State x_start = x_;
    const Covariance p_start = p_;
    for (int k = 0; k < substeps; ++k) {
      const Moments m0{x_, p_};
      const Moments k1 = rates(f, m0, v);
      const Moments k2 = rates(f, advanced(m0, k1, 0.5 * h), v);
      const Moments k3 = rates(f, advanced(m0, k2, 0.5 * h), v);
      const Moments k4 = rates(f, advanced(m0, k3, h), v);
      const State x = x_ + (h / 6.0) * (k1.x + 2.0 * k2.x + 2.0 * k3.x + k4.x);
      const Covariance p = p_ + (h / 6.0) * (k1.p + 2.0 * k2.p + 2.0 * k3.p + k4.p);
      if (dynamics_failed_ || !x.allFinite() || !p.allFinite()) {
        ++counters_.non_finite_dynamics;
        x_ = x_start;  // the whole prediction is dropped, not half of it
        p_ = p_start;
        reset_pending_ = false;
        return false;
      }
      x_ = x;
      p_ = conditioned(symmetrised(p));
      apply_pending_reset();
    }
    return true;
  }

  // The discrete update with measurement y and covariance r. Returns false (state kept) on
  // non-finite input or a Py that is not positive definite.
  bool update(const Measurement& y, const MeasurementCovariance& r) {
    if (!y.allFinite() || !r.allFinite()) {
      ++counters_.rejected_inputs;
      return false;
    }
    const SigmaPoints chi = sigma_points(x_, p_);
    const Mat<double, Ny, kPoints> ys = d_ * chi;  // H_m(chi^-)
    y_hat_ = ys * w_.mean;
    const MeasurementCovariance py =
        weighted_cross_covariance<L, Ny, Ny>(w_, ys, ys) + r;  // (4.28)
    const Mat<double, L, Ny> pxy = weighted_cross_covariance<L, L, Ny>(w_, chi, ys);
    const math::Cholesky<Ny> py_chol(symmetrised_small(py));
    if (!py_chol.ok()) {
      ++counters_.skipped_updates;
      return false;
    }
    // K = Pxy Py^-1, i.e. K^T = Py^-1 Pxy^T (Py symmetric).
    const Mat<double, L, Ny> gain = py_chol.template solve<L>(pxy.transpose()).transpose();
    innovation_ = y - y_hat_;
    x_ += gain * innovation_;
    const Covariance ikd = Covariance::Identity() - gain * d_;
    p_ = conditioned(
        symmetrised(ikd * p_ * ikd.transpose() + gain * r * gain.transpose()));  // Joseph form
    gain_ = gain;
    apply_pending_reset();
    return true;
  }

  const Mat<double, L, Ny>& gain() const { return gain_; }

  // Sigma points of (x, p), with the safeguard (3) above; public for tests and diagnostics.
  SigmaPoints sigma_points(const State& x, const Covariance& p) {
    const Covariance s = factor(p);
    SigmaPoints chi;
    chi.col(0) = x;
    for (int j = 0; j < L; ++j) {
      chi.col(1 + j) = x + w_.spread * s.col(j);
      chi.col(1 + L + j) = x - w_.spread * s.col(j);
    }
    return chi;
  }

 private:
  struct Moments {
    State x;
    Covariance p;
  };

  void apply_pending_reset() {
    if (reset_pending_) {
      p_ = p0_;
      reset_pending_ = false;
    }
  }

  static Covariance symmetrised(const Covariance& p) { return 0.5 * (p + p.transpose()); }
  static MeasurementCovariance symmetrised_small(const MeasurementCovariance& p) {
    return 0.5 * (p + p.transpose());
  }

  static Moments advanced(const Moments& m, const Moments& rate, double h) {
    return Moments{m.x + h * rate.x, symmetrised(m.p + h * rate.p)};
  }

  // chol(P) of a conditioned P (see conditioned()), or chol(P0) if P cannot be repaired.
  Covariance factor(const Covariance& p) {
    math::Cholesky<L> c(p);
    if (c.ok()) {
      return c.matrix_l();
    }
    const Covariance fixed = conditioned(p);
    if (c.compute(fixed)) {
      return c.matrix_l();
    }
    ++counters_.covariance_resets;
    reset_pending_ = true;  // applied once the current stage or update is done
    c.compute(p0_);
    return c.matrix_l();
  }

  // P itself if chol(P) succeeds; otherwise P with its variances raised to a floor of
  // 1e-12 of the largest one, loaded in proportion to its diagonal by the most negative
  // eigenvalue of its correlation matrix plus 1e-12 (Jacobi eigenvalues, bounded work).
  // Loading in proportion to each variance keeps the repair invisible to states whose
  // variances lie many decades below the others, where a uniform shift would swamp them.
  // Counted in covariance_repairs. A non-finite P is returned as is (the caller resets).
  Covariance conditioned(const Covariance& p) {
    if (math::Cholesky<L>(p).ok()) {
      return p;
    }
    if (!p.allFinite()) {
      return p;
    }
    ++counters_.covariance_repairs;
    constexpr double kRelativeFloor = 1e-12;
    Covariance q = p;
    const double largest = q.diagonal().maxCoeff();
    const double floor = kRelativeFloor * (largest > 0.0 ? largest : 1.0);
    for (int i = 0; i < L; ++i) {
      q(i, i) = q(i, i) > floor ? q(i, i) : floor;
    }
    const State var = q.diagonal();
    const State inv_sd = var.cwiseSqrt().cwiseInverse();
    const Covariance corr = inv_sd.asDiagonal() * q * inv_sd.asDiagonal();
    const auto eig = math::symmetric_eigenvalues<L>(corr);
    const double most_negative =
        eig.values.allFinite() && eig.values(0) < 0.0 ? -eig.values(0) : 0.0;
    return symmetrised(q + Covariance((most_negative + kRelativeFloor) * var.asDiagonal()));
  }

  template <typename F>
  Moments rates(F& f, const Moments& m, const Covariance& v) {
    const SigmaPoints chi = sigma_points(m.x, m.p);
    // The columns in the order 1..L, 0, 2L..L+1. A lower-triangular factor moves sigma point
    // 1 + j (and 1 + L + j) in coordinates j and after only, so this order puts every point
    // that differs from the mean in trailing coordinates alone right next to the mean: a
    // process model that keeps its work on the leading coordinates (the joint estimator: its
    // M(q) for X = [q; qd]) does it L + 1 times instead of 2L + 1. Each column is its own
    // evaluation, so the order does not change any figure.
    SigmaPoints fx;
    for (int j = 1; j <= L; ++j) {
      fx.col(j) = f(State(chi.col(j)));
    }
    fx.col(0) = f(State(chi.col(0)));
    for (int j = 2 * L; j > L; --j) {
      fx.col(j) = f(State(chi.col(j)));
    }
    if (!fx.allFinite()) {
      dynamics_failed_ = true;
      fx.setZero();
    }
    Moments r;
    r.x = fx * w_.mean;  // (4.26)
    const Covariance cross = weighted_cross_covariance<L, L, L>(w_, chi, fx);
    r.p = cross + cross.transpose() + v;  // (4.27)
    return r;
  }

  UnscentedWeights<L> w_;
  MeasurementMatrix d_;
  State x_;
  Covariance p_;
  Covariance p0_;
  Measurement innovation_ = Measurement::Zero();
  Measurement y_hat_ = Measurement::Zero();
  Mat<double, L, Ny> gain_ = Mat<double, L, Ny>::Zero();
  UkfCounters counters_{};
  bool reset_pending_ = false;
  bool dynamics_failed_ = false;
};

}  // namespace antsm::estimation
