// The P-like baseline of [88]: the law by hand, safety behaviour, and a delayed bilateral
// loop of two Omnis that must synchronise.
#include "firmware/control/teleop/p_like.hpp"

#include "firmware/math/delay_line.hpp"
#include "firmware/math/rk4.hpp"
#include "firmware/model/joint_dynamics.hpp"
#include "firmware/model/phantom_omni.hpp"

#include "tests/support/law_fixtures.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace antsm::control::teleop {
namespace test_teleop_p_like_local {

using model::PhantomOmni;
using test::kControlPeriod;

PLikeGains<3> gains(double kp, double kd) {
  PLikeGains<3> g;
  g.kp = Vec3::Constant(kp);
  g.kd = Vec3::Constant(kd);
  return g;
}

TEST(TeleopPLike, LawByHand) {
  const PhantomOmni omni;
  PLikeGains<3> g;
  g.kp = Vec3(0.5, 0.8, 0.3);
  g.kd = Vec3(0.05, 0.04, 0.02);
  const PLike<PhantomOmni> law(omni, g);
  PLikeInput<3> in;
  in.q = Vec3(0.1, 0.7, -1.1);
  in.qd = Vec3(0.2, -0.1, 0.3);
  in.q_remote = Vec3(0.15, 0.68, -1.05);
  in.remote_valid = true;
  const PLikeOutput<3> out = law.step(in);
  ASSERT_EQ(out.status, StepStatus::kOk);
  const Vec3 g_q = omni.gravity(in.q);
  const Vec3 expected(-0.5 * (0.1 - 0.15) - 0.05 * 0.2 + g_q(0),
                      -0.8 * (0.7 - 0.68) + 0.04 * 0.1 + g_q(1),
                      -0.3 * (-1.1 + 1.05) - 0.02 * 0.3 + g_q(2));
  EXPECT_LT((out.tau - expected).norm(), 1e-15);
  EXPECT_LT((out.position_error - Vec3(-0.05, 0.02, -0.05)).norm(), 1e-15);
  g.gravity_compensation = false;
  const PLike<PhantomOmni> model_free(omni, g);
  EXPECT_LT((model_free.step(in).tau - (expected - g_q)).norm(), 1e-15);
}

TEST(TeleopPLike, DampsAndHoldsGravityUntilTheRemoteIsHeard) {
  const PLike<PhantomOmni> law(PhantomOmni(), gains(1.0, 0.05));
  PLikeInput<3> in;
  in.q = Vec3(0.1, 0.7, -1.1);
  in.qd = Vec3(0.2, 0.0, 0.0);
  in.q_remote = Vec3(5.0, 5.0, 5.0);  // ignored: not valid
  const PLikeOutput<3> out = law.step(in);
  EXPECT_TRUE(out.waiting);
  EXPECT_LT((out.tau - (PhantomOmni().gravity(in.q) - 0.05 * in.qd)).norm(), 1e-15);
}

TEST(TeleopPLike, RejectsNonFiniteAndClips) {
  const PLike<PhantomOmni> law(PhantomOmni(), gains(10.0, 0.0));
  PLikeInput<3> in;
  in.q = Vec3(0.0, 0.7, -1.1);
  in.q_remote = Vec3(1.0, -0.5, 0.5);
  in.remote_valid = true;
  PLikeOutput<3> out = law.step(in);
  EXPECT_EQ(out.status, StepStatus::kSaturated);
  EXPECT_DOUBLE_EQ(out.tau(0), 0.30);  // Table 3.4
  EXPECT_DOUBLE_EQ(out.tau(1), -0.29);
  EXPECT_DOUBLE_EQ(out.tau(2), 0.20);
  in.q_remote(1) = std::numeric_limits<double>::quiet_NaN();
  out = law.step(in);
  EXPECT_EQ(out.status, StepStatus::kRejectedNonFinite);
  EXPECT_EQ(out.tau, Vec3::Zero());
}

TEST(TeleopPLike, DelayedBilateralLoopSynchronises) {
  // [88]: with no human or environment force the velocities and the position error go to zero
  // under bounded delays when the damping is large against the coupling times the delay.
  // Two true Omnis, gravity known, T = 0.1 s each way, K_p = 0.4 N m/rad, K_d = 0.08 N m s/rad.
  // Linearised per joint, the difference e = q_m - q_s obeys M e'' + K_d e' + K_p (e(t) +
  // e(t - T)) = 0, i.e. about M e'' + (K_d - K_p T) e' + 2 K_p e = 0: decay rate
  // (K_d - K_p T) / (2 M) ~ 2 /s for the Omni's M ~ 0.01 kg m^2, so 10 s leave ~e^-20.
  const PhantomOmni omni;
  const PLike<PhantomOmni> master(omni, gains(0.4, 0.08));
  const PLike<PhantomOmni> slave(omni, gains(0.4, 0.08));
  using State = Vec<double, 6>;
  State zm;
  State zs;
  zm << -0.3, 0.3, -0.8, 0, 0, 0;  // q_m(0), q_s(0) of §6.3
  zs << 0.7, 0.6, -0.5, 0, 0, 0;
  const TimeNs delay = 100'000'000;
  math::DelayLine<Vec3, 256> to_slave;
  math::DelayLine<Vec3, 256> to_master;
  const auto advance = [&omni](State& z, const Vec3& tau) {
    z = math::rk4_step(
        [&](double /*t*/, const State& s) {
          State d;
          d << s.tail<3>(),
              model::forward_dynamics(omni, Vec3(s.head<3>()), Vec3(s.tail<3>()), tau);
          return d;
        },
        0.0, z, to_seconds(kControlPeriod));
  };
  const double initial = (zm.head<3>() - zs.head<3>()).norm();
  for (int n = 0; n < 10'000; ++n) {
    const TimeNs now = n * kControlPeriod;
    to_slave.push(now, zm.head<3>());
    to_master.push(now, zs.head<3>());
    PLikeInput<3> im;
    PLikeInput<3> is;
    im.now = is.now = now;
    im.q = zm.head<3>();
    im.qd = zm.tail<3>();
    is.q = zs.head<3>();
    is.qd = zs.tail<3>();
    im.remote_valid = to_master.hold(now - delay, im.q_remote) == math::DelayLookup::kOk;
    is.remote_valid = to_slave.hold(now - delay, is.q_remote) == math::DelayLookup::kOk;
    const Vec3 tm = master.step(im).tau;
    const Vec3 ts = slave.step(is).tau;
    advance(zm, tm);
    advance(zs, ts);
  }
  EXPECT_LT((zm.head<3>() - zs.head<3>()).norm(), 0.01 * initial);  // loose against e^-20
  EXPECT_LT(zm.tail<3>().norm() + zs.tail<3>().norm(), 1e-3);
}

}  // namespace test_teleop_p_like_local
}  // namespace antsm::control::teleop
