// Leader (7.27)-(7.31) and follower (7.32)-(7.36) full-pose adaptive NTSM with mixed-type
// feedback: one step against an independent evaluation (weights, bounds, the + h_i term), the
// gravity hold before any packet, closed loops on simulated Omnis with delayed targets and
// neighbours, and rejection of non-finite input.
#include "firmware/control/smms/cooperative_ntsm.hpp"
#include "firmware/control/smms/leader_ntsm.hpp"

#include "firmware/model/model_uncertainty.hpp"
#include "tests/support/law_fixtures.hpp"
#include "tests/support/numeric.hpp"
#include "tests/support/omni_plant.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace antsm::control::smms {
namespace test_smms_cooperative_ntsm_local {

using model::PhantomOmni;
using Follower = CooperativeNtsm<PhantomOmni>;
using test::kControlPeriod;

using test::signed_pow;

MotionSample sample(double weight, const TaskMotion& m, TimeNs sent) {
  return MotionSample{weight, m, sent, true};
}

TEST(SmmsCooperativeNtsm, OneStepEqualsTheFollowerLaw735) {
  // One neighbour (a = 0.5) and the target (b = 1.5), zero nominal delays (so eps_sd = 0 and
  // B_sd = D sum w ||x_k_dot||_1), D = 0.02, the + h_i term; evaluated independently with the
  // Property 3.8 matrices of the 6x3 geometric Jacobian.
  const PhantomOmni omni;
  CooperativeNtsmConfig c;
  c.kappa.kappa0 = 0.5;
  c.theta0 = 0.02;
  c.delay_rate_bound = 0.02;
  c.switching.kind = SwitchingKind::kSaturation;
  c.switching.delta = 1.0;
  Follower law(omni, c);
  Follower::Input in;
  in.q = Vec3(-0.2, 0.5, -1.0);
  in.qd = Vec3(0.1, 0.2, -0.3);
  in.wrench << 0.0, 0.1, 0.3, 0.01, -0.02, 0.0;
  const TaskMotion self = test::omni_motion(in.q, in.qd, Vec3::Zero());
  const TaskMotion x_j =
      test::omni_motion(Vec3(-0.18, 0.52, -1.03), Vec3(0.0, 0.1, -0.2), Vec3(0.5, -0.3, 0.2));
  const TaskMotion x_d =
      test::omni_motion(Vec3(-0.21, 0.47, -0.98), Vec3(0.2, 0.1, -0.1), Vec3(-0.2, 0.4, 0.1));
  in.neighbours[0] = sample(0.5, x_j, 0);
  in.neighbour_count = 1;
  in.target = sample(1.5, x_d, 0);
  const Follower::Output out = law.step(in);
  ASSERT_EQ(out.status, StepStatus::kOk);
  ASSERT_FALSE(out.history_short);

  const auto quat = [](const Vec7& x) { return Eigen::Quaterniond(x(3), x(4), x(5), x(6)); };
  Vec6 e = Vec6::Zero();
  Vec6 e_dot = Vec6::Zero();
  Vec6 accel = Vec6::Zero();
  double rate_l1 = 0.0;
  double accel_l1 = 0.0;
  for (const auto& [w, x] : {std::pair{0.5, x_j}, std::pair{1.5, x_d}}) {
    const Eigen::Quaterniond err = quat(self.pose) * quat(x.pose).conjugate();
    Vec6 ek;
    ek << self.position() - x.position(), err.w() * err.vec();
    e += w * ek;
    e_dot += w * (self.twist - x.twist);
    accel += w * x.accel;
    rate_l1 += w * x.twist.lpNorm<1>();
    accel_l1 += w * x.accel.lpNorm<1>();
  }
  const double weight = 2.0;
  const double alpha = 1.4;
  Vec6 s;
  Vec6 ntsm;
  Vec6 inv_pow;
  for (int k = 0; k < 6; ++k) {
    s(k) = e(k) + signed_pow(e_dot(k), alpha);
    ntsm(k) = -signed_pow(e_dot(k), 2.0 - alpha) / alpha;
    inv_pow(k) = std::pow(std::abs(e_dot(k)), 1.0 - alpha);
  }
  const Mat<double, 6, 3> j = omni.geometric_jacobian(in.q);
  const Mat<double, 6, 3> jd = omni.geometric_jacobian_derivative(in.q, in.qd);
  const Mat<double, 3, 6> jp = (j.transpose() * j).inverse() * j.transpose();
  const Mat3 m = omni.inertia(in.q);
  const Mat<double, 6, 6> mx = jp.transpose() * m * jp;
  const Mat<double, 6, 6> cx = jp.transpose() * omni.coriolis(in.q, in.qd) * jp - mx * jd * jp;
  const Vec6 gx = jp.transpose() * omni.gravity(in.q);
  const double m_pinv = (j * m.inverse() * j.transpose()).cwiseAbs().colwise().sum().maxCoeff();
  Vec6 x_coord;
  x_coord << self.position(), self.pose(3) * self.pose.tail<3>();
  const double phi = 1.0 + x_coord.lpNorm<1>() + std::pow(self.twist.lpNorm<1>(), 2);
  const double b_sd = 0.02 * rate_l1;
  const double b_a = 0.02 * accel_l1;
  const Vec6 sat = s.lpNorm<1>() * s.cwiseSign();
  const Vec6 braces = ntsm + accel - (weight * m_pinv * 0.02 * phi + b_a + 0.5) * sat -
                      (b_sd / alpha) * inv_pow.cwiseProduct(sat);
  const Vec3 expected = j.transpose() * (cx * self.twist + gx + mx * braces / weight + in.wrench);
  EXPECT_DOUBLE_EQ(out.weight, weight);
  EXPECT_LT((out.e - e).norm(), 1e-14);
  EXPECT_LT((out.s - s).norm(), 1e-12);
  EXPECT_NEAR(out.bounds.self_delay, b_sd, 1e-12);
  EXPECT_NEAR(out.bounds.acceleration, b_a, 1e-12);
  EXPECT_LT((out.tau - expected).norm(), 1e-10 * (1.0 + expected.norm()));
}

TEST(SmmsCooperativeNtsm, CreateValidatesGainsAndDelays) {
  CooperativeNtsmConfig c;
  c.target_delay = 330 * kControlPeriod;
  EXPECT_TRUE(Follower::create(PhantomOmni(), c).has_value());
  c.neighbour_delay = -1;
  EXPECT_FALSE(Follower::create(PhantomOmni(), c).has_value());
  c.neighbour_delay = 0;
  c.target_delay = 2000 * kControlPeriod;  // beyond the 1024-sample history
  EXPECT_FALSE(Follower::create(PhantomOmni(), c).has_value());
  c.target_delay = 0;
  c.delay_rate_bound = -0.5;
  EXPECT_FALSE(Follower::create(PhantomOmni(), c).has_value());
  LeaderNtsmConfig l;
  l.nominal_delay = 300 * kControlPeriod;
  EXPECT_TRUE(LeaderNtsm<PhantomOmni>::create(PhantomOmni(), l).has_value());
  l.beta = -1.0;
  EXPECT_FALSE(LeaderNtsm<PhantomOmni>::create(PhantomOmni(), l).has_value());
}

TEST(SmmsCooperativeNtsm, HoldsGravityAndTheWrenchUntilASenderIsHeard) {
  // tau = C qd + G + J^T h_i (no acceleration) while W = 0.
  const PhantomOmni omni;
  Follower law(omni, CooperativeNtsmConfig{});
  Follower::Input in;
  in.q = Vec3(0.1, 0.6, -1.0);
  in.wrench << 0.0, 0.0, 0.5, 0.0, 0.0, 0.0;
  in.target.weight = 1.0;  // weight but no packet yet
  const Follower::Output out = law.step(in);
  EXPECT_TRUE(out.waiting);
  const Vec3 expected = omni.gravity(in.q) + omni.geometric_jacobian(in.q).transpose() * in.wrench;
  EXPECT_LT((out.tau - expected).norm(), 1e-12);
}

TEST(SmmsCooperativeNtsm, NonFiniteInputIsRejectedAndCounted) {
  Follower law(PhantomOmni(), CooperativeNtsmConfig{});
  Follower::Input in;
  in.q = Vec3(0.1, 0.6, -1.0);
  in.neighbour_count = 1;
  in.neighbours[0] = sample(1.0, TaskMotion{}, 0);
  in.neighbours[0].motion.accel(5) = std::numeric_limits<double>::quiet_NaN();
  Follower::Output out = law.step(in);
  EXPECT_EQ(out.status, StepStatus::kRejectedNonFinite);
  EXPECT_EQ(out.tau, Vec3::Zero());
  in.neighbours[0].valid = false;  // an invalid slot is not read
  out = law.step(in);
  EXPECT_NE(out.status, StepStatus::kRejectedNonFinite);
  in.wrench(2) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(law.step(in).status, StepStatus::kRejectedNonFinite);
  EXPECT_EQ(law.rejected(), 2U);
  LeaderNtsm<PhantomOmni> leader(PhantomOmni(), LeaderNtsmConfig{});
  LeaderNtsm<PhantomOmni>::Input lin;
  lin.qd(1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(leader.step(lin).status, StepStatus::kRejectedNonFinite);
  EXPECT_EQ(leader.rejected(), 1U);
}

// A motion delivered over a channel with a constant delay: the sample sent `delay` ago.
MotionSample delayed(const test::JointTrajectory& traj, TimeNs now, TimeNs delay, double w) {
  const TimeNs sent = std::max<TimeNs>(0, now - delay);
  return sample(w, traj.at(to_seconds(sent)), sent);
}

TEST(SmmsCooperativeNtsm, LeaderTracksTheDelayedTargetUnderUncertainty) {
  // §7.3 set-up for the leader: 20 % model uncertainty, kappa = 13, T1 = 0.3 s on the target and
  // the same nominal self-delay. With the delay constant the self-delayed error is the tracking
  // error T1 ago: e_0 -> 0 and x_0(t - T1) follows x_0^d (sent T1 ago). Bound as for the master
  // (pose error <= Delta d / kappa = 0.025 inside the saturation layer), after 5 s (Fig. 7.9:
  // "about 5 s"), and below half the start error (25 mm). The residual is mostly the
  // self-delay mismatch eps_sd = x_dot(t) - x_dot(t - T1) of (7.28), of order T1 |x_ddot|.
  const test::JointTrajectory traj;
  LeaderNtsmConfig c;
  c.kappa.kappa0 = 13.0;
  c.switching.kind = SwitchingKind::kSaturation;
  c.nominal_delay = 300 * kControlPeriod;
  c.delay_rate_bound = 0.0;  // constant delay: the printed (7.28) is exact
  c.theta_max = 0.05;        // as in the follower test below
  LeaderNtsm<model::ScaledArm<PhantomOmni>> leader(
      model::ScaledArm<PhantomOmni>(PhantomOmni(), {0.8, 0.8, 0.8}), c);
  test::OmniPlant plant;
  plant.q = traj.q0 + Vec3(0.05, -0.04, 0.06);
  double late = 0.0;
  double initial = 0.0;
  for (int n = 0; n < 8000; ++n) {
    LeaderNtsm<model::ScaledArm<PhantomOmni>>::Input in;
    in.now = n * kControlPeriod;
    in.q = plant.q;
    in.qd = plant.qd;
    in.target = delayed(traj, in.now, c.nominal_delay, 1.0);
    const auto out = leader.step(in);
    ASSERT_NE(out.status, StepStatus::kRejectedNonFinite);
    ASSERT_TRUE(out.tau.allFinite());
    if (n == 0) {
      initial = out.e.cwiseAbs().maxCoeff();
    }
    if (n >= 5000) {
      late = std::max(late, out.e.cwiseAbs().maxCoeff());
    }
    plant.advance(out.tau, Vec6::Zero(), to_seconds(kControlPeriod));
  }
  EXPECT_LT(late, 0.025);
  EXPECT_LT(late, 0.5 * initial);
}

TEST(SmmsCooperativeNtsm, FollowerTracksNeighbourAndTargetWithTheLoadWrench) {
  // A follower with one neighbour (a = 1) and the leader-forwarded target (b = 1), both on the
  // same reachable trajectory and delayed by 30 ms (a neighbour that tracks the same target, so
  // the two senders agree and e = 0 is reachable; with different delays they would ask for
  // different velocities), carrying a 0.5 N share of an object's weight (-h_i on the plant,
  // + h_i in the law; the §7.3 share of 2.2 N at a 0.2 m lever exceeds the Omni's 0.2-0.3 N m
  // of Table 3.4). Exact model without delay: e -> 0 well inside the boundary layer (1e-3).
  // 20 % uncertainty and 30 ms: the boundary-layer bound of the leader test (0.025); the
  // self-delay adds the mismatch eps_sd = x_dot(t) - x_dot(t - T2), of order T2 |x_ddot|.
  // Theta_hat is capped: (7.36) only grows (with W^2: W e and W e_dot), and unbounded it drove
  // the switching gain W M^M+ Theta_hat Phi into the thousands and the 1 kHz loop into
  // chattering at the torque limits (seen here without the cap: Theta_hat ~ 26 after 8 s).
  const test::JointTrajectory traj;
  for (const auto& [scale, delay] :
       {std::pair{1.0, TimeNs{0}}, std::pair{0.8, 30 * kControlPeriod}}) {
    CooperativeNtsmConfig c;
    c.kappa.kappa0 = 13.0;
    c.switching.kind = SwitchingKind::kSaturation;
    c.neighbour_delay = delay;
    c.target_delay = delay;
    c.delay_rate_bound = 0.0;
    c.theta_max = 0.05;  // the ceiling a real controller needs, see below
    CooperativeNtsm<model::ScaledArm<PhantomOmni>> law(
        model::ScaledArm<PhantomOmni>(PhantomOmni(), {scale, scale, scale}), c);
    test::OmniPlant plant;
    plant.q = traj.q0 + Vec3(-0.04, 0.05, -0.05);
    Vec6 load;
    load << 0.0, 0.0, 0.2, 0.0, 0.0, 0.0;  // the wrench the arm applies to the object
    double late = 0.0;
    int saturated = 0;
    for (int n = 0; n < 8000; ++n) {
      CooperativeNtsm<model::ScaledArm<PhantomOmni>>::Input in;
      in.now = n * kControlPeriod;
      in.q = plant.q;
      in.qd = plant.qd;
      in.neighbours[0] = delayed(traj, in.now, c.neighbour_delay, 1.0);
      in.neighbour_count = 1;
      in.target = delayed(traj, in.now, c.target_delay, 1.0);
      in.wrench = load;
      const auto out = law.step(in);
      ASSERT_NE(out.status, StepStatus::kRejectedNonFinite);
      if (n >= 5000) {
        saturated += out.status == StepStatus::kSaturated ? 1 : 0;
        late = std::max(late, out.e.cwiseAbs().maxCoeff());
        EXPECT_DOUBLE_EQ(out.weight, 2.0);
      }
      plant.advance(out.tau, -load,
                    to_seconds(kControlPeriod));  // the object pushes back: -h_i (7.2)
    }
    EXPECT_LT(late, scale == 1.0 ? 1e-3 : 0.025) << scale;
    EXPECT_EQ(saturated, 0) << scale;  // the load and the law fit the Table 3.4 limits
  }
}

}  // namespace test_smms_cooperative_ntsm_local
}  // namespace antsm::control::smms
