#include "sil/plant/arm_plant.hpp"
#include "sil/plant/disturbance.hpp"
#include "sil/plant/joint_sensor.hpp"

#include "firmware/model/phantom_omni.hpp"
#include "firmware/model/two_link_planar.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace antsm::sil {
namespace {

using model::PhantomOmni;
using Plant = ArmPlant<PhantomOmni>;

Plant::Config omni_config(const Vec3& q0) {
  Plant::Config c;
  c.q0 = q0;
  c.physics_step_s = 1e-4;
  return c;
}

// Joint 1 of the Omni is vertical (no gravity); hold joints 2, 3 with exact gravity torque.
Vec3 gravity_hold(const Plant& p) {
  return p.true_model().gravity(p.q());
}

TEST(ArmPlant, StictionHoldsBelowBreakawayAndSlipsAbove) {
  auto c = omni_config(Vec3(0.0, 0.8, -1.3));
  for (auto& j : c.stiction) {
    j.tau_static = 0.065;  // Table 3.4 joint 2 value on every joint for this test
  }
  Plant below(c);
  Plant above(c);
  for (int k = 0; k < 500; ++k) {  // 0.5 s
    Vec3 hold = gravity_hold(below);
    hold(0) += 0.05;  // 77 % of the breakaway torque on joint 1
    below.advance(hold, 1e-3);
    Vec3 push = gravity_hold(above);
    push(0) += 0.08;  // 123 %
    above.advance(push, 1e-3);
  }
  // Sticking: only the pre-sliding bristle deflection, ~0.05/0.065 of 1 mrad.
  EXPECT_LT(std::fabs(below.q()(0)), 1.5e-3);
  EXPECT_GT(above.q()(0), 0.05);
}

TEST(ArmPlant, TorqueIsClippedToTable34) {
  Plant p(omni_config(Vec3(0.0, 0.8, -1.3)));
  p.advance(Vec3(5.0, -5.0, 5.0), 1e-3);
  EXPECT_EQ(p.applied_torque(), Vec3(0.30, -0.29, 0.20));
  p.advance(Vec3(std::nan(""), 0.0, 0.0), 1e-3);
  EXPECT_EQ(p.applied_torque(), Vec3::Zero());  // non-finite commands are dropped, not applied
}

TEST(ArmPlant, HardStopHoldsAgainstTheLimit) {
  // Joint 1 pushed at full torque into its pi/3 stop: spring 50 N m/rad settles 0.3/50 beyond.
  Plant p(omni_config(Vec3(0.9, 0.8, -1.3)));
  for (int k = 0; k < 3000; ++k) {
    Vec3 tau = gravity_hold(p);
    tau(0) = 0.30;
    p.advance(tau, 1e-3);
  }
  EXPECT_NEAR(p.q()(0), std::numbers::pi / 3.0 + 0.30 / 50.0, 1e-3);
  EXPECT_LT(std::fabs(p.qd()(0)), 1e-3);
}

TEST(ArmPlant, FrictionDissipatesExactlyItsPower) {
  // With gravity held exactly, the kinetic energy can only go through the viscous friction:
  // KE(T) = KE(0) - integral of b qd1^2 (a 1 ms rectangle rule; 0.5 % tolerance).
  auto c = omni_config(Vec3(0.0, 0.8, -1.3));
  c.qd0 = Vec3(1.0, 0.0, 0.0);
  const double b = 0.01;
  c.friction = model::FrictionCoefficients{0.0, 0.0, 0.0, 0.0, 0.0, b};
  c.friction_mapping = FrictionMapping::kJointSpace;
  Plant p(c);
  const auto ke = [&] { return 0.5 * p.qd().dot(p.true_model().inertia(p.q()) * p.qd()); };
  const double ke0 = ke();
  double dissipated = 0.0;
  double prev = ke0;
  for (int k = 0; k < 500; ++k) {
    const double v0 = p.qd().squaredNorm();
    p.advance(gravity_hold(p), 1e-3);
    dissipated += b * 0.5 * (v0 + p.qd().squaredNorm()) * 1e-3;
    EXPECT_LT(ke(), prev);
    prev = ke();
  }
  EXPECT_NEAR(ke(), ke0 - dissipated, 5e-3 * ke0);
}

TEST(ArmPlant, EnvironmentPushesBack) {
  auto c = omni_config(Vec3(0.0, 0.8, -1.3));
  c.environment.enabled = true;
  c.environment.constant = Vec3(0.0, 0.0, 0.5);  // 0.5 N down on the end effector (6.3)
  Plant p(c);
  const Vec3 z0 = p.true_model().forward_kinematics(p.q()).p;
  for (int k = 0; k < 200; ++k) {
    p.advance(gravity_hold(p), 1e-3);
  }
  EXPECT_LT(p.true_model().forward_kinematics(p.q()).p(2), z0(2) - 1e-3);
  EXPECT_NEAR(p.environment_force_now()(2), 0.5, 1e-12);
}

TEST(Disturbance, BoundedAndDeterministic) {
  DisturbanceSpec<3> s;
  s.kind = DisturbanceKind::kRandom;
  s.amplitude = Vec3(0.01, 0.02, 0.03);
  s.bandwidth_hz = 5.0;
  Disturbance<3> a(s, 5, 1e-3);
  Disturbance<3> b(s, 5, 1e-3);
  double peak = 0.0;
  for (int k = 0; k < 20000; ++k) {
    const Vec3 d = a.sample(k * 1e-3);
    EXPECT_EQ(d, b.sample(k * 1e-3));
    EXPECT_TRUE((d.cwiseAbs().array() <= s.amplitude.array()).all());
    peak = std::max(peak, std::fabs(d(2)));
  }
  EXPECT_NEAR(peak, 0.03, 1e-12);  // the bound is reached (clipped), not exceeded
  s.kind = DisturbanceKind::kSinusoid;
  s.frequency_hz = 0.5;
  Disturbance<3> sine(s, 5, 1e-3);
  EXPECT_NEAR(sine.sample(0.5)(1), 0.02, 1e-15);  // sin(pi/2)
}

TEST(JointSensor, QuantisesToTheEncoderResolution) {
  SensorSpec<3> s;
  s.counts_per_rev = 4096;
  JointSensor<3> enc(s, 1);
  const double res = 2 * std::numbers::pi / 4096;
  const Vec3 m = enc.measure(Vec3(0.1, -0.2, 1.0));
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(std::remainder(m(k), res), 0.0, 1e-12);
    EXPECT_LE(std::fabs(m(k) - Vec3(0.1, -0.2, 1.0)(k)), res / 2 + 1e-15);
  }
  SensorSpec<3> n;
  n.noise_std = Vec3(1e-3, 0.0, 0.0);
  JointSensor<3> noisy(n, 2);
  double sq = 0.0;
  for (int k = 0; k < 100000; ++k) {
    const double e = noisy.measure(Vec3::Zero())(0);
    sq += e * e;
  }
  EXPECT_NEAR(std::sqrt(sq / 100000), 1e-3, 2e-5);  // 5 se of a variance estimate
}

TEST(JointSensor, NoiseBurstScalesTheNoiseInsideItsWindowOnly) {
  SensorSpec<3> n;
  n.noise_std = Vec3(1e-3, 0.0, 0.0);
  n.burst_factor = 10.0;
  n.burst_from_s = 1.0;
  n.burst_to_s = 2.0;
  JointSensor<3> s(n, 3);
  double in = 0.0;
  double out = 0.0;
  for (int k = 0; k < 20000; ++k) {
    const double a = s.measure(Vec3::Zero(), 1.5)(0);
    const double b = s.measure(Vec3::Zero(), 2.0)(0);  // the window is half-open
    in += a * a;
    out += b * b;
  }
  EXPECT_NEAR(std::sqrt(in / 20000), 1e-2, 5e-4);  // 5 se
  EXPECT_NEAR(std::sqrt(out / 20000), 1e-3, 5e-5);
}

TEST(Disturbance, IsZeroOutsideItsWindow) {
  DisturbanceSpec<2> d;
  d.kind = DisturbanceKind::kSinusoid;
  d.amplitude = Vec<double, 2>(0.1, 0.2);
  d.frequency_hz = 1.0;
  d.phase = Vec<double, 2>(1.0, 1.0);
  d.from_s = 1.0;
  d.to_s = 2.0;
  Disturbance<2> dist(d, 1, 1e-3);
  EXPECT_EQ(dist.sample(0.5), (Vec<double, 2>::Zero()));
  EXPECT_EQ(dist.sample(2.0), (Vec<double, 2>::Zero()));
  EXPECT_NEAR(dist.sample(1.25)(1), 0.2 * std::sin(2.0 * std::numbers::pi * 1.25 + 1.0), 1e-15);
}

}  // namespace
}  // namespace antsm::sil
