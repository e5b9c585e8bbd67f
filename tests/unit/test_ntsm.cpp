// Black-box tests of the NTSM and adaptive NTSM laws: closed loops against a simulated arm
// (RK4 on the joint dynamics), and their safety behaviour.
#include "firmware/control/adaptive_ntsm.hpp"
#include "firmware/control/ntsm.hpp"

#include "firmware/math/rk4.hpp"
#include "firmware/model/joint_dynamics.hpp"
#include "firmware/model/model_uncertainty.hpp"
#include "firmware/model/phantom_omni.hpp"
#include "firmware/model/two_link_planar.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace antsm::control {
namespace test_ntsm_local {

using model::TwoLinkPlanar;
using V2 = Vec<double, 2>;
constexpr TimeNs kPeriod = 200'000;  // 0.2 ms, as the chapter-4 scenarios

// A static leader (A^M = 0) at the pose of q_ref.
AgentState static_leader(const V2& q_ref) {
  const TwoLinkPlanar arm;
  AgentState s;
  s.pose = arm.forward_kinematics(q_ref).stacked();
  return s;
}

template <typename Law, typename Plant>
double run_to_static_leader(Law& law, const Plant& plant, const V2& q0, const V2& q_ref,
                            double seconds) {
  using State = Vec<double, 4>;
  State x;
  x << q0, V2::Zero();
  const AgentState leader = static_leader(q_ref);
  const auto steps = static_cast<int>(seconds / to_seconds(kPeriod));
  for (int k = 0; k < steps; ++k) {
    FollowerInput<2> in;
    in.now = k * kPeriod;
    in.q = x.head<2>();
    in.qd = x.tail<2>();
    in.leader = {1.0, leader, in.now, true};
    const auto out = law.step(in);
    EXPECT_NE(out.status, StepStatus::kRejectedNonFinite);
    const V2 tau = out.tau;
    const double h = 1e-4;
    for (int sub = 0; sub < 2; ++sub) {
      x = math::rk4_step(
          [&](double, const State& s) {
            State d;
            d << s.tail<2>(), model::forward_dynamics(plant, V2(s.head<2>()), V2(s.tail<2>()), tau);
            return d;
          },
          0.0, x, h);
    }
  }
  return (plant.forward_kinematics(V2(x.head<2>())).p - leader.position()).norm();
}

TEST(Ntsm, ReachesAStaticLeaderWithKnownDynamics) {
  // Remark 4.3: with A^M = 0 the error bound (4.20) vanishes, and the continuous law reaches
  // zero error. The discrete law switches sgn(s) once per period, so the velocity chatters by
  // about kappa dt and, through s = e_p + beta e_v^alpha, the position settles within
  // beta (kappa dt)^alpha of the target: 8.2e-5 m for kappa = 6 at 5 kHz (the thesis's
  // T = 0.05 s errors of 5.5e-5 m are at this level). Both task spaces must get there.
  NtsmConfig c;
  c.kappa.kappa0 = 6.0;
  const double floor = c.beta * std::pow(c.kappa.kappa0 * to_seconds(kPeriod), 1.4);
  Ntsm<TwoLinkPlanar, 3> position(TwoLinkPlanar(), c);
  EXPECT_LT(run_to_static_leader(position, TwoLinkPlanar(), V2(1.047, 1.047), V2(0.8, 0.3), 10.0),
            floor);
  Ntsm<TwoLinkPlanar, 7> full(TwoLinkPlanar(), c);
  EXPECT_LT(run_to_static_leader(full, TwoLinkPlanar(), V2(1.047, 1.047), V2(0.8, 0.3), 10.0),
            floor);
}

TEST(Ntsm, WaitsWithGravityHoldUntilANeighbourIsHeard) {
  Ntsm<TwoLinkPlanar, 3> law(TwoLinkPlanar(), NtsmConfig{});
  FollowerInput<2> in;
  in.q = V2(0.3, 0.4);
  const auto out = law.step(in);
  EXPECT_TRUE(out.waiting);
  EXPECT_LT((out.tau - TwoLinkPlanar().gravity(in.q)).norm(), 1e-12);
}

TEST(Ntsm, NonFiniteMeasurementCommandsZeroTorque) {
  Ntsm<model::PhantomOmni, 7> law(model::PhantomOmni(), NtsmConfig{});
  FollowerInput<3> in;
  in.q = Vec3(0.0, std::numeric_limits<double>::quiet_NaN(), -1.0);
  const auto out = law.step(in);
  EXPECT_EQ(out.status, StepStatus::kRejectedNonFinite);
  EXPECT_EQ(out.tau, Vec3::Zero());
}

TEST(Ntsm, TorqueIsClippedToTheDeviceLimits) {
  NtsmConfig c;
  c.kappa.kappa0 = 1e4;
  Ntsm<model::PhantomOmni, 3> law(model::PhantomOmni(), c);
  FollowerInput<3> in;
  in.q = Vec3(0.0, 0.8, -1.3);
  AgentState far;
  far.pose.head<3>() = Vec3(0.0, 0.2, 0.1);
  in.leader = {1.0, far, 0, true};
  const auto out = law.step(in);
  EXPECT_EQ(out.status, StepStatus::kSaturated);
  EXPECT_TRUE(
      (out.tau.cwiseAbs().array() <= model::PhantomOmni::limits().torque_max.array() + 1e-15)
          .all());
}

TEST(Ntsm, EstimationErrorTermOf439) {
  // (4.39) adds -W C_bar_x L M^M+ sgn(s) inside the braces. Against the same law without it,
  // the torque differs by M J+ (-L M^M+ C_x sat(s)) (tau = M J+ (a - J_dot q_dot) + C q_dot
  // + G with a the braces over W), with C_x and ||M_x^+||_1 = ||J M^-1 J^T||_1 computed here
  // from the model by Property 3.8.
  const model::PhantomOmni omni;
  NtsmConfig c;
  c.feedback = FeedbackType::kNoSelfDelay;
  c.kappa.kappa0 = 0.5;
  c.switching.kind = SwitchingKind::kSaturation;
  c.switching.delta = 10.0;  // inside the layer: sat(s) = (||s||_1 / Delta) sgn(s), (4.22)
  Ntsm<model::PhantomOmni, 3> plain(omni, c);
  c.velocity_error_bound = 0.02;
  Ntsm<model::PhantomOmni, 3> with_term(omni, c);
  FollowerInput<3> in;
  in.q = Vec3(0.1, 0.8, -1.3);
  in.qd = Vec3(0.3, -0.2, 0.4);
  AgentState target;
  target.pose.head<3>() = omni.forward_kinematics(in.q).p + Vec3(0.004, -0.003, 0.002);
  in.leader = {1.0, target, 0, true};
  const auto a = plain.step(in);
  const auto b = with_term.step(in);
  ASSERT_EQ(a.status, StepStatus::kOk);
  ASSERT_EQ(b.status, StepStatus::kOk);
  const Mat3 j = omni.geometric_jacobian(in.q).topRows<3>();
  const Mat3 jd = omni.geometric_jacobian_derivative(in.q, in.qd).topRows<3>();
  const Mat3 m = omni.inertia(in.q);
  const Mat3 ji = j.inverse();
  const Mat3 cx =
      ji.transpose() * omni.coriolis(in.q, in.qd) * ji - ji.transpose() * m * ji * jd * ji;
  const Mat3 mx_inv = j * m.inverse() * j.transpose();
  const double m_pinv = mx_inv.cwiseAbs().colwise().sum().maxCoeff();
  const Vec3 sat = (a.s.lpNorm<1>() / 10.0) * a.s.cwiseSign();
  const Vec3 extra = -0.02 * m_pinv * cx * sat;
  const Vec3 expected = m * ji * extra;
  EXPECT_LT((b.tau - a.tau - expected).norm(), 1e-9 * (1.0 + expected.norm()));
  EXPECT_GT(expected.norm(), 1e-6);  // the term is not negligible in this state
}

TEST(AdaptiveNtsm, ConvergesUnderHalfModelUncertainty) {
  // Chapter 5's premise: the true arm is twice the nominal model (Delta = true / 2); the
  // adaptive law (5.17) raises Theta_hat until the switching term dominates rho.
  AdaptiveNtsmConfig c;
  c.kappa.kappa0 = 10.0;
  c.beta = 1.0;
  AdaptiveNtsm<TwoLinkPlanar, 3> law(TwoLinkPlanar(), c);
  const model::ScaledArm<TwoLinkPlanar> truth(TwoLinkPlanar(), {2.0, 2.0, 2.0});
  const double e = run_to_static_leader(law, truth, V2(1.0, 1.0), V2(0.8, 0.3), 15.0);
  EXPECT_LT(e, 1e-4);
  EXPECT_GT(law.theta_hat(), 0.0);
}

TEST(AdaptiveNtsm, EstimateNeverDecreasesAndRespectsItsCeiling) {
  AdaptiveNtsmConfig c;
  c.kappa.kappa0 = 10.0;
  c.theta_max = 0.05;
  AdaptiveNtsm<TwoLinkPlanar, 3> law(TwoLinkPlanar(), c);
  AgentState far = static_leader(V2(0.2, 1.5));
  double last = 0.0;
  for (int k = 0; k < 2000; ++k) {
    FollowerInput<2> in;
    in.now = k * kPeriod;
    in.q = V2(1.0, 1.0);
    in.qd = V2(0.1, -0.1);
    in.leader = {1.0, far, in.now, true};
    const auto out = law.step(in);
    EXPECT_GE(out.theta_hat, last);
    last = out.theta_hat;
  }
  EXPECT_DOUBLE_EQ(last, 0.05);
}

TEST(AdaptiveNtsm, PublishesWhatNeighboursNeedForTheBounds) {
  AdaptiveNtsm<model::PhantomOmni, 3> law(model::PhantomOmni(), AdaptiveNtsmConfig{});
  FollowerInput<3> in;
  in.q = Vec3(0.0, 0.8, -1.3);
  in.qd = Vec3(0.1, 0.0, 0.0);
  in.leader = {1.0, AgentState{}, 0, true};
  const auto out = law.step(in);
  EXPECT_GT(out.published.regressor, 1.0);  // Phi = 1 + ||x||_1 + ||x_dot||_1^2
  EXPECT_GT(out.published.inertia_pinv_norm, 0.0);
  EXPECT_EQ(out.published.theta_hat, law.theta_hat());
}

}  // namespace test_ntsm_local
}  // namespace antsm::control
