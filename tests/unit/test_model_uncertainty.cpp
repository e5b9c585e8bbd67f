#include "firmware/model/model_uncertainty.hpp"

#include "firmware/model/phantom_omni.hpp"

#include <gtest/gtest.h>

namespace antsm::model {
namespace test_model_uncertainty_local {

TEST(ModelUncertainty, HalfOfTheTrueValues) {
  // §5.4.1: Delta M = 1/2 M (true). Nominal = true - Delta = true / 2, so true = 2 nominal.
  const auto s = true_scale_from_fractions(0.5, 0.5, 0.5);
  ASSERT_TRUE(s.has_value());
  EXPECT_DOUBLE_EQ(s->inertia, 2.0);
  const PhantomOmni nominal;
  const ScaledArm<PhantomOmni> truth(nominal, *s);
  const Vec3 q(0.1, 0.8, -1.0);
  const Vec3 qd(0.2, -0.3, 0.4);
  const Mat3 delta_m = truth.inertia(q) - nominal.inertia(q);
  EXPECT_LT((delta_m - 0.5 * truth.inertia(q)).norm(), 1e-15);
  EXPECT_LT((truth.coriolis(q, qd) - 2.0 * nominal.coriolis(q, qd)).norm(), 1e-15);
  EXPECT_LT((truth.gravity(q) - 2.0 * nominal.gravity(q)).norm(), 1e-15);
  // Kinematics unchanged.
  EXPECT_EQ(truth.forward_kinematics(q).p, nominal.forward_kinematics(q).p);
}

TEST(ModelUncertainty, TwentyPercent) {
  const auto s = true_scale_from_fractions(0.2, 0.2, 0.2);
  ASSERT_TRUE(s.has_value());
  EXPECT_DOUBLE_EQ(s->gravity, 1.25);
}

TEST(ModelUncertainty, RejectsFractionsOutsideZeroToOne) {
  EXPECT_FALSE(true_scale_from_fractions(1.0, 0.0, 0.0).has_value());
  EXPECT_FALSE(true_scale_from_fractions(0.0, -0.1, 0.0).has_value());
  EXPECT_FALSE(true_scale_from_fractions(0.0, 0.0, std::nan("")).has_value());
}

TEST(ModelUncertainty, Regressor329) {
  EXPECT_DOUBLE_EQ(uncertainty_regressor<3>(Vec3(0.1, -0.2, 0.3), Vec3(0.5, -0.5, 0.0)),
                   1.0 + 0.6 + 1.0);
}

}  // namespace test_model_uncertainty_local
}  // namespace antsm::model
