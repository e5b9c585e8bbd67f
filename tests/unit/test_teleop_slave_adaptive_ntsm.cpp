// Slave adaptive NTSM with mixed-type feedback (6.13)-(6.19), Theorem 6.2: one step against
// an independent evaluation (history, bounds and task-space law by Property 3.8), and closed
// loops on a simulated Omni under half model uncertainty, friction and contact.
#include "firmware/control/teleop/slave_adaptive_ntsm.hpp"

#include "firmware/control/teleop/ntsm_no_self_delay.hpp"
#include "firmware/math/rk4.hpp"
#include "firmware/model/friction.hpp"
#include "firmware/model/joint_dynamics.hpp"
#include "firmware/model/model_uncertainty.hpp"
#include "firmware/model/phantom_omni.hpp"

#include "tests/support/law_fixtures.hpp"
#include "tests/support/omni_plant.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <vector>

namespace antsm::control::teleop {
namespace test_teleop_slave_adaptive_ntsm_local {

using model::PhantomOmni;
using Nominal = model::ScaledArm<PhantomOmni>;
using test::kControlPeriod;
constexpr TimeNs kNominalDelay = 300'000'000;  // T_bar = 0.3 s (§6.3)

using test::OmniPlant;

SlaveAdaptiveNtsmConfig slave_thesis_gains() {
  SlaveAdaptiveNtsmConfig c;  // alpha = 7/5, beta = 1
  c.kappa.kappa0 = 8.0;
  c.switching.kind = SwitchingKind::kSaturation;
  c.switching.delta = 0.08;
  c.nominal_delay = kNominalDelay;
  return c;
}

// One step after a prescribed own motion q(t) = q0 + A sin(w t), checked term by term.
void expect_one_step_equals_618(double delay_rate_bound) {
  const PhantomOmni omni;
  SlaveAdaptiveNtsmConfig c;
  c.kappa.kappa0 = 0.4;
  c.beta = 1.2;
  c.theta0 = 0.01;
  c.nominal_delay = kNominalDelay;
  c.delay_rate_bound = delay_rate_bound;
  c.switching.kind = SwitchingKind::kSaturation;
  c.switching.delta = 1.0;  // inside the layer
  SlaveAdaptiveNtsm<PhantomOmni> law(omni, c);
  const Vec3 q0(0.2, 0.7, -1.1);
  const Vec3 amp(0.05, -0.04, 0.06);
  const Vec3 w(1.0, 2.0, 1.5);
  const auto q_at = [&](double t) {
    return Vec3(q0 +
                amp.cwiseProduct(Vec3(std::sin(w(0) * t), std::sin(w(1) * t), std::sin(w(2) * t))));
  };
  const auto qd_at = [&](double t) {
    return Vec3(amp.cwiseProduct(w).cwiseProduct(
        Vec3(std::cos(w(0) * t), std::cos(w(1) * t), std::cos(w(2) * t))));
  };
  const Vec3 x_m = omni.forward_kinematics(q0).p + Vec3(0.004, -0.002, 0.003);
  const Vec3 v_m(0.02, 0.01, -0.03);
  const Vec3 a_m(0.1, -0.3, 0.2);
  SlaveInput<3> in;
  in.f_e = Vec3(0.025, 0.040, 0.030);
  SlaveOutput<3> out;
  const int steps = 400;
  for (int n = 0; n <= steps; ++n) {
    in.now = n * kControlPeriod;
    in.q = q_at(to_seconds(in.now));
    in.qd = qd_at(to_seconds(in.now));
    in.master = {0.5, test::translation_state(x_m, v_m, a_m), in.now - 301'000'000,
                 true};  // weight ignored
    out = law.step(in);
  }
  ASSERT_EQ(out.status, StepStatus::kOk);
  ASSERT_FALSE(out.history_short);
  const double t = to_seconds(in.now);
  const double t_d = t - 0.3;  // on a sample: the history needs no interpolation
  const Mat3 j = omni.geometric_jacobian(in.q).topRows<3>();
  const Mat3 jd = omni.geometric_jacobian_derivative(in.q, in.qd).topRows<3>();
  const Vec3 x = omni.forward_kinematics(in.q).p;
  const Vec3 xd = j * in.qd;
  const Vec3 x_del = omni.forward_kinematics(q_at(t_d)).p;
  const Vec3 xd_del = omni.geometric_jacobian(q_at(t_d)).topRows<3>() * qd_at(t_d);
  const Vec3 e_p = x_del - x_m;                                                        // (6.13)
  const Vec3 e_v = xd - v_m;                                                           // (6.13)
  const double b_sd = (xd - xd_del).lpNorm<1>() + delay_rate_bound * v_m.lpNorm<1>();  // (6.15)
  const double b_a = delay_rate_bound * a_m.lpNorm<1>();                               // (6.16)
  EXPECT_NEAR(out.bounds.self_delay, b_sd, 1e-12);
  EXPECT_NEAR(out.bounds.acceleration, b_a, 1e-12);
  const double alpha = 1.4;
  const double ab = alpha * c.beta;
  Vec3 s;
  Vec3 nominal;
  Vec3 inv_power;
  for (int k = 0; k < 3; ++k) {
    const double sign = e_v(k) < 0.0 ? -1.0 : 1.0;
    const double mag = std::abs(e_v(k));
    s(k) = e_p(k) + c.beta * sign * std::pow(mag, alpha);  // (6.17)
    nominal(k) = -sign * std::pow(mag, 2.0 - alpha) / ab;
    inv_power(k) = std::pow(mag, 1.0 - alpha);
  }
  const Mat3 m = omni.inertia(in.q);
  const Mat3 ji = j.inverse();
  const Mat3 mx = ji.transpose() * m * ji;
  const Mat3 cx = ji.transpose() * omni.coriolis(in.q, in.qd) * ji - mx * jd * ji;
  const Vec3 gx = ji.transpose() * omni.gravity(in.q);
  const double m_pinv = (j * m.inverse() * j.transpose()).cwiseAbs().colwise().sum().maxCoeff();
  const double phi = 1.0 + x.lpNorm<1>() + xd.lpNorm<1>() * xd.lpNorm<1>();
  const Vec3 sat = s.lpNorm<1>() * s.cwiseSign();  // Delta = 1
  const Vec3 braces = nominal + a_m - (b_sd / ab) * inv_power.cwiseProduct(sat) -
                      (b_a + m_pinv * out.theta_hat * phi + 0.4) * sat;
  const Vec3 u = cx * xd + gx + mx * braces + in.f_e;  // (6.18)
  const Vec3 expected = j.transpose() * u;
  EXPECT_LT((out.s - s).norm(), 1e-12);
  EXPECT_LT((out.tau - expected).norm(), 1e-10 * (1.0 + expected.norm()));
  EXPECT_GT(out.theta_hat, c.theta0);  // (6.19) has been running
}

TEST(TeleopSlaveAntsm, OneStepEqualsTheLaw618WithCorrectedBounds) {
  expect_one_step_equals_618(1.0);
}

TEST(TeleopSlaveAntsm, OneStepEqualsTheLaw618WithThePrintedBounds) {
  expect_one_step_equals_618(2.0);  // D = 2: (6.15)-(6.16) as printed
}

TEST(TeleopSlaveAntsm, WaitsWithGravityHoldUntilTheMasterIsHeard) {
  SlaveAdaptiveNtsm<PhantomOmni> law(PhantomOmni(), slave_thesis_gains());
  SlaveInput<3> in;
  in.q = Vec3(0.3, 0.6, -1.0);
  in.f_e = Vec3(0.1, 0.0, 0.0);
  const SlaveOutput<3> out = law.step(in);
  EXPECT_TRUE(out.waiting);
  EXPECT_LT((out.tau - PhantomOmni().gravity(in.q)).norm(), 1e-15);
  EXPECT_EQ(law.theta_hat(), 0.0);
}

TEST(TeleopSlaveAntsm, NonFiniteInputCommandsZeroTorque) {
  SlaveAdaptiveNtsm<PhantomOmni> law(PhantomOmni(), slave_thesis_gains());
  SlaveInput<3> in;
  in.q = Vec3(0.3, 0.6, -1.0);
  in.master = {1.0, test::translation_state(Vec3(0.1, 0.1, 0.0), Vec3::Zero(), Vec3::Zero()), 0,
               true};
  in.master.state.pose_accel(2) = std::numeric_limits<double>::quiet_NaN();
  SlaveOutput<3> out = law.step(in);
  EXPECT_EQ(out.status, StepStatus::kRejectedNonFinite);
  EXPECT_EQ(out.tau, Vec3::Zero());
  in.master.state.pose_accel(2) = 0.0;
  in.f_e(0) = std::numeric_limits<double>::infinity();
  out = law.step(in);
  EXPECT_EQ(out.status, StepStatus::kRejectedNonFinite);
  EXPECT_EQ(out.tau, Vec3::Zero());
}

TEST(TeleopSlaveAntsm, TorqueIsClippedToTheDeviceLimits) {
  SlaveAdaptiveNtsmConfig c = slave_thesis_gains();
  c.kappa.kappa0 = 1e3;
  SlaveAdaptiveNtsm<PhantomOmni> law(PhantomOmni(), c);
  SlaveInput<3> in;
  in.q = Vec3(0.3, 0.6, -1.0);
  in.master = {1.0, test::translation_state(Vec3(0.0, 0.2, 0.1), Vec3::Zero(), Vec3::Zero()), 0,
               true};
  const SlaveOutput<3> out = law.step(in);
  EXPECT_EQ(out.status, StepStatus::kSaturated);
  EXPECT_TRUE(
      (out.tau.cwiseAbs().array() <= PhantomOmni::limits().torque_max.array() + 1e-15).all());
}

// A master trajectory sent over the channel with T1(t) = T_bar + 0.002 sin(pi t) s (the ±2 ms
// of §6.3, smooth so packets stay in order); the slave pushes into the static environment
// force of §6.3, which it measures.
struct Trajectory {
  Vec3 centre;
  Vec3 amplitude;
  double omega;
  Vec3 x(double t) const { return centre + amplitude * std::sin(omega * t); }
  Vec3 v(double t) const { return amplitude * omega * std::cos(omega * t); }
  Vec3 a(double t) const { return -amplitude * omega * omega * std::sin(omega * t); }
};

struct LoopResult {
  double late_error = 0.0;  // max |x_s(t) - x_m(t)|_inf over the last `window` seconds
  bool torque_within_limits = true;
};

template <typename Law>
LoopResult run_slave(Law& law, const Trajectory& master, const Vec3& q0, double seconds,
                     double nominal_delay_s, bool friction, double window = 4.0) {
  OmniPlant plant;
  plant.q = q0;
  plant.friction = friction;
  const Vec3 f_e(0.025, 0.040, 0.030);
  const Vec3 limit = PhantomOmni::limits().torque_max;
  LoopResult r;
  const auto steps = static_cast<int>(seconds / to_seconds(kControlPeriod));
  for (int n = 0; n < steps; ++n) {
    const TimeNs now = n * kControlPeriod;
    const double t = to_seconds(now);
    const double sent = t - (nominal_delay_s + 0.002 * std::sin(std::numbers::pi * t));
    SlaveInput<3> in;
    in.now = now;
    in.q = plant.q;
    in.qd = plant.qd;
    in.f_e = f_e;
    if (sent >= 0.0) {
      in.master = {1.0, test::translation_state(master.x(sent), master.v(sent), master.a(sent)),
                   static_cast<TimeNs>(sent * 1e9), true};
    }
    const auto out = law.step(in);
    EXPECT_NE(out.status, StepStatus::kRejectedNonFinite);
    r.torque_within_limits =
        r.torque_within_limits && (out.tau.cwiseAbs().array() <= limit.array() + 1e-15).all();
    if (t > seconds - window) {
      r.late_error = std::max(r.late_error, (plant.position() - master.x(t)).cwiseAbs().maxCoeff());
    }
    plant.advance_force(out.tau, -f_e, to_seconds(kControlPeriod));
  }
  return r;
}

// Amplitude of the limit cycle of z'(u) = -sgn(z(u - 1)) |z(u - 1)|^(1/alpha), by Euler.
double normalised_limit_cycle(double alpha) {
  const double h = 1e-3;
  const int lag = 1000;
  std::vector<double> z(static_cast<std::size_t>(lag) + 1, 0.5);
  for (int n = 0; n < 150'000; ++n) {
    const double zd = z[z.size() - 1 - static_cast<std::size_t>(lag)];
    z.push_back(z.back() - h * std::copysign(std::pow(std::abs(zd), 1.0 / alpha), zd));
  }
  return *std::max_element(z.end() - 20'000, z.end());
}

TEST(TeleopSlaveAntsm, StaticMasterLeavesTheSelfDelayLimitCycle) {
  // Proposition 6.2 claims e_p -> 0 for a static master. On s_s = 0 with e_p = x_s(t - T_bar)
  // - x_m the slave obeys y' = -sgn(y(t - T_bar)) (|y(t - T_bar)| / beta)^(1/alpha), y = x_s -
  // x_m: a delay equation with infinite gain at 0, which settles on a limit cycle. Scaling y =
  // A z(t / T_bar) gives A = c T_bar^(alpha/(alpha-1)) beta^(-1/(alpha-1)), c the amplitude
  // of the normalised cycle (0.26 for alpha = 7/5): 3.9 mm at T_bar = 0.3 s, beta = 1, the
  // size of the thesis's Case-1 error band. Exact model, no friction: the slave must show
  // that cycle within 10 % (discrete switching and the ±2 ms delay jitter).
  const double c = normalised_limit_cycle(1.4);
  const double predicted = c * std::pow(0.3, 3.5);
  SlaveAdaptiveNtsmConfig g = slave_thesis_gains();
  g.switching.delta = 0.005;
  SlaveAdaptiveNtsm<PhantomOmni> law(PhantomOmni(), g);
  const Trajectory still{PhantomOmni().forward_kinematics(Vec3(0.55, 0.45, -0.65)).p, Vec3::Zero(),
                         0.0};
  const LoopResult r = run_slave(law, still, Vec3(0.7, 0.6, -0.5), 10.0, 0.3, false);
  EXPECT_NEAR(c, 0.26, 0.01);
  EXPECT_TRUE(r.torque_within_limits);
  EXPECT_NEAR(r.late_error, predicted, 0.1 * predicted);
}

TEST(TeleopSlaveAntsm, ReachesAStaticMasterUnderUncertaintyFrictionAndContact) {
  // The same regulation with the experiments' T_bar = 0.05 s (§6.4), where the self-delay
  // cycle is 0.26 * 0.05^3.5 = 7 um: the slave starts 20-30 mm away (q_s(0) of §6.3), knows
  // half its dynamics, fights friction and the contact force it compensates. The error band
  // is the boundary layer's, 2 Delta d / kappa = 3.8 mm (d < 3 m/s^2, as for the master).
  SlaveAdaptiveNtsmConfig g = slave_thesis_gains();
  g.switching.delta = 0.005;
  g.nominal_delay = 50'000'000;
  SlaveAdaptiveNtsm<Nominal> law(test::half_omni_model(), g);
  const Trajectory still{PhantomOmni().forward_kinematics(Vec3(0.55, 0.45, -0.65)).p, Vec3::Zero(),
                         0.0};
  const LoopResult r = run_slave(law, still, Vec3(0.7, 0.6, -0.5), 8.0, 0.05, true);
  EXPECT_TRUE(r.torque_within_limits);
  EXPECT_LT(r.late_error, 3.8e-3);
  EXPECT_GT(law.theta_hat(), 0.0);
}

TEST(TeleopSlaveAntsm, MixedFeedbackRemovesThePhaseShiftOfTheBaseline) {
  // Theorem 6.3 / Proposition 6.1: with the self-delayed position the slave tracks x_m(t),
  // while feedback without self-delay tracks x_m(t - T1) and lags by T_bar |x_m_dot| (0.3 s *
  // 31 mm/s = 9.4 mm here). Same plant (half-known, friction, contact), same gains; the mixed
  // law keeps only its self-delay cycle (3.9 mm) and the boundary layer's share.
  const Vec3 q0(0.3, 0.6, -1.5);  // folded: the 20 mm circle stays well inside the reach
  const Trajectory moving{PhantomOmni().forward_kinematics(q0).p, Vec3(0.02, 0.0, 0.02),
                          std::numbers::pi / 2.0};
  SlaveAdaptiveNtsmConfig g = slave_thesis_gains();
  g.switching.delta = 0.005;
  SlaveAdaptiveNtsm<Nominal> mixed(test::half_omni_model(), g);
  NtsmNoSelfDelayConfig bc;
  bc.kappa.kappa0 = 8.0;
  bc.switching = g.switching;
  NtsmNoSelfDelay<Nominal> baseline(test::half_omni_model(), bc);
  const LoopResult a = run_slave(mixed, moving, q0, 10.0, 0.3, true);
  const LoopResult b = run_slave(baseline, moving, q0, 10.0, 0.3, true);
  EXPECT_TRUE(a.torque_within_limits);
  EXPECT_TRUE(b.torque_within_limits);
  const double lag = 0.3 * 0.02 * std::numbers::pi / 2.0;
  EXPECT_GT(b.late_error, 0.9 * lag);  // the baseline shows the phase shift
  EXPECT_LT(a.late_error, 0.6 * b.late_error);
}

TEST(TeleopSlaveAntsm, FeedbackWithoutSelfDelayUsesTheCurrentPosition) {
  // Fig. 6.2 Cases I-II: e_p = x_s(t) - x_m(t - T1) instead of x_s(t - T_bar) - x_m(t - T1).
  // The slave moves along joint 1 for more than T_bar; the two feedback types then differ by
  // x_s(t) - x_s(t - T_bar), which the test computes from the forward kinematics.
  const PhantomOmni omni;
  SlaveAdaptiveNtsmConfig mixed_cfg = slave_thesis_gains();
  SlaveAdaptiveNtsmConfig plain_cfg = slave_thesis_gains();
  plain_cfg.feedback = FeedbackType::kNoSelfDelay;
  SlaveAdaptiveNtsm<PhantomOmni> mixed(omni, mixed_cfg);
  SlaveAdaptiveNtsm<PhantomOmni> plain(omni, plain_cfg);
  const Vec3 x_m = omni.forward_kinematics(Vec3(0.55, 0.45, -0.65)).p;
  const auto q_at = [](double t) { return Vec3(0.3 + 0.2 * t, 0.6, -1.0); };
  SlaveOutput<3> om;
  SlaveOutput<3> op;
  const int steps = 500;  // 0.5 s > T_bar = 0.3 s
  for (int n = 0; n <= steps; ++n) {
    SlaveInput<3> in;
    in.now = n * kControlPeriod;
    in.q = q_at(to_seconds(in.now));
    in.qd = Vec3(0.2, 0.0, 0.0);
    in.master = {1.0, test::translation_state(x_m, Vec3::Zero(), Vec3::Zero()), in.now, true};
    om = mixed.step(in);
    op = plain.step(in);
  }
  const double t = to_seconds(steps * kControlPeriod);
  const Vec3 now_p = omni.forward_kinematics(q_at(t)).p;
  const Vec3 past_p = omni.forward_kinematics(q_at(t - 0.3)).p;
  EXPECT_LT((op.e_p - (now_p - x_m)).norm(), 1e-12);
  EXPECT_LT((om.e_p - (past_p - x_m)).norm(), 1e-9);  // the history's interpolation
  EXPECT_GT((om.e_p - op.e_p).norm(), 0.01);
}

}  // namespace test_teleop_slave_adaptive_ntsm_local
}  // namespace antsm::control::teleop
