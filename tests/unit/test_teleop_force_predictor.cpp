// Force recovery (6.7) and prediction (6.8) on the master from delayed parameters, alone and
// in closed loop with the slave's estimator (6.5)-(6.6) over a delayed channel.
#include "firmware/control/teleop/force_predictor.hpp"

#include "firmware/control/teleop/force_estimator.hpp"
#include "firmware/math/delay_line.hpp"

#include "tests/support/law_fixtures.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace antsm::control::teleop {
namespace test_teleop_force_predictor_local {

using test::kControlPeriod;
constexpr TimeNs kDelay = 300'000'000;  // T2 = 0.3 s (§6.3)

TEST(TeleopForcePredictor, NoPacketNoForce) {
  const ForcePredictor<3> p;
  const ForcePrediction<3> out = p.step(0, Vec3(0.1, 0.0, 0.0), Vec3::Zero());
  EXPECT_FALSE(out.valid);
  EXPECT_EQ(out.predicted, Vec3::Zero());
  EXPECT_EQ(out.status, StepStatus::kOk);
}

TEST(TeleopForcePredictor, RecoversTheDelayedForceAndPredictsTheCurrentOne) {
  // Exact parameters of a spring-damper: (6.7) gives the force at the slave's state when the
  // packet left, (6.8) the force the same environment would exert at the master's state now.
  const Vec3 b(1.0, 2.0, 0.5);
  const Vec3 k(100.0, 50.0, 80.0);
  const Vec3 rest(0.1, 0.0, -0.05);
  const EnvironmentModel env = EnvironmentModel::spring_damper(b, k, rest);
  EnvironmentPacket<3> pkt;
  pkt.theta = *axis_parameters(env);
  pkt.position = Vec3(0.12, 0.01, -0.04);
  pkt.velocity = Vec3(0.1, -0.1, 0.0);
  pkt.sent = 1'000'000'000;
  pkt.valid = true;
  ForcePredictor<3> p;
  ASSERT_TRUE(p.receive(pkt));
  const Vec3 x_m(0.13, 0.02, -0.03);
  const Vec3 v_m(0.05, 0.0, 0.2);
  const ForcePrediction<3> out = p.step(pkt.sent + kDelay, x_m, v_m);
  ASSERT_TRUE(out.valid);
  EXPECT_EQ(out.age, kDelay);
  EXPECT_LT((out.recovered - env.force(pkt.position, pkt.velocity)).norm(), 1e-13);
  EXPECT_LT((out.predicted - env.force(x_m, v_m)).norm(), 1e-13);
}

TEST(TeleopForcePredictor, KeepsOnlyNewerFinitePackets) {
  ForcePredictor<3> p;
  EnvironmentPacket<3> a;
  a.valid = true;
  a.sent = 10;
  a.theta(0, 2) = 1.0;
  ASSERT_TRUE(p.receive(a));
  EnvironmentPacket<3> older = a;
  older.sent = 5;
  older.theta(0, 2) = 2.0;
  EXPECT_FALSE(p.receive(older));  // reordered by the network
  EnvironmentPacket<3> corrupt = a;
  corrupt.sent = 20;
  corrupt.theta(1, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(p.receive(corrupt));
  EnvironmentPacket<3> invalid = a;
  invalid.sent = 30;
  invalid.valid = false;
  EXPECT_FALSE(p.receive(invalid));
  EXPECT_EQ(p.held().sent, 10);
  EXPECT_DOUBLE_EQ(p.step(40, Vec3::Zero(), Vec3::Zero()).predicted(0), 1.0);
}

TEST(TeleopForcePredictor, NonFiniteMasterStateIsRejected) {
  ForcePredictor<3> p;
  EnvironmentPacket<3> a;
  a.valid = true;
  p.receive(a);
  const ForcePrediction<3> out =
      p.step(1, Vec3(std::numeric_limits<double>::quiet_NaN(), 0, 0), Vec3::Zero());
  EXPECT_EQ(out.status, StepStatus::kRejectedNonFinite);
  EXPECT_FALSE(out.valid);
  EXPECT_EQ(out.predicted, Vec3::Zero());
}

TEST(TeleopForcePredictor, PredictionErrorVanishesForAStaticEnvironment) {
  // §6.2.1 end to end: the slave rests in a static contact (f_e of §6.3), estimates Theta_hat
  // by (6.5)-(6.6) and sends it with its state; the packets arrive T2 = 0.3 s later; the master
  // sits where the slave is (synchronised motion) and predicts by (6.8). The slave's residual
  // decays like f / (1 + h0 t |Phi|^2) (see the estimator's test); the master sees it T2
  // late, so after 10 s the prediction error must be below f / (1 + h0 (10 - T2) |Phi|^2).
  const Vec3 x_s(0.15, -0.03, 0.02);
  const Vec3 f(0.025, 0.040, 0.030);
  ForceEstimatorConfig c;
  c.h0 = 1e3;
  auto est = ForceEstimator<3>::create(c);
  ASSERT_TRUE(est.has_value());
  math::DelayLine<EnvironmentPacket<3>, 512> channel;
  ForcePredictor<3> master;
  Vec3 error = f;
  for (int n = 0; n <= 10'000; ++n) {
    const TimeNs now = n * kControlPeriod;
    const ForceEstimate<3> e = est->step(now, x_s, Vec3::Zero(), f);
    EnvironmentPacket<3> pkt{e.theta, x_s, Vec3::Zero(), now, true};
    channel.push(now, pkt);
    EnvironmentPacket<3> arrived;
    if (channel.hold(now - kDelay, arrived) == math::DelayLookup::kOk) {
      master.receive(arrived);
    }
    const ForcePrediction<3> out = master.step(now, x_s, Vec3::Zero());
    if (out.valid) {
      error = out.predicted - f;
      EXPECT_EQ(out.age, kDelay);
    }
  }
  for (int k = 0; k < 3; ++k) {
    const double bound = f(k) / (1.0 + c.h0 * (10.0 - 0.3) * (1.0 + x_s(k) * x_s(k)));
    EXPECT_LE(std::abs(error(k)), bound * (1.0 + 1e-9));
    EXPECT_LT(std::abs(error(k)), 2e-4 * f(k));  // 1 / (1 + 9700 |Phi|^2): effectively zero
  }
}

}  // namespace test_teleop_force_predictor_local
}  // namespace antsm::control::teleop
