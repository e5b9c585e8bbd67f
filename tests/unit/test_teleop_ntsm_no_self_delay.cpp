// The model-based NTSM baseline of [108] (feedback without self-delay): one step against an
// independent task-space evaluation, convergence to a static master, safety behaviour.
#include "firmware/control/teleop/ntsm_no_self_delay.hpp"

#include "firmware/math/rk4.hpp"
#include "firmware/model/joint_dynamics.hpp"
#include "firmware/model/phantom_omni.hpp"

#include "tests/support/law_fixtures.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace antsm::control::teleop {
namespace test_teleop_ntsm_no_self_delay_local {

using model::PhantomOmni;
using test::kControlPeriod;

TEST(TeleopNtsmNoSelfDelay, OneStepEqualsTheLaw337) {
  // u = C_x x_dot + g_x + M_x {-e_v^(2-a)/(a b) + x_m_ddot - (D + kappa) sat(s)} + f_e with the
  // current own state against the delayed master state; Property 3.8 for the task matrices.
  const PhantomOmni omni;
  NtsmNoSelfDelayConfig c;
  c.kappa.kappa0 = 0.3;
  c.disturbance_bound = 0.2;
  c.switching.kind = SwitchingKind::kSaturation;
  c.switching.delta = 1.0;
  NtsmNoSelfDelay<PhantomOmni> law(omni, c);
  SlaveInput<3> in;
  in.q = Vec3(-0.1, 0.9, -1.4);
  in.qd = Vec3(0.1, 0.2, -0.1);
  in.f_e = Vec3(0.02, -0.01, 0.03);
  const Mat3 j = omni.geometric_jacobian(in.q).topRows<3>();
  const Mat3 jd = omni.geometric_jacobian_derivative(in.q, in.qd).topRows<3>();
  const Vec3 x = omni.forward_kinematics(in.q).p;
  const Vec3 xd = j * in.qd;
  const Vec3 x_m = x + Vec3(0.003, 0.002, -0.004);
  const Vec3 v_m(0.01, -0.02, 0.0);
  const Vec3 a_m(0.2, 0.0, -0.1);
  in.master = {1.0, test::translation_state(x_m, v_m, a_m), -300'000'000, true};
  const NtsmNoSelfDelayOutput<3> out = law.step(in);
  ASSERT_EQ(out.status, StepStatus::kOk);
  const Vec3 e_p = x - x_m;
  const Vec3 e_v = xd - v_m;
  Vec3 s;
  Vec3 nominal;
  for (int k = 0; k < 3; ++k) {
    const double sign = e_v(k) < 0.0 ? -1.0 : 1.0;
    s(k) = e_p(k) + sign * std::pow(std::abs(e_v(k)), 1.4);
    nominal(k) = -sign * std::pow(std::abs(e_v(k)), 0.6) / 1.4;
  }
  const Mat3 m = omni.inertia(in.q);
  const Mat3 ji = j.inverse();
  const Mat3 mx = ji.transpose() * m * ji;
  const Mat3 cx = ji.transpose() * omni.coriolis(in.q, in.qd) * ji - mx * jd * ji;
  const Vec3 gx = ji.transpose() * omni.gravity(in.q);
  const Vec3 sat = s.lpNorm<1>() * s.cwiseSign();
  const Vec3 u = cx * xd + gx + mx * (nominal + a_m - 0.5 * sat) + in.f_e;
  const Vec3 expected = j.transpose() * u;
  EXPECT_LT((out.s - s).norm(), 1e-12);
  EXPECT_LT((out.tau - expected).norm(), 1e-10 * (1.0 + expected.norm()));
}

TEST(TeleopNtsmNoSelfDelay, ReachesAStaticMasterWithKnownDynamics) {
  // With the exact model and a static master the law is (3.37) on a double integrator: s = 0
  // in finite time and e_p -> 0. The discrete saturation layer leaves chatter of the order of
  // (kappa dt)^alpha ~ 1e-4 m at kappa = 8, 1 kHz (test_ntsm.cpp derives the same floor).
  NtsmNoSelfDelayConfig c;
  c.kappa.kappa0 = 8.0;
  c.switching.kind = SwitchingKind::kSaturation;
  c.switching.delta = 0.08;
  const PhantomOmni omni;
  NtsmNoSelfDelay<PhantomOmni> law(omni, c);
  using State = Vec<double, 6>;
  State z;
  z << 0.4, 0.5, -0.8, 0.0, 0.0, 0.0;
  const Vec3 target = omni.forward_kinematics(Vec3(0.3, 0.6, -0.9)).p;
  for (int n = 0; n < 5000; ++n) {
    SlaveInput<3> in;
    in.now = n * kControlPeriod;
    in.q = z.head<3>();
    in.qd = z.tail<3>();
    in.master = {1.0, test::translation_state(target, Vec3::Zero(), Vec3::Zero()),
                 in.now - 300'000'000, true};
    const auto out = law.step(in);
    ASSERT_NE(out.status, StepStatus::kRejectedNonFinite);
    const Vec3 tau = out.tau;
    z = math::rk4_step(
        [&](double /*t*/, const State& s) {
          State d;
          d << s.tail<3>(),
              model::forward_dynamics(omni, Vec3(s.head<3>()), Vec3(s.tail<3>()), tau);
          return d;
        },
        0.0, z, to_seconds(kControlPeriod));
  }
  const double floor = std::pow(8.0 * to_seconds(kControlPeriod), 1.4);
  EXPECT_LT((omni.forward_kinematics(Vec3(z.head<3>())).p - target).cwiseAbs().maxCoeff(), floor);
}

TEST(TeleopNtsmNoSelfDelay, WaitsAndRejects) {
  NtsmNoSelfDelay<PhantomOmni> law(PhantomOmni(), NtsmNoSelfDelayConfig{});
  SlaveInput<3> in;
  in.q = Vec3(0.3, 0.6, -1.0);
  NtsmNoSelfDelayOutput<3> out = law.step(in);
  EXPECT_TRUE(out.waiting);
  EXPECT_LT((out.tau - PhantomOmni().gravity(in.q)).norm(), 1e-15);
  in.qd(0) = std::numeric_limits<double>::quiet_NaN();
  out = law.step(in);
  EXPECT_EQ(out.status, StepStatus::kRejectedNonFinite);
  EXPECT_EQ(out.tau, Vec3::Zero());
  in.qd.setZero();
  in.master = {1.0, AgentState{}, 0, true};
  in.master.state.pose(0) = std::numeric_limits<double>::infinity();
  out = law.step(in);
  EXPECT_EQ(out.status, StepStatus::kRejectedNonFinite);
  EXPECT_EQ(out.tau, Vec3::Zero());
}

TEST(TeleopNtsmNoSelfDelay, TorqueIsClippedToTheDeviceLimits) {
  NtsmNoSelfDelayConfig c;
  c.kappa.kappa0 = 1e3;
  NtsmNoSelfDelay<PhantomOmni> law(PhantomOmni(), c);
  SlaveInput<3> in;
  in.q = Vec3(0.3, 0.6, -1.0);
  in.master = {1.0, test::translation_state(Vec3(0.0, 0.2, 0.1), Vec3::Zero(), Vec3::Zero()), 0,
               true};
  const auto out = law.step(in);
  EXPECT_EQ(out.status, StepStatus::kSaturated);
  EXPECT_TRUE(
      (out.tau.cwiseAbs().array() <= PhantomOmni::limits().torque_max.array() + 1e-15).all());
}

}  // namespace test_teleop_ntsm_no_self_delay_local
}  // namespace antsm::control::teleop
