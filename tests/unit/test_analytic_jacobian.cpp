#include "firmware/model/analytic_jacobian.hpp"

#include "firmware/model/phantom_omni.hpp"
#include "firmware/model/two_link_planar.hpp"
#include "tests/support/numeric.hpp"

#include <gtest/gtest.h>

namespace antsm::model {
namespace test_analytic_jacobian_local {

// Quaternion of the FK, sign-aligned with a reference (Lemma 3.2) for differencing.
template <typename A>
Quatd aligned_xi(const A& arm, const typename A::JointVector& q, const Quatd& ref) {
  const Quatd xi = arm.forward_kinematics(q).xi;
  return xi.dot(ref) < 0.0 ? Quatd(-xi) : xi;
}

template <typename A>
void expect_analytic_jacobian_is_pose_rate(const A& arm, std::uint32_t seed) {
  test::Sampler s(seed);
  const double h = 1e-6;
  for (int k = 0; k < 50; ++k) {
    using JV = typename A::JointVector;
    const JV q = s.template uniform<A::kDof>(-2.5, 2.5);
    const JV qd = s.template uniform<A::kDof>(-2.0, 2.0);
    const Pose x0 = arm.forward_kinematics(q);
    const auto ja = analytic_jacobian<A::kDof>(arm.geometric_jacobian(q), x0.xi);
    // x_dot = J_a q_dot for the stacked pose [p; xi].
    const Vec3 p_rate =
        (arm.forward_kinematics(JV(q + h * qd)).p - arm.forward_kinematics(JV(q - h * qd)).p) /
        (2.0 * h);
    const Quatd xi_rate =
        (aligned_xi(arm, JV(q + h * qd), x0.xi) - aligned_xi(arm, JV(q - h * qd), x0.xi)) /
        (2.0 * h);
    Vec7 numeric;
    numeric << p_rate, xi_rate;
    EXPECT_LT((ja * qd - numeric).norm(), 1e-8);
    // E J_o^a = J_o (3.10) with E = 2 H(xi).
    EXPECT_LT((2.0 * math::h_matrix<double>(x0.xi) * ja.template bottomRows<4>() -
               arm.geometric_jacobian(q).template bottomRows<3>())
                  .norm(),
              1e-12);
    // Its time derivative against differencing J_a along the motion.
    const Quatd xi_dot = ja.template bottomRows<4>() * qd;
    const auto ja_dot = analytic_jacobian_derivative<A::kDof>(
        arm.geometric_jacobian(q), arm.geometric_jacobian_derivative(q, qd), x0.xi, xi_dot);
    const auto jp = analytic_jacobian<A::kDof>(arm.geometric_jacobian(JV(q + h * qd)),
                                               aligned_xi(arm, JV(q + h * qd), x0.xi));
    const auto jm = analytic_jacobian<A::kDof>(arm.geometric_jacobian(JV(q - h * qd)),
                                               aligned_xi(arm, JV(q - h * qd), x0.xi));
    EXPECT_LT((ja_dot - (jp - jm) / (2.0 * h)).norm(), 1e-7);
  }
}

TEST(AnalyticJacobian, OmniPoseRate) {
  expect_analytic_jacobian_is_pose_rate(PhantomOmni(), 61);
}
TEST(AnalyticJacobian, TwoLinkPoseRate) {
  expect_analytic_jacobian_is_pose_rate(TwoLinkPlanar(), 62);
}

}  // namespace test_analytic_jacobian_local
}  // namespace antsm::model
