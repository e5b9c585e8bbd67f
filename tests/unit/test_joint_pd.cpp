#include "firmware/control/joint_pd.hpp"

#include "firmware/model/phantom_omni.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace antsm::control {
namespace test_joint_pd_local {

using model::PhantomOmni;

JointPd<PhantomOmni>::Gains gains() {
  JointPd<PhantomOmni>::Gains g;
  g.kp = Vec3(1.0, 1.0, 1.0);
  g.kd = Vec3(0.05, 0.05, 0.05);
  return g;
}

TEST(JointPd, LawWithGravityCompensation) {
  const PhantomOmni omni;
  const JointPd<PhantomOmni> pd(omni, gains());
  const Vec3 q(0.0, 0.5, -1.0);
  const Vec3 q_ref(0.05, 0.52, -1.01);
  Vec3 tau;
  EXPECT_EQ(pd.step(q, Vec3::Zero(), q_ref, Vec3::Zero(), tau), StepStatus::kOk);
  EXPECT_LT((tau - ((q_ref - q) + omni.gravity(q))).norm(), 1e-15);
}

TEST(JointPd, ClipsToTable34) {
  const JointPd<PhantomOmni> pd(PhantomOmni(), gains());
  Vec3 tau;
  EXPECT_EQ(pd.step(Vec3(0.0, 0.5, -1.0), Vec3::Zero(), Vec3(1.0, -1.0, 1.0), Vec3::Zero(), tau),
            StepStatus::kSaturated);
  EXPECT_DOUBLE_EQ(tau(0), 0.30);
  EXPECT_DOUBLE_EQ(tau(1), -0.29);
  EXPECT_DOUBLE_EQ(tau(2), 0.20);
}

TEST(JointPd, NonFiniteInputCommandsZeroTorque) {
  const JointPd<PhantomOmni> pd(PhantomOmni(), gains());
  Vec3 tau(1.0, 1.0, 1.0);
  const Vec3 bad(0.0, std::numeric_limits<double>::quiet_NaN(), 0.0);
  EXPECT_EQ(pd.step(bad, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), tau),
            StepStatus::kRejectedNonFinite);
  EXPECT_EQ(tau, Vec3::Zero());
  EXPECT_EQ(pd.step(Vec3::Zero(), Vec3::Zero(), Vec3::Zero(),
                    Vec3(std::numeric_limits<double>::infinity(), 0.0, 0.0), tau),
            StepStatus::kRejectedNonFinite);
}

}  // namespace test_joint_pd_local
}  // namespace antsm::control
