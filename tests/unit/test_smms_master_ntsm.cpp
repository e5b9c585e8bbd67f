// Master full-pose adaptive NTSM (7.8)-(7.12): one step against the task-space law evaluated
// independently (Property 3.8 matrices, Eigen quaternions), the adaptive law, closed loops on a
// simulated Omni tracking a reachable full-pose reference, and rejection of non-finite input.
#include "firmware/control/smms/master_ntsm.hpp"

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

namespace antsm::control::smms {
namespace test_smms_master_ntsm_local {

using model::PhantomOmni;
using test::kControlPeriod;

MasterNtsmConfig thesis_gains() {
  MasterNtsmConfig c;     // alpha = 7/5, beta = 1
  c.kappa.kappa0 = 13.0;  // §7.3
  c.switching.kind = SwitchingKind::kSaturation;
  c.switching.delta = 0.08;
  return c;
}

Eigen::Quaterniond eigen_quat(const Vec7& x) {
  return {x(3), x(4), x(5), x(6)};
}

using test::signed_pow;

TEST(SmmsMasterNtsm, OneStepEqualsTheTaskSpaceLaw711) {
  const PhantomOmni omni;
  MasterNtsmConfig c;
  c.kappa.kappa0 = 0.4;
  c.theta0 = 0.03;
  c.beta = 0.7;
  c.switching.kind = SwitchingKind::kSaturation;
  c.switching.delta = 1.0;  // inside the layer: sat(s) = (||s||_1 / Delta) sgn(s)
  MasterNtsm<PhantomOmni> law(omni, c);
  MasterNtsm<PhantomOmni>::Input in;
  in.q = Vec3(0.2, 0.7, -1.1);
  in.qd = Vec3(0.3, -0.2, 0.1);
  in.h_h << 0.1, 0.07, 0.04, 0.002, -0.001, 0.003;
  const TaskMotion self = test::omni_motion(in.q, in.qd, Vec3::Zero());
  const Eigen::Quaterniond turn(Eigen::AngleAxisd(0.05, Vec3(0.2, 0.9, -0.3).normalized()));
  const Eigen::Quaterniond q_r = turn * eigen_quat(self.pose);
  in.reference.pose << self.position() + Vec3(0.004, -0.002, 0.003), q_r.w(), q_r.x(), q_r.y(),
      q_r.z();
  in.reference.twist = self.twist + (Vec6() << 0.01, -0.02, 0.005, 0.1, -0.05, 0.02).finished();
  in.reference.accel << 0.1, -0.2, 0.05, 0.3, 0.2, -0.1;
  const MasterNtsm<PhantomOmni>::Output out = law.step(in);
  ASSERT_EQ(out.status, StepStatus::kOk);

  // Independent: Property 3.8 with J+ = (J^T J)^-1 J^T of the 6x3 geometric Jacobian.
  const Mat<double, 6, 3> j = omni.geometric_jacobian(in.q);
  const Mat<double, 6, 3> jd = omni.geometric_jacobian_derivative(in.q, in.qd);
  const Mat<double, 3, 6> jp = (j.transpose() * j).inverse() * j.transpose();
  const Mat3 m = omni.inertia(in.q);
  const Mat<double, 6, 6> mx = jp.transpose() * m * jp;
  const Mat<double, 6, 6> cx = jp.transpose() * omni.coriolis(in.q, in.qd) * jp - mx * jd * jp;
  const Vec6 gx = jp.transpose() * omni.gravity(in.q);
  const Eigen::Quaterniond err = eigen_quat(self.pose) * q_r.conjugate();  // (7.8)
  Vec6 e;
  e << self.position() - in.reference.position(), err.w() * err.vec();  // (7.9)-(7.10)
  const Vec6 e_dot = self.twist - in.reference.twist;
  const double alpha = 1.4;
  Vec6 s;
  Vec6 ntsm;
  for (int k = 0; k < 6; ++k) {
    s(k) = e(k) + c.beta * signed_pow(e_dot(k), alpha);
    ntsm(k) = -signed_pow(e_dot(k), 2.0 - alpha) / (alpha * c.beta);
  }
  const double m_pinv = (j * m.inverse() * j.transpose()).cwiseAbs().colwise().sum().maxCoeff();
  Vec6 x_coord;
  x_coord << self.position(), self.pose(3) * self.pose.tail<3>();
  const double phi = 1.0 + x_coord.lpNorm<1>() + std::pow(self.twist.lpNorm<1>(), 2);
  const Vec6 sat = s.lpNorm<1>() * s.cwiseSign();
  const Vec6 braces = ntsm + in.reference.accel - (m_pinv * c.theta0 * phi + 0.4) * sat;
  const Vec3 expected = j.transpose() * (cx * self.twist + gx - in.h_h + mx * braces);
  EXPECT_LT((out.e - e).norm(), 1e-14);
  EXPECT_LT((out.s - s).norm(), 1e-12);
  EXPECT_NEAR(out.inertia_pinv_norm, m_pinv, 1e-9 * m_pinv);
  EXPECT_NEAR(out.regressor, phi, 1e-12);
  // Two routes through 3x3 inverses of a well-conditioned J^T J: 1e-10 relative.
  EXPECT_LT((out.tau - expected).norm(), 1e-10 * (1.0 + expected.norm()));
  EXPECT_GT((out.tau - j.transpose() * (cx * self.twist + gx)).norm(), 1e-4);
}

TEST(SmmsMasterNtsm, CreateValidatesTheGains) {
  EXPECT_TRUE(MasterNtsm<PhantomOmni>::create(PhantomOmni(), thesis_gains()).has_value());
  MasterNtsmConfig c = thesis_gains();
  c.beta = 0.0;
  EXPECT_FALSE(MasterNtsm<PhantomOmni>::create(PhantomOmni(), c).has_value());
  c = thesis_gains();
  c.kappa.kappa0 = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(MasterNtsm<PhantomOmni>::create(PhantomOmni(), c).has_value());
  c = thesis_gains();
  c.theta0 = 0.2;
  c.theta_max = 0.1;  // ceiling below the start
  EXPECT_FALSE(MasterNtsm<PhantomOmni>::create(PhantomOmni(), c).has_value());
  c = thesis_gains();
  c.switching.delta = 0.0;
  EXPECT_FALSE(MasterNtsm<PhantomOmni>::create(PhantomOmni(), c).has_value());
}

TEST(SmmsMasterNtsm, AdaptiveLaw712) {
  MasterNtsm<PhantomOmni> law(PhantomOmni(), thesis_gains());
  MasterNtsm<PhantomOmni>::Input in;
  in.q = Vec3(0.0, 0.7, -1.2);
  in.qd = Vec3(0.1, 0.1, -0.1);
  in.reference = test::omni_motion(Vec3(0.02, 0.68, -1.18), Vec3::Zero(), Vec3::Zero());
  law.step(in);
  EXPECT_DOUBLE_EQ(law.theta_hat(), 0.0);  // the first step sets the clock
  in.now = 2 * kControlPeriod;
  const MasterNtsm<PhantomOmni>::Output second = law.step(in);
  double weighted = 0.0;
  for (int k = 0; k < 6; ++k) {
    weighted += std::abs(second.s(k)) * std::pow(std::abs(second.e_dot(k)), 0.4);
  }
  const double expected = 0.002 * 1.4 * weighted * second.inertia_pinv_norm * second.regressor;
  EXPECT_GT(expected, 0.0);
  EXPECT_NEAR(law.theta_hat(), expected, 1e-12 * expected);
  EXPECT_EQ(second.theta_hat, 0.0);  // the value the torque used
}

TEST(SmmsMasterNtsm, NonFiniteInputCommandsZeroTorqueAndIsCounted) {
  MasterNtsm<PhantomOmni> law(PhantomOmni(), thesis_gains());
  MasterNtsm<PhantomOmni>::Input in;
  in.q = Vec3(0.0, 0.7, -1.2);
  in.h_h(4) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(law.step(in).status, StepStatus::kRejectedNonFinite);
  in.h_h.setZero();
  in.reference.pose(5) = std::numeric_limits<double>::infinity();
  const MasterNtsm<PhantomOmni>::Output out = law.step(in);
  EXPECT_EQ(out.status, StepStatus::kRejectedNonFinite);
  EXPECT_EQ(out.tau, Vec3::Zero());
  EXPECT_EQ(law.rejected(), 2U);
}

// Closed loop: the true Omni under the human wrench, the law with the nominal model, tracking
// the full-pose motion of a reachable joint trajectory from an offset start.
double late_pose_error(const model::ScaledArm<PhantomOmni>& nominal, const MasterNtsmConfig& c,
                       double& worst_torque_ratio) {
  MasterNtsm<model::ScaledArm<PhantomOmni>> law(nominal, c);
  const test::JointTrajectory traj;
  test::OmniPlant plant;
  plant.q = traj.q0 + Vec3(0.05, -0.04, 0.06);
  Vec6 h_h;
  h_h << 0.1, 0.07, 0.04, 0.0, 0.0, 0.0;  // §7.3 human wrench at t = 0
  const Vec3 limit = PhantomOmni::limits().torque_max;
  double late = 0.0;
  worst_torque_ratio = 0.0;
  for (int n = 0; n < 6000; ++n) {
    MasterNtsm<model::ScaledArm<PhantomOmni>>::Input in;
    in.now = n * kControlPeriod;
    in.q = plant.q;
    in.qd = plant.qd;
    in.h_h = h_h;
    in.reference = traj.at(to_seconds(in.now));
    const auto out = law.step(in);
    EXPECT_NE(out.status, StepStatus::kRejectedNonFinite);
    worst_torque_ratio =
        std::max(worst_torque_ratio, out.tau.cwiseQuotient(limit).cwiseAbs().maxCoeff());
    if (n >= 4000) {
      late = std::max(late, out.e.cwiseAbs().maxCoeff());
    }
    plant.advance(out.tau, h_h, to_seconds(kControlPeriod));
  }
  return late;
}

TEST(SmmsMasterNtsm, ExactModelConvergesToTheReference) {
  // With the exact model the closed loop is the nominal NTSM error dynamics projected on the
  // range of J; a reachable reference makes e = 0 an equilibrium. After 4 s the pose error is
  // inside 1e-4 (m / half-radian), well below the 0.05 rad / 60 mm initial error.
  MasterNtsmConfig c = thesis_gains();
  c.adapt = false;
  double torque_ratio = 0.0;
  const double late = late_pose_error(model::ScaledArm<PhantomOmni>(PhantomOmni(), {1.0, 1.0, 1.0}),
                                      c, torque_ratio);
  EXPECT_LT(late, 1e-4);
  EXPECT_LE(torque_ratio, 1.0);  // clipped to Table 3.4
}

TEST(SmmsMasterNtsm, TwentyPercentUncertaintyStaysInsideTheBoundaryLayer) {
  // §7.3: the controller knows 80 % of M, C, G. Inside the saturation layer the switching term
  // (kappa / Delta) ||s||_1 balances the unmodelled acceleration d (20 % of gravity and inertia
  // terms, below 4 m/s^2 here), so ||s||_1 <= Delta d / kappa = 0.08 * 4 / 13 = 0.025, and the
  // pose error follows s: 0.025 is asserted for |e| (it settles much lower).
  double torque_ratio = 0.0;
  const double late = late_pose_error(model::ScaledArm<PhantomOmni>(PhantomOmni(), {0.8, 0.8, 0.8}),
                                      thesis_gains(), torque_ratio);
  EXPECT_LT(late, 0.025);
  EXPECT_TRUE(std::isfinite(late));
}

}  // namespace test_smms_master_ntsm_local
}  // namespace antsm::control::smms
