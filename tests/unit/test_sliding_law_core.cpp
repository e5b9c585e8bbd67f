// The law core on its own, through a law that supplies only a constant task acceleration and a
// flag for "heard from the sender": rejection of non-finite inputs, the gravity hold while
// waiting, the torque of the task-space route, non-finite torques, clipping, the published
// acceleration estimate (5.8) and the Euler step of Theta_hat.
#include "firmware/control/sliding_law_core.hpp"

#include "firmware/control/task_space.hpp"
#include "firmware/math/ldlt.hpp"
#include "firmware/model/phantom_omni.hpp"

#include "tests/support/law_fixtures.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace antsm::control {
namespace test_sliding_law_core_local {

using model::PhantomOmni;
using test::kControlPeriod;

struct ProbeConfig : AdaptiveGains {
  bool adapt = true;
};

struct ProbeInput {
  TimeNs now = 0;
  Vec3 q = Vec3(0.1, 0.6, -0.9);  // away from the Omni's singular poses
  Vec3 qd = Vec3(0.2, -0.1, 0.3);
  Vec3 a = Vec3(0.5, -0.2, 0.1);  // the task acceleration the law asks for
  Vec3 e_dot = Vec3(0.01, -0.02, 0.03);
  bool heard = true;
};

struct ProbeOutput : AdaptiveStepOutput<3, AgentState> {
  Vec3 s = Vec3::Zero();
  bool waiting = false;
};

class ProbeLaw : public SlidingLawCore<ProbeLaw, TaskSpace<PhantomOmni, 3>, ProbeConfig, ProbeInput,
                                       ProbeOutput> {
 public:
  using ProbeLaw::SlidingLawCore::SlidingLawCore;

  ProbeOutput step(const ProbeInput& in) { return run(in); }

 private:
  static SingleSender feedback(const Step& st, ProbeOutput& /*out*/) {
    return {st.in.heard ? 1.0 : 0.0};
  }
  static Vec3 braces(const Step& st, SingleSender /*f*/, ProbeOutput& out) {
    out.s = st.in.e_dot;
    return st.in.a;
  }
  void adapt(SingleSender /*f*/, const ProbeOutput& out, double dt) {
    if (config().adapt) {
      integrate_estimate(1.0, out.s, out.s, out, dt);
    }
  }

  friend ProbeLaw::SlidingLawCore;
};

ProbeConfig probe_config() {
  ProbeConfig c;
  c.theta0 = 0.25;
  return c;
}

// M J^-1 (a - J_dot q_dot) + C q_dot + G, J the Omni's (square) position Jacobian.
Vec3 task_space_torque(const ProbeInput& in) {
  const PhantomOmni omni;
  const Mat3 j = omni.geometric_jacobian(in.q).topRows<3>();
  const Mat3 jd = omni.geometric_jacobian_derivative(in.q, in.qd).topRows<3>();
  return omni.inertia(in.q) * (j.inverse() * (in.a - jd * in.qd)) +
         omni.coriolis(in.q, in.qd) * in.qd + omni.gravity(in.q);
}

TEST(SlidingLawCore, EngagedTorqueIsTheTaskSpaceRoute) {
  ProbeLaw law(PhantomOmni(), probe_config());
  ProbeInput in;
  in.a = Vec3(0.02, -0.01, 0.01);  // small enough to stay inside the torque limits
  const ProbeOutput out = law.step(in);
  ASSERT_EQ(out.status, StepStatus::kOk);
  EXPECT_FALSE(out.waiting);
  EXPECT_FALSE(out.singular);
  const Vec3 expected = task_space_torque(in);
  EXPECT_LT((out.tau - expected).norm(), 1e-9 * (1.0 + expected.norm()));
  EXPECT_EQ(out.s, in.e_dot);
}

TEST(SlidingLawCore, NonFiniteValuesCommandZeroTorqueWithTheReason) {
  ProbeLaw law(PhantomOmni(), probe_config());
  ProbeInput bad_input;
  bad_input.qd(1) = std::numeric_limits<double>::quiet_NaN();
  const ProbeOutput rejected = law.step(bad_input);
  EXPECT_EQ(rejected.status, StepStatus::kRejectedNonFinite);
  EXPECT_EQ(rejected.tau, Vec3::Zero());
  EXPECT_EQ(rejected.theta_hat, 0.25);  // the estimate is still reported
  EXPECT_EQ(law.rejected(), 1U);
  bad_input.qd = Vec3::Zero();
  bad_input.q(0) = std::numeric_limits<double>::infinity();
  law.step(bad_input);
  EXPECT_EQ(law.rejected(), 2U);

  // A finite input whose law asks for a non-finite acceleration: zero torque, the same
  // status, but not counted as a rejected input.
  ProbeInput bad_law;
  bad_law.a(2) = std::numeric_limits<double>::infinity();
  const ProbeOutput zeroed = law.step(bad_law);
  EXPECT_EQ(zeroed.status, StepStatus::kRejectedNonFinite);
  EXPECT_EQ(zeroed.tau, Vec3::Zero());
  EXPECT_EQ(law.rejected(), 2U);
}

TEST(SlidingLawCore, WaitingHoldsGravityAndLeavesTheEstimate) {
  ProbeLaw law(PhantomOmni(), probe_config());
  ProbeInput in;
  in.heard = false;
  law.step(in);
  in.now += kControlPeriod;
  const ProbeOutput out = law.step(in);
  EXPECT_TRUE(out.waiting);
  EXPECT_EQ(out.status, StepStatus::kOk);
  EXPECT_LT((out.tau - PhantomOmni().gravity(in.q)).norm(), 1e-15);
  EXPECT_EQ(law.theta_hat(), 0.25);
  EXPECT_EQ(out.s, Vec3::Zero());  // the law's braces did not run
}

TEST(SlidingLawCore, LargeTorqueIsClippedToTheDeviceLimits) {
  ProbeLaw law(PhantomOmni(), probe_config());
  ProbeInput in;
  in.a = Vec3(500.0, -500.0, 500.0);
  const ProbeOutput out = law.step(in);
  const Vec3 limit = PhantomOmni().limits().torque_max;
  const Vec3 unclipped = task_space_torque(in);
  EXPECT_EQ(out.status, StepStatus::kSaturated);
  for (int k = 0; k < 3; ++k) {
    EXPECT_LE(std::abs(out.tau(k)), limit(k));
    if (std::abs(unclipped(k)) > limit(k)) {
      EXPECT_EQ(std::abs(out.tau(k)), limit(k));
    }
  }
}

TEST(SlidingLawCore, PublishedAccelerationIsTheModelEstimateOfTheCommand) {
  // (5.8): x_ddot_hat = J_a M^-1 (tau - C q_dot - G) + J_a_dot q_dot; with the exact model and
  // an unclipped command that is the commanded task acceleration.
  ProbeLaw law(PhantomOmni(), probe_config());
  ProbeInput in;
  in.a = Vec3(0.02, -0.01, 0.01);
  const ProbeOutput out = law.step(in);
  ASSERT_EQ(out.status, StepStatus::kOk);
  EXPECT_LT((out.published.acceleration() - in.a).norm(), 1e-9);
  const Vec3 p = PhantomOmni().forward_kinematics(in.q).p;
  EXPECT_LT((out.published.position() - p).norm(), 1e-15);
  EXPECT_EQ(out.published.theta_hat, out.theta_hat);
  EXPECT_EQ(out.published.regressor, out.regressor);
  EXPECT_EQ(out.published.inertia_pinv_norm, out.inertia_pinv_norm);
  EXPECT_GT(out.inertia_pinv_norm, 0.0);
  EXPECT_GE(out.regressor, 1.0);  // Phi = 1 + ||x||_1 + ||x_dot||_1^2
}

TEST(SlidingLawCore, EstimateStepsByEulerOverThePeriodUpToItsCeiling) {
  ProbeConfig c = probe_config();
  c.alpha = *math::NtsmExponent::from_ratio(7, 5);
  c.beta = 2.0;
  ProbeLaw law(PhantomOmni(), c);
  ProbeInput in;
  in.e_dot = Vec3(0.1, -0.2, 0.3);
  const ProbeOutput first = law.step(in);
  EXPECT_EQ(law.theta_hat(), 0.25);  // no period before the first step
  // alpha beta ||s^T diag(e_dot^(alpha-1))||_1 M_bar^M+ Phi with s = e_dot here.
  double weighted = 0.0;
  for (int k = 0; k < 3; ++k) {
    weighted += std::pow(std::abs(in.e_dot(k)), 1.4);
  }
  in.now += 2 * kControlPeriod;
  const ProbeOutput second = law.step(in);
  const double rate = 1.4 * 2.0 * weighted * second.inertia_pinv_norm * second.regressor;
  EXPECT_NEAR(law.theta_hat(), 0.25 + rate * 2e-3, 1e-12 * (1.0 + rate));
  EXPECT_EQ(second.theta_hat, 0.25);  // the output reports the estimate this step used
  const double after = law.theta_hat();
  law.step(in);  // the same time again: no period
  EXPECT_EQ(law.theta_hat(), after);
  EXPECT_GT(first.inertia_pinv_norm, 0.0);

  c.theta_max = 0.26;
  ProbeLaw capped(PhantomOmni(), c);
  for (int k = 0; k < 50; ++k) {
    in.now += kControlPeriod;
    capped.step(in);
  }
  EXPECT_EQ(capped.theta_hat(), 0.26);

  c.adapt = false;
  ProbeLaw frozen(PhantomOmni(), c);
  for (int k = 0; k < 5; ++k) {
    in.now += kControlPeriod;
    frozen.step(in);
  }
  EXPECT_EQ(frozen.theta_hat(), 0.25);
}

}  // namespace test_sliding_law_core_local
}  // namespace antsm::control
