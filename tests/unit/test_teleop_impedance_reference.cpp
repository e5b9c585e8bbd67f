// Target impedance reference (6.9) against closed-form responses of the mass-damper and the
// mass-spring-damper, and its consistency (x_r_ddot of the output vs. finite differences).
#include "firmware/control/teleop/impedance_reference.hpp"

#include "tests/support/law_fixtures.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace antsm::control::teleop {
namespace test_teleop_impedance_reference_local {

using test::kControlPeriod;

// §6.3: M_r = diag(2, 2, 1.4), C_r = diag(1.5, 2, 1.5), g_r = (2.5, 2, 1.6), k_sc = 1.
ImpedanceConfig<3> thesis_config() {
  ImpedanceConfig<3> c;
  c.inertia = Vec3(2.0, 2.0, 1.4).asDiagonal();
  c.damping = Vec3(1.5, 2.0, 1.5).asDiagonal();
  c.bias = Vec3(2.5, 2.0, 1.6);
  return c;
}

ImpedanceReference<3> make(const ImpedanceConfig<3>& c, const Vec3& x0) {
  auto r = ImpedanceReference<3>::create(c, x0);
  EXPECT_TRUE(r.has_value());
  return *r;
}

TEST(TeleopImpedanceReference, MassDamperStepResponse) {
  // (6.9) as printed with constant forces: per axis m v' + c v = F - g, so
  // v(t) = (F - g)/c (1 - e^(-c t/m)), x(t) = x0 + (F - g)/c (t - m/c (1 - e^(-c t/m))).
  // F = k_sc1 f_h - k_sc2 f_e with k_sc1 = 2, k_sc2 = 0.5 checks the scaling factors.
  ImpedanceConfig<3> c = thesis_config();
  c.human_scale = 2.0;
  c.environment_scale = 0.5;
  const Vec3 x0(0.2, -0.07, -0.02);
  ImpedanceReference<3> r = make(c, x0);
  const Vec3 f_h(0.1, 0.07, 0.0);
  const Vec3 f_e(0.025, 0.040, 0.030);
  ImpedanceOutput<3> out;
  for (int n = 0; n <= 3000; ++n) {
    out = r.step(n * kControlPeriod, f_h, f_e);
  }
  const double t = 3.0;
  for (int k = 0; k < 3; ++k) {
    const double m = c.inertia(k, k);
    const double d = c.damping(k, k);
    const double net = 2.0 * f_h(k) - 0.5 * f_e(k) - c.bias(k);
    const double decay = 1.0 - std::exp(-d * t / m);
    // RK4 at 1 ms on a time constant of ~1 s: error ~ (dt/tau)^4 relative, far below 1e-10.
    EXPECT_NEAR(out.reference.x_dot(k), net / d * decay, 1e-10);
    EXPECT_NEAR(out.reference.x(k), x0(k) + net / d * (t - m / d * decay), 1e-10);
    EXPECT_NEAR(out.reference.x_ddot(k), net / m * std::exp(-d * t / m), 1e-10);
  }
  // The literal g_r drives the reference away at (F - g_r)/C_r ~ -1.6 m/s on x (header note).
  EXPECT_LT(out.reference.x_dot(0), -1.0);
}

TEST(TeleopImpedanceReference, SpringReadingSettlesAtTheStaticDeflection) {
  // g_r read as a stiffness diag(2.5, 2, 1.6) about the anchor: x_r -> x0 + K_r^-1 (f_h - f_e).
  ImpedanceConfig<3> c = thesis_config();
  c.stiffness = c.bias.asDiagonal();
  c.bias.setZero();
  const Vec3 x0(0.2, -0.07, -0.02);
  ImpedanceReference<3> r = make(c, x0);
  const Vec3 f_h(0.1, 0.07, 0.0);
  const Vec3 f_e(0.025, 0.040, 0.030);
  ImpedanceOutput<3> out;
  for (int n = 0; n <= 40'000; ++n) {
    out = r.step(n * kControlPeriod, f_h, f_e);
  }
  // Slowest mode: zeta = C / (2 sqrt(K M)), decay rate C/(2M) >= 0.375 /s: e^-15 after 40 s.
  const Vec3 expected = x0 + Vec3((f_h - f_e).cwiseQuotient(Vec3(2.5, 2.0, 1.6)));
  EXPECT_LT((out.reference.x - expected).cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_LT(out.reference.x_dot.cwiseAbs().maxCoeff(), 1e-7);
}

TEST(TeleopImpedanceReference, AccelerationIsTheDerivativeOfTheVelocity) {
  // The x_r_ddot the master uses as feedforward must be d/dt x_r_dot: central differences of
  // the output velocity under a time-varying human force (the §6.3 force, f = pi/10 rad/s,
  // sped up to 2 rad/s so that x_r_ddot varies). Difference error ~ dt^2 |x'''| / 6 ~ 1e-7.
  ImpedanceConfig<3> c = thesis_config();
  c.stiffness = c.bias.asDiagonal();
  c.bias.setZero();
  ImpedanceReference<3> r = make(c, Vec3::Zero());
  const auto f_h = [](double t) {
    return Vec3(0.03 * std::sin(2.0 * t) + 0.1, 0.07, 0.04 * std::sin(2.0 * t));
  };
  Vec3 v_prev = Vec3::Zero();
  Vec3 v_now = Vec3::Zero();
  Vec3 a_now = Vec3::Zero();
  double worst = 0.0;
  for (int n = 0; n <= 2000; ++n) {
    const double t = to_seconds(n * kControlPeriod);
    const ImpedanceOutput<3> out = r.step(n * kControlPeriod, f_h(t), Vec3::Zero());
    if (n >= 2) {
      const Vec3 central = (out.reference.x_dot - v_prev) / (2.0 * to_seconds(kControlPeriod));
      worst = std::max(worst, (central - a_now).cwiseAbs().maxCoeff());
    }
    v_prev = v_now;
    v_now = out.reference.x_dot;
    a_now = out.reference.x_ddot;
  }
  // The force is held over each period, so x_r_ddot jumps by M_r^-1 delta f per step; the
  // central difference averages the two sides: |delta f| <= 0.04 * 2 * 1e-3 N, / 1.4 kg.
  EXPECT_LT(worst, 0.5 * 0.08e-3 / 1.4 + 1e-6);
}

TEST(TeleopImpedanceReference, NonFiniteForceKeepsTheLastFiniteOne) {
  ImpedanceConfig<3> c = thesis_config();
  c.bias.setZero();
  ImpedanceReference<3> a = make(c, Vec3::Zero());
  ImpedanceReference<3> b = make(c, Vec3::Zero());
  const Vec3 f(0.1, 0.0, -0.1);
  const Vec3 bad(0.1, std::numeric_limits<double>::quiet_NaN(), 0.0);
  ImpedanceOutput<3> oa;
  ImpedanceOutput<3> ob;
  for (int n = 0; n <= 100; ++n) {
    oa = a.step(n * kControlPeriod, f, Vec3::Zero());
    const bool glitch = n >= 50 && n < 60;
    ob = b.step(n * kControlPeriod, glitch ? bad : f, Vec3::Zero());
    EXPECT_EQ(ob.status, glitch ? StepStatus::kRejectedNonFinite : StepStatus::kOk);
    EXPECT_TRUE(ob.reference.x.allFinite() && ob.reference.x_ddot.allFinite());
  }
  // Holding the last finite force through the glitch is exactly the unglitched trajectory.
  EXPECT_EQ(oa.reference.x, ob.reference.x);
  EXPECT_EQ(oa.reference.x_dot, ob.reference.x_dot);
}

TEST(TeleopImpedanceReference, LongGapIsIntegratedInSubsteps) {
  // One call after 2 s equals 2000 calls 1 ms apart with the same held force.
  ImpedanceConfig<3> c = thesis_config();
  ImpedanceReference<3> once = make(c, Vec3::Zero());
  ImpedanceReference<3> many = make(c, Vec3::Zero());
  const Vec3 f(0.3, -0.2, 0.1);
  once.step(0, f, Vec3::Zero());
  const ImpedanceOutput<3> o = once.step(2'000'000'000, f, Vec3::Zero());
  ImpedanceOutput<3> m;
  for (int n = 0; n <= 2000; ++n) {
    m = many.step(n * kControlPeriod, f, Vec3::Zero());
  }
  EXPECT_LT((o.reference.x - m.reference.x).norm(), 1e-12);
}

TEST(TeleopImpedanceReference, RejectsAnInvalidTargetInertia) {
  ImpedanceConfig<3> c = thesis_config();
  c.inertia(2, 2) = 0.0;
  EXPECT_FALSE(ImpedanceReference<3>::create(c, Vec3::Zero()).has_value());
  c = thesis_config();
  c.inertia(0, 1) = 0.5;  // not symmetric
  EXPECT_FALSE(ImpedanceReference<3>::create(c, Vec3::Zero()).has_value());
  c = thesis_config();
  c.damping(1, 1) = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(ImpedanceReference<3>::create(c, Vec3::Zero()).has_value());
}

}  // namespace test_teleop_impedance_reference_local
}  // namespace antsm::control::teleop
