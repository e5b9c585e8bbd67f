// Master adaptive NTSM (6.10)-(6.12), Theorem 6.1: one step against the task-space law of
// Property 3.8 evaluated independently, the adaptive law, and closed loops on a simulated Omni
// driven by a human force through the impedance reference (6.9).
#include "firmware/control/teleop/master_adaptive_ntsm.hpp"

#include "firmware/control/teleop/impedance_reference.hpp"
#include "firmware/math/rk4.hpp"
#include "firmware/model/friction.hpp"
#include "firmware/model/joint_dynamics.hpp"
#include "firmware/model/model_uncertainty.hpp"
#include "firmware/model/phantom_omni.hpp"

#include "tests/support/law_fixtures.hpp"
#include "tests/support/omni_plant.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace antsm::control::teleop {
namespace test_teleop_master_adaptive_ntsm_local {

using model::PhantomOmni;
using Nominal = model::ScaledArm<PhantomOmni>;
using test::kControlPeriod;

using test::OmniPlant;

MasterAdaptiveNtsmConfig master_thesis_gains() {
  MasterAdaptiveNtsmConfig c;  // alpha = 7/5, beta = 1
  c.kappa.kappa0 = 8.0;
  c.switching.kind = SwitchingKind::kSaturation;  // §6.3: saturation instead of sgn
  c.switching.delta = 0.08;
  return c;
}

TEST(TeleopMasterAntsm, OneStepEqualsTheTaskSpaceLaw612) {
  // u_m = C_x x_dot + g_x - f_h + M_x {-e_v^(2-a)/(a b) + x_r_ddot - (M^M+ Theta Phi + kappa)
  // sat(s)}, tau = J^T u with M_x, C_x, g_x by Property 3.8 and M^M+ = ||J M^-1 J^T||_1.
  const PhantomOmni omni;
  MasterAdaptiveNtsmConfig c;
  c.kappa.kappa0 = 0.3;
  c.theta0 = 0.02;
  c.beta = 0.8;
  c.switching.kind = SwitchingKind::kSaturation;
  c.switching.delta = 1.0;  // inside the layer: sat(s) = (||s||_1 / Delta) sgn(s), (4.22)
  MasterAdaptiveNtsm<PhantomOmni> law(omni, c);
  MasterInput<3> in;
  in.q = Vec3(0.1, 0.8, -1.3);
  in.qd = Vec3(0.2, -0.1, 0.3);
  in.f_h = Vec3(0.1, 0.07, -0.02);
  const Mat3 j = omni.geometric_jacobian(in.q).topRows<3>();
  const Mat3 jd = omni.geometric_jacobian_derivative(in.q, in.qd).topRows<3>();
  const Vec3 x = omni.forward_kinematics(in.q).p;
  const Vec3 xd = j * in.qd;
  in.reference.x = x + Vec3(-0.003, 0.002, 0.001);
  in.reference.x_dot = xd + Vec3(0.01, -0.02, 0.005);
  in.reference.x_ddot = Vec3(0.1, -0.2, 0.05);
  const MasterOutput<3> out = law.step(in);
  ASSERT_EQ(out.status, StepStatus::kOk);

  const Mat3 m = omni.inertia(in.q);
  const Mat3 ji = j.inverse();
  const Mat3 mx = ji.transpose() * m * ji;
  const Mat3 cx = ji.transpose() * omni.coriolis(in.q, in.qd) * ji - mx * jd * ji;
  const Vec3 gx = ji.transpose() * omni.gravity(in.q);
  const double m_pinv = (j * m.inverse() * j.transpose()).cwiseAbs().colwise().sum().maxCoeff();
  const Vec3 e_p = x - in.reference.x;
  const Vec3 e_v = xd - in.reference.x_dot;
  const double alpha = 1.4;
  Vec3 s;
  Vec3 nominal;
  for (int k = 0; k < 3; ++k) {
    const double sign = e_v(k) < 0.0 ? -1.0 : 1.0;
    s(k) = e_p(k) + c.beta * sign * std::pow(std::abs(e_v(k)), alpha);
    nominal(k) = -sign * std::pow(std::abs(e_v(k)), 2.0 - alpha) / (alpha * c.beta);
  }
  const double phi = 1.0 + x.lpNorm<1>() + xd.lpNorm<1>() * xd.lpNorm<1>();
  const Vec3 sat = s.lpNorm<1>() / 1.0 * s.cwiseSign();
  const Vec3 braces = nominal + in.reference.x_ddot - (m_pinv * c.theta0 * phi + 0.3) * sat;
  const Vec3 u = cx * xd + gx - in.f_h + mx * braces;
  const Vec3 expected = j.transpose() * u;
  EXPECT_LT((out.s - s).norm(), 1e-12);
  EXPECT_NEAR(out.inertia_pinv_norm, m_pinv, 1e-9 * m_pinv);
  EXPECT_NEAR(out.regressor, phi, 1e-12);
  // Two routes to the same torque through 3x3 inverses of a well-conditioned J: 1e-10 relative.
  EXPECT_LT((out.tau - expected).norm(), 1e-10 * (1.0 + expected.norm()));
  EXPECT_GT((expected - j.transpose() * (cx * xd + gx + mx * in.reference.x_ddot)).norm(), 1e-4);
}

TEST(TeleopMasterAntsm, AdaptiveLawOfTheorem61) {
  // Theta_hat(t + dt) - Theta_hat(t) = dt alpha beta sum |s_k| |e_v,k|^(alpha-1) M^M+ Phi.
  MasterAdaptiveNtsmConfig c = master_thesis_gains();
  MasterAdaptiveNtsm<PhantomOmni> law(PhantomOmni(), c);
  MasterInput<3> in;
  in.q = Vec3(0.0, 0.7, -1.2);
  in.qd = Vec3(0.1, 0.1, -0.1);
  in.reference.x = PhantomOmni().forward_kinematics(in.q).p + Vec3(0.01, 0.0, -0.01);
  const MasterOutput<3> first = law.step(in);
  EXPECT_DOUBLE_EQ(law.theta_hat(), 0.0);  // the first step sets the clock
  in.now = 2 * kControlPeriod;
  const MasterOutput<3> second = law.step(in);
  double weighted = 0.0;
  for (int k = 0; k < 3; ++k) {
    weighted += std::abs(second.s(k)) * std::pow(std::abs(second.e_v(k)), 0.4);
  }
  const double expected = 0.002 * 1.4 * weighted * second.inertia_pinv_norm * second.regressor;
  EXPECT_GT(expected, 0.0);
  EXPECT_NEAR(law.theta_hat(), expected, 1e-12 * expected);
  EXPECT_EQ(first.theta_hat, 0.0);
  EXPECT_EQ(second.published.theta_hat, 0.0);  // the value the torque used
}

TEST(TeleopMasterAntsm, FrozenEstimateAndCeiling) {
  MasterAdaptiveNtsmConfig c = master_thesis_gains();
  c.theta_max = 1e-4;
  MasterAdaptiveNtsm<PhantomOmni> capped(PhantomOmni(), c);
  c.adapt = false;
  c.theta0 = 0.5;
  MasterAdaptiveNtsm<PhantomOmni> frozen(PhantomOmni(), c);
  MasterInput<3> in;
  in.q = Vec3(0.0, 0.7, -1.2);
  in.qd = Vec3(0.3, 0.1, -0.1);
  in.reference.x = Vec3(0.1, 0.1, 0.0);  // far: fast adaptation
  double last = 0.0;
  for (int k = 0; k < 500; ++k) {
    in.now = k * kControlPeriod;
    capped.step(in);
    frozen.step(in);
    EXPECT_GE(capped.theta_hat(), last);  // Theta_hat_dot >= 0
    last = capped.theta_hat();
  }
  EXPECT_DOUBLE_EQ(capped.theta_hat(), 1e-4);
  EXPECT_DOUBLE_EQ(frozen.theta_hat(), 0.5);
}

TEST(TeleopMasterAntsm, NonFiniteInputCommandsZeroTorque) {
  MasterAdaptiveNtsm<PhantomOmni> law(PhantomOmni(), master_thesis_gains());
  MasterInput<3> in;
  in.q = Vec3(0.0, 0.7, -1.2);
  in.f_h(1) = std::numeric_limits<double>::quiet_NaN();
  MasterOutput<3> out = law.step(in);
  EXPECT_EQ(out.status, StepStatus::kRejectedNonFinite);
  EXPECT_EQ(out.tau, Vec3::Zero());
  in.f_h.setZero();
  in.reference.x_ddot(0) = std::numeric_limits<double>::infinity();
  out = law.step(in);
  EXPECT_EQ(out.status, StepStatus::kRejectedNonFinite);
  EXPECT_EQ(out.tau, Vec3::Zero());
}

TEST(TeleopMasterAntsm, TracksTheImpedanceReferenceUnderHalfModelUncertainty) {
  // Theorem 6.1 in closed loop: the §6.3 human force acts on a true Omni with friction; the
  // controller knows half its dynamics and the measured f_h. The reference comes from (6.9)
  // (g_r read as a spring, see impedance_reference.hpp) with the force sped up to 1 rad/s.
  // Start: q = (0, 0.6, -1.5), not the §6.3 q_m(0) = (-0.3, 0.3, -0.8): that one sits at
  // r = 0.243 m of the 0.265 m reach, and the 40 mm deflection K_r^-1 f_h leaves the workspace.
  // Error band: inside the saturation layer the switching term is (kappa/Delta) ||s||_1
  // sgn(s), halved by the halved model, and balances the unmodelled acceleration d (half the
  // gravity and Coriolis terms plus friction, below 3 m/s^2 here): ||s||_1 <= 2 Delta d /
  // kappa = 3.8 mm for Delta = 5 mm, kappa = 8, and |e_p| follows s.
  MasterAdaptiveNtsmConfig c = master_thesis_gains();
  c.switching.delta = 0.005;
  MasterAdaptiveNtsm<Nominal> law(test::half_omni_model(), c);
  OmniPlant plant;
  plant.friction = true;
  plant.q = Vec3(0.0, 0.6, -1.5);
  ImpedanceConfig<3> ic;
  ic.inertia = Vec3(2.0, 2.0, 1.4).asDiagonal();
  ic.damping = Vec3(1.5, 2.0, 1.5).asDiagonal();
  ic.stiffness = Vec3(2.5, 2.0, 1.6).asDiagonal();
  auto ref = ImpedanceReference<3>::create(ic, plant.position());
  ASSERT_TRUE(ref.has_value());
  const Vec3 limit = PhantomOmni::limits().torque_max;
  double late_error = 0.0;
  double travel = 0.0;
  for (int n = 0; n < 8000; ++n) {
    const TimeNs now = n * kControlPeriod;
    const double t = to_seconds(now);
    const Vec3 f_h(0.03 * std::sin(t) + 0.1, 0.07, 0.04 * std::sin(t));
    MasterInput<3> in;
    in.now = now;
    in.q = plant.q;
    in.qd = plant.qd;
    in.f_h = f_h;
    in.reference = ref->step(now, f_h, Vec3::Zero()).reference;
    const MasterOutput<3> out = law.step(in);
    ASSERT_NE(out.status, StepStatus::kRejectedNonFinite);
    ASSERT_TRUE((out.tau.cwiseAbs().array() <= limit.array() + 1e-15).all());
    if (t > 3.0) {
      late_error = std::max(late_error, out.e_p.cwiseAbs().maxCoeff());
    }
    travel = std::max(travel, (in.reference.x - ref->anchor()).norm());
    plant.advance_force(out.tau, f_h, to_seconds(kControlPeriod));
  }
  EXPECT_GT(travel, 0.05);  // the reference really moved: 50 mm and more
  EXPECT_LT(late_error, 3.8e-3);
  EXPECT_GT(law.theta_hat(), 0.0);
}

TEST(TeleopMasterAntsm, ExactModelStaysOnTheReference) {
  // With the exact model, no friction and the reference starting at the master, the closed
  // loop of (6.12) is x_m_ddot = x_r_ddot whenever e = 0: the error stays at zero up to the
  // zero-order hold of the torque over a period while x_r_ddot changes (dt^2 times the jerk).
  MasterAdaptiveNtsmConfig c = master_thesis_gains();
  c.adapt = false;
  MasterAdaptiveNtsm<PhantomOmni> law(PhantomOmni(), c);
  OmniPlant plant;
  plant.q = Vec3(0.0, 0.6, -1.5);
  ImpedanceConfig<3> ic;
  ic.stiffness = Mat3::Identity();
  auto ref = ImpedanceReference<3>::create(ic, plant.position());
  ASSERT_TRUE(ref.has_value());
  double worst = 0.0;
  for (int n = 0; n < 2000; ++n) {
    const TimeNs now = n * kControlPeriod;
    const Vec3 f_h(0.02, -0.01, 0.01);
    MasterInput<3> in;
    in.now = now;
    in.q = plant.q;
    in.qd = plant.qd;
    in.f_h = f_h;
    in.reference = ref->step(now, f_h, Vec3::Zero()).reference;
    const MasterOutput<3> out = law.step(in);
    worst = std::max(worst, out.e_p.cwiseAbs().maxCoeff());
    plant.advance_force(out.tau, f_h, to_seconds(kControlPeriod));
  }
  EXPECT_LT(worst, 1e-5);
}

// Holds the master on a fixed reference for 3 s on the true Omni and returns the acceleration
// it publishes at the end.
Vec3 published_at_rest(MasterAdaptiveNtsm<Nominal>& law, const Vec3& q0) {
  OmniPlant plant;
  plant.q = q0;
  MasterInput<3> in;
  in.reference.x = plant.position();
  MasterOutput<3> out;
  for (int n = 0; n < 3000; ++n) {
    in.now = n * kControlPeriod;
    in.q = plant.q;
    in.qd = plant.qd;
    out = law.step(in);
    plant.advance_force(out.tau, Vec3::Zero(), to_seconds(kControlPeriod));
  }
  EXPECT_LT((plant.position() - in.reference.x).norm(), 5e-3);  // held near the reference
  return out.published.acceleration();
}

TEST(TeleopMasterAntsm, PublishesTheDifferentiatedAccelerationWhenAsked) {
  // §6.2.3 acquires x_m_ddot "by time derivative". Held at rest with half-known dynamics, the
  // law supplies the true gravity G through its switching term, and the model estimate (5.8)
  // reads M_bar_x^-1 (G - G_bar) mapped to task space: metres per second squared of bias for
  // an arm that does not move. The filtered derivative of the velocity stays near zero; on a
  // velocity ramp it follows the first-order filter of its time constant exactly.
  const Vec3 q0(0.2, 0.5, -0.9);
  MasterAdaptiveNtsmConfig model_based = master_thesis_gains();
  model_based.switching.delta = 0.005;
  MasterAdaptiveNtsmConfig derived = model_based;
  derived.acceleration_filter_s = 0.02;
  MasterAdaptiveNtsm<Nominal> a(test::half_omni_model(), model_based);
  MasterAdaptiveNtsm<Nominal> b(test::half_omni_model(), derived);
  const double model_bias = published_at_rest(a, q0).norm();
  const double derivative = published_at_rest(b, q0).norm();
  EXPECT_GT(model_bias, 1.0);               // 3.6 m/s^2 measured
  EXPECT_LT(derivative, 0.1 * model_bias);  // 0.05 m/s^2: the boundary layer's chatter
  const PhantomOmni omni;
  MasterInput<3> in;
  in.q = q0;
  in.reference.x = omni.forward_kinematics(q0).p;
  // Joint 1 turning at a rate that grows linearly: the derivative of the published task
  // velocity, filtered with tau = 0.02 s, against the same recurrence evaluated here.
  MasterAdaptiveNtsm<Nominal> c(test::half_omni_model(), derived);
  Vec3 filtered = Vec3::Zero();
  Vec3 last_velocity = Vec3::Zero();
  const double dt = to_seconds(kControlPeriod);
  for (int n = 0; n < 200; ++n) {
    in.now = n * kControlPeriod;
    in.qd = Vec3(0.5 * to_seconds(in.now), 0.0, 0.0);
    const MasterOutput<3> out = c.step(in);
    const Vec3 v = out.published.velocity();
    if (n > 0) {
      filtered += dt / (0.02 + dt) * ((v - last_velocity) / dt - filtered);
    }
    last_velocity = v;
    ASSERT_LT((out.published.acceleration() - filtered).norm(), 1e-12) << "step " << n;
  }
  EXPECT_GT(filtered.norm(), 0.01);  // the ramp is seen
}

}  // namespace test_teleop_master_adaptive_ntsm_local
}  // namespace antsm::control::teleop
