#include "firmware/model/task_space_dynamics.hpp"

#include "firmware/model/analytic_jacobian.hpp"
#include "firmware/model/joint_dynamics.hpp"
#include "firmware/model/phantom_omni.hpp"
#include "firmware/model/two_link_planar.hpp"
#include "tests/support/numeric.hpp"

#include <gtest/gtest.h>

namespace antsm::model {
namespace test_task_space_dynamics_local {

// Property 3.8 must reproduce the joint dynamics through tau = J^T u: with
// x_ddot = J_dot q_dot + J q_ddot, J^T (M_x x_ddot + C_x x_dot + g_x) = M q_ddot + C q_dot + G.
template <typename A, int K>
void expect_consistent(const A& arm, const typename A::JointVector& q,
                       const typename A::JointVector& qd, const typename A::JointVector& qdd,
                       const Mat<double, K, A::kDof>& j, const Mat<double, K, A::kDof>& jd) {
  const auto ts =
      task_space_dynamics<K, A::kDof>(arm.inertia(q), arm.coriolis(q, qd), arm.gravity(q), j, jd);
  ASSERT_FALSE(ts.singular);
  const Vec<double, K> xd = j * qd;
  const Vec<double, K> xdd = jd * qd + j * qdd;
  const Vec<double, K> u = ts.inertia * xdd + ts.coriolis * xd + ts.gravity;
  EXPECT_LT((j.transpose() * u - inverse_dynamics(arm, q, qd, qdd)).norm(), 1e-10);
  EXPECT_LT((ts.inertia - ts.inertia.transpose()).norm(), 1e-9 * ts.inertia.norm());
}

TEST(TaskSpaceDynamics, OmniTranslationalSquareJacobian) {
  const PhantomOmni omni;
  test::Sampler s(81);
  for (int k = 0; k < 50; ++k) {
    const auto l = omni.limits();
    const Vec3 q = s.uniform<3>(l.position_min, l.position_max);
    const Vec3 qd = s.uniform<3>(-1.0, 1.0);
    const Vec3 qdd = s.uniform<3>(-3.0, 3.0);
    const Mat3 j = omni.geometric_jacobian(q).topRows<3>();
    const Mat3 jd = omni.geometric_jacobian_derivative(q, qd).topRows<3>();
    expect_consistent<PhantomOmni, 3>(omni, q, qd, qdd, j, jd);
  }
}

TEST(TaskSpaceDynamics, TwoLinkTallTranslationalJacobian) {
  // J_p of the planar arm is 3 x 2 (zero z row): the pseudo-inverse path.
  const TwoLinkPlanar arm;
  test::Sampler s(82);
  for (int k = 0; k < 50; ++k) {
    const Vec<double, 2> q(s.uniform(-2.0, 2.0), s.uniform(0.3, 2.8));  // away from q2 = 0
    const Vec<double, 2> qd = s.uniform<2>(-1.0, 1.0);
    const Vec<double, 2> qdd = s.uniform<2>(-3.0, 3.0);
    const Mat<double, 3, 2> j = arm.geometric_jacobian(q).topRows<3>();
    const Mat<double, 3, 2> jd = arm.geometric_jacobian_derivative(q, qd).topRows<3>();
    expect_consistent<TwoLinkPlanar, 3>(arm, q, qd, qdd, j, jd);
  }
}

TEST(TaskSpaceDynamics, OmniFullQuaternionPose) {
  const PhantomOmni omni;
  const Vec3 q(0.2, 0.9, -1.3);
  const Vec3 qd(0.3, -0.4, 0.5);
  const Vec3 qdd(1.0, -2.0, 0.5);
  const Pose x = omni.forward_kinematics(q);
  const auto ja = analytic_jacobian<3>(omni.geometric_jacobian(q), x.xi);
  const Quatd xi_dot = ja.bottomRows<4>() * qd;
  const auto jad = analytic_jacobian_derivative<3>(
      omni.geometric_jacobian(q), omni.geometric_jacobian_derivative(q, qd), x.xi, xi_dot);
  expect_consistent<PhantomOmni, 7>(omni, q, qd, qdd, ja, jad);
}

TEST(TaskSpaceDynamics, SingularityIsReported) {
  // Omni elbow fully stretched (q3 = 0) is a singular configuration of J_p.
  const PhantomOmni omni;
  const Vec3 q(0.0, 0.5, 0.0);
  const Mat3 j = omni.geometric_jacobian(q).topRows<3>();
  const auto ts = task_space_dynamics<3, 3>(omni.inertia(q), omni.coriolis(q, Vec3::Zero()),
                                            omni.gravity(q), j, Mat3::Zero().eval());
  EXPECT_TRUE(ts.singular);
  // sigma_min comes from the Gram matrix J^T J, so it is accurate to sqrt(eps) ||J|| ~ 4e-9.
  EXPECT_LT(ts.sigma_min, 1e-7);
  EXPECT_TRUE(ts.inertia.allFinite());
  EXPECT_TRUE(ts.gravity.allFinite());
}

TEST(TaskSpaceDynamics, ForceMappingIsVirtualWork) {
  // f = J^-T tau: then tau = J^T f, and the power f . x_dot equals tau . q_dot.
  const PhantomOmni omni;
  const Vec3 q(0.1, 0.7, -1.0);
  const Mat3 j = omni.geometric_jacobian(q).topRows<3>();
  const auto ts = task_space_dynamics<3, 3>(omni.inertia(q), Mat3::Zero().eval(), omni.gravity(q),
                                            j, Mat3::Zero().eval());
  const Vec3 tau(0.01, -0.02, 0.03);
  const Vec3 f = task_space_force<3, 3>(ts.jacobian_pinv, tau);
  EXPECT_LT((j.transpose() * f - tau).norm(), 1e-12);
  const Vec3 qd(0.3, 0.2, -0.1);
  EXPECT_NEAR(f.dot(j * qd), tau.dot(qd), 1e-12);
}

}  // namespace test_task_space_dynamics_local
}  // namespace antsm::model
