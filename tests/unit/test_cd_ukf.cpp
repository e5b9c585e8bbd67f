#include "firmware/estimation/cd_ukf.hpp"
#include "firmware/estimation/joint_state_estimator.hpp"
#include "firmware/math/rk4.hpp"
#include "firmware/model/phantom_omni.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace antsm::estimation {
namespace test_cd_ukf_local {

// Matrix exponential by scaling and squaring of a Taylor series (an independent reference;
// the fixed-size loop never allocates).
template <int N>
Mat<double, N, N> expm(const Mat<double, N, N>& a) {
  const double norm = a.cwiseAbs().rowwise().sum().maxCoeff();
  int squarings = 0;
  double scale = 1.0;
  while (norm * scale > 0.1) {
    scale *= 0.5;
    ++squarings;
  }
  const Mat<double, N, N> x = a * scale;
  Mat<double, N, N> term = Mat<double, N, N>::Identity();
  Mat<double, N, N> sum = term;
  for (int k = 1; k < 20; ++k) {
    term = term * x / static_cast<double>(k);
    sum += term;
  }
  for (int k = 0; k < squarings; ++k) {
    sum = sum * sum;
  }
  return sum;
}

// Two damped spring-mass "joints": x = [q1 q2 v1 v2], q_dot = v, v_dot = -K q - C v + u.
struct Linear {
  Mat<double, 4, 4> a;
  Mat<double, 4, 2> b;
  Linear() {
    a.setZero();
    a.topRightCorner<2, 2>().setIdentity();
    a.bottomLeftCorner<2, 2>() = Vec<double, 2>(-4.0, -9.0).asDiagonal();
    a.bottomRightCorner<2, 2>() = Vec<double, 2>(-0.4, -0.2).asDiagonal();
    b.setZero();
    b.bottomRows<2>().setIdentity();
  }
};

// The exact discrete Kalman filter of the same continuous-discrete problem: Van Loan's
// construction for the transition, the input and the discretised process noise.
struct ExactKalman {
  Mat<double, 4, 4> phi;
  Mat<double, 4, 2> gamma;
  Mat<double, 4, 4> qd;
  Vec<double, 4> x;
  Mat<double, 4, 4> p;

  ExactKalman(const Linear& sys, const Mat<double, 4, 4>& q, double h) {
    Mat<double, 6, 6> aug = Mat<double, 6, 6>::Zero();
    aug.topLeftCorner<4, 4>() = sys.a * h;
    aug.topRightCorner<4, 2>() = sys.b * h;
    const Mat<double, 6, 6> e = expm<6>(aug);
    phi = e.topLeftCorner<4, 4>();
    gamma = e.topRightCorner<4, 2>();
    Mat<double, 8, 8> vl = Mat<double, 8, 8>::Zero();
    vl.topLeftCorner<4, 4>() = -sys.a * h;
    vl.topRightCorner<4, 4>() = q * h;
    vl.bottomRightCorner<4, 4>() = sys.a.transpose() * h;
    const Mat<double, 8, 8> f = expm<8>(vl);
    qd = f.bottomRightCorner<4, 4>().transpose() * f.topRightCorner<4, 4>();
  }

  void predict(const Vec<double, 2>& u) {
    x = phi * x + gamma * u;
    p = phi * p * phi.transpose() + qd;
  }
  void update(const Vec<double, 2>& y, const Mat<double, 2, 2>& r) {
    Mat<double, 2, 4> d = Mat<double, 2, 4>::Zero();
    d.leftCols<2>().setIdentity();
    const Mat<double, 2, 2> s = d * p * d.transpose() + r;
    const Mat<double, 4, 2> k = p * d.transpose() * s.inverse();
    x += k * (y - d * x);
    p = (Mat<double, 4, 4>::Identity() - k * d) * p;
  }
};

TEST(CdUkf, EqualsTheKalmanFilterOnALinearSystem) {
  // With a linear process and measurement the unscented transform is exact, so the CD-UKF
  // must reproduce the Kalman filter; the only differences are RK4's truncation (h = 0.25
  // ms, ||A h|| < 0.01: ~1e-12 per period) and the rounding of the mu = 1e-3 weights.
  const Linear sys;
  const double period = 1e-3;
  Mat<double, 4, 4> q = Vec<double, 4>(0.01, 0.02, 0.5, 0.3).asDiagonal();
  const Mat<double, 2, 2> r = Vec<double, 2>(0.01, 0.04).asDiagonal();
  Mat<double, 2, 4> d = Mat<double, 2, 4>::Zero();
  d.leftCols<2>().setIdentity();
  const Vec<double, 4> x0(0.3, -0.2, 0.0, 0.1);
  const Mat<double, 4, 4> p0 = Vec<double, 4>(0.1, 0.1, 1.0, 1.0).asDiagonal();
  CdUkf<4, 2> ukf(UnscentedParameters{}, d, x0, p0);
  ASSERT_TRUE(ukf.valid());
  ExactKalman kf(sys, q, period);
  kf.x = x0;
  kf.p = p0;
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  Vec<double, 4> truth(0.5, 0.1, -0.3, 0.2);
  double worst_x = 0.0;
  double worst_p = 0.0;
  for (int k = 0; k < 3000; ++k) {
    const double t = k * period;
    const Vec<double, 2> u(std::sin(3.0 * t), 0.5 * std::cos(2.0 * t));
    truth = kf.phi * truth + kf.gamma * u;
    const Vec<double, 2> y = truth.head<2>() + Vec<double, 2>(0.1 * n(rng), 0.2 * n(rng));
    const auto f = [&](const Vec<double, 4>& x) -> Vec<double, 4> { return sys.a * x + sys.b * u; };
    ASSERT_TRUE(ukf.predict(f, q, period, 4));
    kf.predict(u);
    ASSERT_TRUE(ukf.update(y, r));
    kf.update(y, r);
    worst_x = std::max(worst_x, (ukf.mean() - kf.x).cwiseAbs().maxCoeff());
    worst_p = std::max(
        worst_p, ((ukf.covariance() - kf.p).cwiseAbs().maxCoeff()) / kf.p.cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst_x, 1e-8);
  EXPECT_LT(worst_p, 1e-7);
  EXPECT_EQ(ukf.counters().covariance_repairs, 0U);
}

bool positive_definite(const Mat<double, 4, 4>& p) {
  return math::Cholesky<4>(p).ok() && (p - p.transpose()).cwiseAbs().maxCoeff() == 0.0;
}

TEST(CdUkf, CovarianceStaysPositiveDefiniteOnAHardCase) {
  // A nonlinear pendulum pair (stiffness 10, damping 0.01) with an almost exact sensor
  // (R = 1e-10), P0 spanning 12 decades, no process noise on three of the four states
  // (their variances collapse towards zero, as the thesis's V = diag(0.01 I, 0) makes the
  // velocities' do) and the thesis's mu = 1e-3 weights (every weighted sum cancels terms of
  // 1e6). Without the repair of conditioned() P stops being positive definite at once here
  // (measured while writing this test: Cholesky failed on every one of the 5000
  // posteriors). With it, every stored P must be symmetric positive definite, no
  // reset may be needed, and the mean must keep tracking.
  const double period = 1e-3;
  Mat<double, 2, 4> d = Mat<double, 2, 4>::Zero();
  d.leftCols<2>().setIdentity();
  const Mat<double, 4, 4> p0 = Vec<double, 4>(1e2, 1e-10, 1e2, 1e-10).asDiagonal();
  CdUkf<4, 2> ukf(UnscentedParameters{}, d, Vec<double, 4>(1.0, -1.0, 0.0, 0.0), p0);
  const Mat<double, 4, 4> v = Vec<double, 4>(0.0, 0.0, 1e-10, 0.0).asDiagonal();
  const Mat<double, 2, 2> r = Vec<double, 2>(1e-10, 1e-10).asDiagonal();
  const auto f = [](const Vec<double, 4>& x) -> Vec<double, 4> {
    return Vec<double, 4>(x(2), x(3), -10.0 * std::sin(x(0)) - 0.01 * x(2),
                          -10.0 * std::sin(x(1) - x(0)) - 0.01 * x(3));
  };
  Vec<double, 4> truth(0.9, -0.8, 0.0, 0.0);
  for (int k = 0; k < 5000; ++k) {
    for (int s = 0; s < 20; ++s) {
      truth = math::rk4_step([&](double, const Vec<double, 4>& x) { return f(x); }, 0.0, truth,
                             period / 20.0);
    }
    ukf.predict(f, v, period, 4);
    ukf.update(truth.head<2>(), r);
    ASSERT_TRUE(positive_definite(ukf.covariance())) << "step " << k;
    ASSERT_TRUE(ukf.mean().allFinite());
  }
  EXPECT_GT(ukf.counters().covariance_repairs, 0U);  // the safeguard was exercised
  EXPECT_EQ(ukf.counters().covariance_resets, 0U);
  // Angles to 10 sqrt(R) = 1e-4 rad.
  EXPECT_LT((ukf.mean().head<2>() - truth.head<2>()).cwiseAbs().maxCoeff(), 1e-4);
}

TEST(CdUkf, IndefiniteCovarianceIsRepairedAndCounted) {
  Mat<double, 2, 4> d = Mat<double, 2, 4>::Zero();
  d.leftCols<2>().setIdentity();
  CdUkf<4, 2> ukf(UnscentedParameters{}, d, Vec<double, 4>::Zero(), Mat<double, 4, 4>::Identity());
  Mat<double, 4, 4> bad = Mat<double, 4, 4>::Identity();
  bad(3, 3) = -0.5;  // indefinite
  const auto chi = ukf.sigma_points(Vec<double, 4>::Zero(), bad);
  EXPECT_TRUE(chi.allFinite());
  EXPECT_EQ(ukf.counters().covariance_repairs, 1U);
  EXPECT_EQ(ukf.counters().covariance_resets, 0U);
  Mat<double, 4, 4> nan = Mat<double, 4, 4>::Identity();
  nan(0, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(ukf.sigma_points(Vec<double, 4>::Zero(), nan).allFinite());
  EXPECT_EQ(ukf.counters().covariance_resets, 1U);
}

TEST(CdUkf, RejectsNonFiniteInputsAndKeepsItsState) {
  Mat<double, 2, 4> d = Mat<double, 2, 4>::Zero();
  d.leftCols<2>().setIdentity();
  const Vec<double, 4> x0(0.1, 0.2, 0.3, 0.4);
  CdUkf<4, 2> ukf(UnscentedParameters{}, d, x0, Mat<double, 4, 4>::Identity());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(ukf.update(Vec<double, 2>(nan, 0.0), Mat<double, 2, 2>::Identity()));
  EXPECT_FALSE(ukf.predict([](const Vec<double, 4>& x) { return x; },
                           Mat<double, 4, 4>::Constant(nan), 1e-3, 1));
  EXPECT_EQ(ukf.counters().rejected_inputs, 2U);
  const auto blows_up = [](const Vec<double, 4>&) {
    return Vec<double, 4>::Constant(std::numeric_limits<double>::infinity());
  };
  EXPECT_FALSE(ukf.predict(blows_up, Mat<double, 4, 4>::Zero(), 1e-3, 1));
  EXPECT_EQ(ukf.mean(), x0);
  EXPECT_TRUE(ukf.covariance().allFinite());
}

TEST(JointStateEstimator, OmniVelocityBeatsDifferentiationAndLearnsTheNoise) {
  // A simulated Omni under a smooth torque, encoders with 0.01 rad noise; the estimator
  // starts with R a hundred times too small and the true model. Its velocity error must be
  // far below that of differencing the noisy angles (0.01 sqrt(2) / 1 ms = 14 rad/s RMS),
  // and the R estimate within 10% of the truth after 5 s (5000 innovations: the sampling
  // spread is sqrt(2/5000) = 2%, the innovation's own P term adds < 1% here).
  const model::PhantomOmni omni;
  JointEstimatorConfig<3> c;
  c.measurement_variance = Vec3::Constant(1e-6);
  c.process_intensity << 1e-6, 1e-6, 1e-6, 1e-2, 1e-2, 1e-2;
  c.initial_variance << 1e-4, 1e-4, 1e-4, 1e-2, 1e-2, 1e-2;
  JointStateEstimator<model::PhantomOmni> est(omni, c);
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0.0, 0.01);
  Vec<double, 6> x;
  x << 0.1, 0.5, -0.6, 0.0, 0.0, 0.0;
  const auto rate = [&](const Vec<double, 6>& s, const Vec3& tau) {
    const auto dyn = omni.dynamics(s.head<3>(), s.tail<3>());
    Vec<double, 6> out;
    out << s.tail<3>(), dyn.inertia.ldlt().solve(tau - dyn.coriolis_qd - dyn.gravity);
    return out;
  };
  Vec3 tau = Vec3::Zero();
  double err2 = 0.0;
  int count = 0;
  for (int k = 0; k < 5000; ++k) {
    const double t = k * 1e-3;
    for (int s = 0; s < 10; ++s) {
      x = math::rk4_step([&](double, const Vec<double, 6>& st) { return rate(st, tau); }, 0.0, x,
                         1e-4);
    }
    const Vec3 y = x.head<3>() + Vec3(n(rng), n(rng), n(rng));
    ASSERT_TRUE(est.step(y, tau));
    if (t > 1.0) {
      err2 += (est.velocity() - x.tail<3>()).squaredNorm();
      ++count;
    }
    const auto g = omni.gravity(x.head<3>());
    tau = g + Vec3(0.02 * std::sin(2.0 * t), 0.03 * std::sin(3.0 * t), 0.02 * std::cos(t));
  }
  const double rms = std::sqrt(err2 / count);
  EXPECT_LT(rms, 0.1);  // against 14 rad/s for differencing
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(est.measurement_variance()(i) / 1e-4, 1.0, 0.1) << "joint " << i;
  }
  EXPECT_EQ(est.filter().counters().covariance_resets, 0U);
}

// The Omni without its SplitDynamics half: the estimator then evaluates dynamics(q, qd) at
// every sigma point, with nothing kept between them.
class UnsplitOmni {
 public:
  static constexpr int kDof = 3;
  using JointVector = model::PhantomOmni::JointVector;
  using JointMatrix = model::PhantomOmni::JointMatrix;
  model::DhTable<3> dh_table() const { return o_.dh_table(); }
  model::Pose forward_kinematics(const JointVector& q) const { return o_.forward_kinematics(q); }
  Mat<double, 6, 3> geometric_jacobian(const JointVector& q) const {
    return o_.geometric_jacobian(q);
  }
  Mat<double, 6, 3> geometric_jacobian_derivative(const JointVector& q,
                                                  const JointVector& qd) const {
    return o_.geometric_jacobian_derivative(q, qd);
  }
  JointMatrix inertia(const JointVector& q) const { return o_.inertia(q); }
  JointMatrix coriolis(const JointVector& q, const JointVector& qd) const {
    return o_.coriolis(q, qd);
  }
  JointVector gravity(const JointVector& q) const { return o_.gravity(q); }
  model::DynamicsTerms<3> dynamics(const JointVector& q, const JointVector& qd) const {
    return o_.dynamics(q, qd);
  }
  double potential_energy(const JointVector& q) const { return o_.potential_energy(q); }
  model::JointLimits<3> limits() const { return model::PhantomOmni::limits(); }

 private:
  model::PhantomOmni o_;
};
static_assert(model::SplitDynamics<model::PhantomOmni>);
static_assert(model::ArmModel<UnsplitOmni> && !model::SplitDynamics<UnsplitOmni>);

TEST(JointStateEstimator, KeepingThePositionTermsChangesNoBit) {
  // The estimator keeps M(q), G(q) and their factorisation between sigma points with the same
  // q. Against the same filter that evaluates dynamics(q, qd) at every point, over 2000
  // periods of noisy angles and a varying torque (two RK4 sub-steps, adaptive R and V): the
  // means, covariances and noise estimates are equal to the last bit.
  JointEstimatorConfig<3> c;
  c.substeps = 2;
  c.adapt_process_noise = true;
  c.process_intensity << 1e-6, 1e-6, 1e-6, 1e-2, 1e-2, 1e-2;
  JointStateEstimator<model::PhantomOmni> kept(model::PhantomOmni(), c);
  JointStateEstimator<UnsplitOmni> plain(UnsplitOmni(), c);
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 0.01);
  for (int k = 0; k < 2000; ++k) {
    const double t = k * 1e-3;
    const Vec3 q(0.3 * std::sin(t), 0.6 + 0.2 * std::cos(2.0 * t), -1.0 + 0.3 * std::sin(3.0 * t));
    const Vec3 y = q + Vec3(n(rng), n(rng), n(rng));
    const Vec3 tau(0.02 * std::sin(2.0 * t), 0.1 + 0.03 * std::sin(3.0 * t), 0.05 * std::cos(t));
    ASSERT_EQ(kept.step(y, tau), plain.step(y, tau)) << "period " << k;
    ASSERT_EQ(kept.filter().mean(), plain.filter().mean()) << "period " << k;
    ASSERT_EQ(kept.filter().covariance(), plain.filter().covariance()) << "period " << k;
  }
  EXPECT_EQ(kept.measurement_variance(), plain.measurement_variance());
  EXPECT_EQ(kept.process_intensity(), plain.process_intensity());
}

}  // namespace test_cd_ukf_local
}  // namespace antsm::estimation
