// Recursive force-parameter estimation (6.5)-(6.6) against independent computations: the
// batch least-squares fit it must equal, the closed form for a static contact, the continuous
// law integrated finely, and convergence on a synthetic contact.
#include "firmware/control/teleop/force_estimator.hpp"

#include "tests/support/law_fixtures.hpp"
#include "tests/support/numeric.hpp"

#include <gtest/gtest.h>
#include <Eigen/Cholesky>

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <random>

namespace antsm::control::teleop {
namespace test_teleop_force_estimator_local {

using test::kControlPeriod;

ForceEstimator<3> make(const ForceEstimatorConfig& c,
                       const AxisParameters<3>& theta0 = AxisParameters<3>::Zero()) {
  auto e = ForceEstimator<3>::create(c, theta0);
  EXPECT_TRUE(e.has_value());
  return *e;
}

// Information-form recursion, written independently of the estimator's covariance form:
// I <- a I + dt Phi Phi^T, b <- a b + dt Phi f, theta = I^-1 b (per axis).
struct BatchFit {
  std::array<Mat3, 3> info{};
  std::array<Vec3, 3> rhs{};
  BatchFit(double h0, const AxisParameters<3>& theta0) {
    for (int k = 0; k < 3; ++k) {
      info[static_cast<std::size_t>(k)] = Mat3::Identity() / h0;
      rhs[static_cast<std::size_t>(k)] = theta0.row(k).transpose() / h0;
    }
  }
  void add(const AxisRegressor<3>& phi, const Vec3& f, double dt, double a) {
    for (int k = 0; k < 3; ++k) {
      const auto u = static_cast<std::size_t>(k);
      const Vec3 p = phi.row(k).transpose();
      info[u] = a * info[u] + dt * p * p.transpose();
      rhs[u] = a * rhs[u] + dt * p * f(k);
    }
  }
  AxisParameters<3> solve() const {
    AxisParameters<3> t;
    for (int k = 0; k < 3; ++k) {
      const auto u = static_cast<std::size_t>(k);
      t.row(k) = info[u].ldlt().solve(rhs[u]).transpose();
    }
    return t;
  }
};

void expect_equals_batch_fit(double forgetting) {
  ForceEstimatorConfig c;
  c.h0 = 50.0;
  c.forgetting_rate = forgetting;
  c.trace_max = std::numeric_limits<double>::infinity();  // forgetting always on
  AxisParameters<3> theta0;
  theta0 << 0.1, 2.0, -0.3, 0.0, 1.0, 0.2, 0.5, -1.0, 0.0;
  ForceEstimator<3> est = make(c, theta0);
  BatchFit batch(c.h0, theta0);
  test::Sampler s(611);
  TimeNs t = 0;
  est.step(t, Vec3::Zero(), Vec3::Zero(), Vec3::Zero());  // sets the time origin
  for (int n = 0; n < 400; ++n) {
    const TimeNs dt_ns = 500'000 + static_cast<TimeNs>(s.uniform(0.0, 1.5e6));  // jittered
    t += dt_ns;
    const Vec3 x = s.uniform<3>(-0.1, 0.1);
    const Vec3 v = s.uniform<3>(-0.3, 0.3);
    const Vec3 f = s.uniform<3>(-1.0, 1.0);  // not a model of x: a plain least-squares fit
    const ForceEstimate<3> out = est.step(t, x, v, f);
    ASSERT_EQ(out.status, StepStatus::kOk);
    const double dt = to_seconds(dt_ns);
    batch.add(axis_regressor<3>(x, v), f, dt, std::exp(-forgetting * dt));
  }
  const AxisParameters<3> expected = batch.solve();
  // Both are O(1) numbers from well-conditioned 3x3 solves; 400 rank-one updates leave
  // rounding near 1e-12.
  EXPECT_LT((est.theta() - expected).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + expected.norm()));
}

TEST(TeleopForceEstimator, EqualsTheLeastSquaresFitItsLawIntegrates) {
  expect_equals_batch_fit(0.0);  // (6.6) as printed
}

TEST(TeleopForceEstimator, EqualsTheExponentiallyWeightedFitWithForgetting) {
  expect_equals_batch_fit(2.0);
}

TEST(TeleopForceEstimator, StaticContactResidualFollowsTheClosedForm) {
  // A static contact, Phi{k} = [0, x_k, 1] constant, theta0 = 0: H^-1 = I/h0 + t Phi Phi^T,
  // so by Sherman-Morrison the residual is f / (1 + h0 t |Phi|^2) on every axis; it goes to
  // zero although b, k and c are not separately identifiable.
  ForceEstimatorConfig c;
  c.h0 = 1e3;
  ForceEstimator<3> est = make(c);
  const Vec3 x(0.2, -0.1, 0.05);
  const Vec3 f(0.025, 0.040, 0.030);  // §6.3
  ForceEstimate<3> out;
  for (int n = 0; n <= 2000; ++n) {
    out = est.step(n * kControlPeriod, x, Vec3::Zero(), f);
  }
  const double t = 2.0;
  for (int k = 0; k < 3; ++k) {
    const double phi2 = x(k) * x(k) + 1.0;
    const double expected = f(k) / (1.0 + c.h0 * t * phi2);
    EXPECT_NEAR(f(k) - out.force(k), expected, 1e-14);                // exact up to rounding
    EXPECT_LT(std::abs(f(k) - out.force(k)), 1e-3 * std::abs(f(k)));  // 1/(1 + 2000 |Phi|^2)
  }
}

// The continuous (6.5)-(6.6) for one axis, state [theta (3); H^-1 (9)], integrated by RK4.
Vec3 continuous_fit(double h0, double horizon, double h, const auto& phi_of_t, const auto& f_of_t) {
  using State = Vec<double, 12>;
  State z = State::Zero();
  Eigen::Map<Mat3>(z.data() + 3) = Mat3::Identity() / h0;
  const auto rhs = [&](double t, const State& s) {
    const Vec3 theta = s.head<3>();
    const Mat3 h_inv = Eigen::Map<const Mat3>(s.data() + 3);
    const Vec3 p = phi_of_t(t);
    State d;
    d.head<3>() = -h_inv.inverse() * p * (p.dot(theta) - f_of_t(t));  // (6.5), with the dot
    Eigen::Map<Mat3>(d.data() + 3) = p * p.transpose();               // (6.6)
    return d;
  };
  const auto steps = static_cast<int>(std::lround(horizon / h));
  for (int n = 0; n < steps; ++n) {
    const double t = n * h;
    const State k1 = rhs(t, z);
    const State k2 = rhs(t + h / 2, State(z + h / 2 * k1));
    const State k3 = rhs(t + h / 2, State(z + h / 2 * k2));
    const State k4 = rhs(t + h, State(z + h * k3));
    z += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return z.head<3>();
}

TEST(TeleopForceEstimator, ConvergesToTheContinuousLawAtFirstOrder) {
  // The sampled law is the rectangle rule of the continuous one: its deviation from a fine RK4
  // solution of (6.5)-(6.6) halves with the period. A smooth, exciting motion on axis 0.
  const auto x_of_t = [](double t) { return 0.05 * std::sin(2.0 * t) + 0.1; };
  const auto v_of_t = [](double t) { return 0.1 * std::cos(2.0 * t); };
  const auto phi_of_t = [&](double t) { return Vec3(v_of_t(t), x_of_t(t), 1.0); };
  const auto f_of_t = [&](double t) { return 0.8 * v_of_t(t) + 30.0 * x_of_t(t) - 2.0; };
  const double h0 = 100.0;
  const double horizon = 1.0;
  const Vec3 reference = continuous_fit(h0, horizon, 1e-5, phi_of_t, f_of_t);
  const auto sampled = [&](TimeNs period) {
    ForceEstimatorConfig c;
    c.h0 = h0;
    ForceEstimator<3> est = make(c);
    const auto n = static_cast<int>(std::lround(horizon / to_seconds(period)));
    for (int i = 0; i <= n; ++i) {
      const double t = to_seconds(i * period);
      est.step(i * period, Vec3(x_of_t(t), 0, 0), Vec3(v_of_t(t), 0, 0), Vec3(f_of_t(t), 0, 0));
    }
    return Vec3(est.theta().row(0).transpose());
  };
  const double e1 = (sampled(kControlPeriod) - reference).norm();
  const double e2 = (sampled(kControlPeriod / 2) - reference).norm();
  EXPECT_GT(e1, 1e-9);             // the comparison is not vacuous
  EXPECT_LT(e1, 0.05);             // O(dt): small against |theta| ~ 30
  EXPECT_NEAR(e1 / e2, 2.0, 0.3);  // first order in the period
}

TEST(TeleopForceEstimator, ConvergesToTheTrueParametersOnASyntheticContact) {
  // A sliding contact f_e = diag(b) x_dot + diag(k) (x - x_rest) + noise, excited on each axis
  // by a different sinusoid. With A = I/h0 + sum dt Phi Phi^T (accumulated here), the fit is
  // theta + A^-1 (theta0 - theta)/h0 + A^-1 sum dt Phi n: the prior's bias, computed exactly,
  // plus noise of standard deviation sigma sqrt(dt diag(A^-1)) per parameter. The estimate
  // must lie within |bias| + 5 sd of the truth.
  const Vec3 b(0.8, 1.5, 0.5);
  const Vec3 k(60.0, 120.0, 90.0);
  const Vec3 rest(0.15, -0.05, -0.02);
  const EnvironmentModel env = EnvironmentModel::spring_damper(b, k, rest);
  const AxisParameters<3> truth = *axis_parameters(env);
  ForceEstimatorConfig c;
  c.h0 = 1e6;
  ForceEstimator<3> est = make(c);
  const double sigma = 1e-3;  // N
  std::mt19937 rng(612);
  std::normal_distribution<double> noise(0.0, sigma);
  std::array<Mat3, 3> info;
  info.fill(Mat3::Identity() / c.h0);
  const double dt = to_seconds(kControlPeriod);
  const Vec3 w(1.3, 2.1, 3.4);
  for (int n = 0; n <= 5000; ++n) {
    const double t = n * dt;
    const Vec3 s(std::sin(w(0) * t), std::sin(w(1) * t), std::sin(w(2) * t));
    const Vec3 co(std::cos(w(0) * t), std::cos(w(1) * t), std::cos(w(2) * t));
    const Vec3 x = rest + 0.03 * s;
    const Vec3 v = 0.03 * w.cwiseProduct(co);
    const Vec3 f = env.force(x, v) + Vec3(noise(rng), noise(rng), noise(rng));
    est.step(n * kControlPeriod, x, v, f);
    if (n > 0) {  // the first call only sets the clock
      const AxisRegressor<3> phi = axis_regressor<3>(x, v);
      for (int a = 0; a < 3; ++a) {
        info[static_cast<std::size_t>(a)] += dt * phi.row(a).transpose() * phi.row(a);
      }
    }
  }
  for (int a = 0; a < 3; ++a) {
    const Mat3 a_inv = info[static_cast<std::size_t>(a)].inverse();
    const Vec3 bias = -a_inv * truth.row(a).transpose() / c.h0;  // theta0 = 0
    for (int p = 0; p < 3; ++p) {
      const double sd = sigma * std::sqrt(dt * a_inv(p, p));
      EXPECT_NEAR(est.theta()(a, p), truth(a, p) + bias(p), 5.0 * sd)
          << "axis " << a << " parameter " << p;
      EXPECT_LT(std::abs(bias(p)) + 5.0 * sd, 0.02 * std::abs(truth(a, p)) + 1e-3)
          << "the test must be able to tell a wrong fit: axis " << a << " parameter " << p;
    }
  }
}

TEST(TeleopForceEstimator, ForgettingFollowsAStiffnessChange) {
  // The printed law's gain decays like 1/t, so after a change of contact it adapts slowly;
  // forgetting at 5/s follows within a few time constants. Axis 0, k: 50 -> 100 N/m at t = 3 s.
  const auto run = [](double lambda) {
    ForceEstimatorConfig c;
    c.h0 = 1e3;
    c.forgetting_rate = lambda;
    c.trace_max = 1e7;  // far above what this excitation leaves in H
    ForceEstimator<3> est = make(c);
    for (int n = 0; n <= 6000; ++n) {
      const double t = to_seconds(n * kControlPeriod);
      const double x = 0.02 * std::sin(3.0 * t);
      const double v = 0.06 * std::cos(3.0 * t);
      const double k = t < 3.0 ? 50.0 : 100.0;
      est.step(n * kControlPeriod, Vec3(x, 0, 0), Vec3(v, 0, 0), Vec3(k * x + 0.2 * v, 0, 0));
    }
    return est.theta()(0, 1);
  };
  EXPECT_NEAR(run(5.0), 100.0, 0.01);  // 3 s at 5/s: e^-15 of the old data's weight left
  EXPECT_LT(run(0.0), 90.0);           // half the data still says 50 N/m
}

TEST(TeleopForceEstimator, NonFiniteMeasurementIsRejectedAndChangesNothing) {
  ForceEstimator<3> est = make(ForceEstimatorConfig{});
  est.step(0, Vec3(0.1, 0.1, 0.1), Vec3::Zero(), Vec3(1, 1, 1));
  est.step(kControlPeriod, Vec3(0.1, 0.1, 0.1), Vec3::Zero(), Vec3(1, 1, 1));
  const AxisParameters<3> before = est.theta();
  const Mat3 h_before = est.gain_matrix(1);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const ForceEstimate<3> out =
      est.step(2 * kControlPeriod, Vec3(0.1, nan, 0.1), Vec3::Zero(), Vec3(1, 1, 1));
  EXPECT_EQ(out.status, StepStatus::kRejectedNonFinite);
  EXPECT_EQ(est.theta(), before);
  EXPECT_EQ(est.gain_matrix(1), h_before);
  EXPECT_TRUE(out.theta.allFinite());
  const ForceEstimate<3> inf = est.step(3 * kControlPeriod, Vec3::Zero(), Vec3::Zero(),
                                        Vec3(std::numeric_limits<double>::infinity(), 0, 0));
  EXPECT_EQ(inf.status, StepStatus::kRejectedNonFinite);
  EXPECT_EQ(est.theta(), before);
}

TEST(TeleopForceEstimator, RejectsInvalidConfiguration) {
  ForceEstimatorConfig c;
  c.h0 = 0.0;
  EXPECT_FALSE(ForceEstimator<3>::create(c).has_value());
  c.h0 = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(ForceEstimator<3>::create(c).has_value());
  c.h0 = 1.0;
  c.forgetting_rate = -1.0;
  EXPECT_FALSE(ForceEstimator<3>::create(c).has_value());
  c.forgetting_rate = 0.0;
  AxisParameters<3> bad = AxisParameters<3>::Zero();
  bad(1, 1) = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(ForceEstimator<3>::create(c, bad).has_value());
  EXPECT_TRUE(ForceEstimator<3>::create(c).has_value());
}

}  // namespace test_teleop_force_estimator_local
}  // namespace antsm::control::teleop
