// Wrench estimation (7.4)-(7.6) on the leader and prediction (7.7) on the master: the regressor
// states, convergence of the six per-axis estimators on a spring-damper-offset environment under
// a persistently exciting motion, and the prediction at the master's state.
#include "firmware/control/smms/wrench_estimation.hpp"

#include "tests/support/law_fixtures.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <limits>

namespace antsm::control::smms {
namespace test_smms_wrench_estimation_local {

using test::kControlPeriod;

TaskMotion leader_at(double t) {
  const Vec3 n = Vec3(0.3, -0.4, 0.87).normalized();
  const double angle = 0.3 * std::sin(1.3 * t);
  const Eigen::Quaterniond q(Eigen::AngleAxisd(angle, n));
  TaskMotion x;
  x.pose << 0.05 * std::sin(t), 0.1 + 0.04 * std::cos(1.7 * t), 0.03 * std::sin(2.3 * t), q.w(),
      q.x(), q.y(), q.z();
  x.twist << 0.05 * std::cos(t), -0.068 * std::sin(1.7 * t), 0.069 * std::cos(2.3 * t),
      0.39 * std::cos(1.3 * t) * n;
  return x;
}

// The environment of (6.3) per axis, on X = [p; eta eps] and x_dot = [p_dot; w].
WrenchParameters environment() {
  WrenchParameters theta;
  theta << 2.0, 40.0, 0.5,  //
      1.5, 30.0, -0.2,      //
      3.0, 60.0, 4.4,       // the object's weight in the offset
      0.02, 0.4, 0.01,      //
      0.01, 0.3, -0.02,     //
      0.03, 0.5, 0.0;
  return theta;
}

TEST(SmmsWrenchEstimation, RegressorStatesOf74) {
  const TaskMotion x = leader_at(0.8);
  const WrenchRegressorState s = wrench_regressor_state(x);
  EXPECT_EQ(s.coordinates.head<3>(), x.position());
  EXPECT_LT((s.coordinates.tail<3>() - x.pose(3) * x.pose.tail<3>()).norm(), 1e-15);  // eta eps
  EXPECT_EQ(s.rate, x.twist);
}

TEST(SmmsWrenchEstimation, EstimatorConvergesAndPredictorRecoversTheWrench) {
  // 20 s of exciting motion at 1 kHz, noise-free measurements h_0 = Theta Phi: the recursive
  // least-squares fit of (7.5)-(7.6) approaches the true parameters. The prior H(0)^-1 = 1e-6 I
  // against an information integral sum dt Phi Phi^T of about 2e-2 on the weakest (angular)
  // coordinates biases the fit by about 5e-5 relative; 1e-3 is asserted.
  auto est = WrenchEstimator::create(teleop::ForceEstimatorConfig{1e6, 0.0});
  ASSERT_TRUE(est.has_value());
  const WrenchParameters truth = environment();
  for (int n = 0; n <= 20000; ++n) {
    const TimeNs now = n * kControlPeriod;
    const TaskMotion x = leader_at(to_seconds(now));
    const WrenchRegressorState s = wrench_regressor_state(x);
    const Vec6 h0 = teleop::axis_force<6>(truth, teleop::axis_regressor<6>(s.coordinates, s.rate));
    const WrenchEstimate e = estimate_wrench(*est, now, x, h0);
    ASSERT_EQ(e.status, StepStatus::kOk);
  }
  const WrenchParameters err = est->theta() - truth;
  for (int k = 0; k < 6; ++k) {
    EXPECT_LT(std::abs(err(k, 1)), 1e-3 * std::abs(truth(k, 1))) << k;
    EXPECT_LT(std::abs(err(k, 2)), 1e-3 * (std::abs(truth(k, 2)) + 0.1)) << k;
  }
  // The master receives the packet and predicts at its own state (7.7): at the leader's state
  // it recovers the leader's wrench; elsewhere it evaluates the same environment there.
  WrenchPredictor predictor;
  const TimeNs sent = 20000 * kControlPeriod;
  const TaskMotion leader = leader_at(to_seconds(sent));
  ASSERT_TRUE(predictor.receive(wrench_packet(*est, sent, leader)));
  const TaskMotion master = leader_at(3.0);
  const WrenchPrediction p = predict_wrench(predictor, sent + 300 * kControlPeriod, master);
  ASSERT_TRUE(p.valid);
  EXPECT_EQ(p.age, 300 * kControlPeriod);
  const WrenchRegressorState ms = wrench_regressor_state(master);
  const Vec6 truth_at_master =
      teleop::axis_force<6>(truth, teleop::axis_regressor<6>(ms.coordinates, ms.rate));
  EXPECT_LT((p.predicted - truth_at_master).cwiseAbs().maxCoeff(), 0.05);  // N, N m
  EXPECT_NEAR(p.predicted(2), truth_at_master(2), 0.05);
}

TEST(SmmsWrenchEstimation, NonFiniteMeasurementIsRejected) {
  auto est = WrenchEstimator::create(teleop::ForceEstimatorConfig{});
  ASSERT_TRUE(est.has_value());
  Vec6 h0 = Vec6::Ones();
  estimate_wrench(*est, 0, leader_at(0.0), h0);
  h0(3) = std::numeric_limits<double>::quiet_NaN();
  const WrenchEstimate e = estimate_wrench(*est, kControlPeriod, leader_at(0.001), h0);
  EXPECT_EQ(e.status, StepStatus::kRejectedNonFinite);
  EXPECT_TRUE(est->theta().allFinite());
  WrenchPredictor predictor;
  WrenchPacket bad = wrench_packet(*est, 0, leader_at(0.0));
  bad.theta(1, 1) = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(predictor.receive(bad));
  EXPECT_FALSE(predict_wrench(predictor, kControlPeriod, leader_at(0.0)).valid);
}

}  // namespace test_smms_wrench_estimation_local
}  // namespace antsm::control::smms
