#include "firmware/control/task_space_law.hpp"

#include "firmware/model/joint_dynamics.hpp"
#include "firmware/model/phantom_omni.hpp"
#include "firmware/model/task_space_dynamics.hpp"
#include "firmware/model/two_link_planar.hpp"
#include "tests/support/numeric.hpp"

#include <gtest/gtest.h>

namespace antsm::control {
namespace test_task_space_law_local {

// tau = M J+ (a - J_dot q_dot) + C q_dot + G must equal J^T (M_x a + C_x x_dot + g_x) with the
// task-space matrices of Property 3.8.
template <typename A, int K>
void expect_equal_to_property_38(const A& arm, std::uint32_t seed) {
  test::Sampler s(seed);
  for (int k = 0; k < 30; ++k) {
    // Inside the joint ranges and away from singular configurations.
    typename A::JointVector lo = A::JointVector::Constant(0.3);
    typename A::JointVector hi = A::JointVector::Constant(1.2);
    if constexpr (A::kDof == 3) {
      lo = Vec3(-0.5, 0.3, -2.0);
      hi = Vec3(0.5, 1.2, -0.6);
    }
    const auto q = s.template uniform<A::kDof>(lo, hi);
    const auto qd = s.template uniform<A::kDof>(-1.0, 1.0);
    const Vec<double, K> a = s.template uniform<K>(-2.0, 2.0);
    const auto tj = task_jacobian<A, K>(arm, q, qd);
    const auto d = arm.dynamics(q, qd);
    const auto cmd = torque_for_task_acceleration<A, K>(d, tj, qd, a);
    const auto ts = model::task_space_dynamics<K, A::kDof>(arm.inertia(q), arm.coriolis(q, qd),
                                                           arm.gravity(q), tj.j, tj.j_dot);
    ASSERT_FALSE(cmd.singular);
    // Only the component of a in the range of J is reachable; compare with its projection.
    const Vec<double, K> a_reach = tj.j * (ts.jacobian_pinv * (a - tj.j_dot * qd)) + tj.j_dot * qd;
    const auto u = ts.inertia * a_reach + ts.coriolis * (tj.j * qd) + ts.gravity;
    EXPECT_LT((cmd.tau - tj.j.transpose() * u).norm(), 1e-9 * (1.0 + cmd.tau.norm()));
  }
}

TEST(TaskSpaceLaw, OmniPositionEqualsProperty38) {
  expect_equal_to_property_38<model::PhantomOmni, 3>(model::PhantomOmni(), 111);
}
TEST(TaskSpaceLaw, OmniFullPoseEqualsProperty38) {
  expect_equal_to_property_38<model::PhantomOmni, 7>(model::PhantomOmni(), 112);
}
TEST(TaskSpaceLaw, TwoLinkFullPoseEqualsProperty38) {
  expect_equal_to_property_38<model::TwoLinkPlanar, 7>(model::TwoLinkPlanar(), 113);
}

TEST(TaskSpaceLaw, ReachableAccelerationIsRealised) {
  // Forward dynamics of the returned torque reproduces the commanded task acceleration.
  const model::PhantomOmni omni;
  const Vec3 q(0.2, 0.7, -1.2);
  const Vec3 qd(0.1, -0.3, 0.2);
  const Vec3 a(0.5, -0.2, 0.3);
  const auto tj = task_jacobian<model::PhantomOmni, 3>(omni, q, qd);
  const auto cmd =
      torque_for_task_acceleration<model::PhantomOmni, 3>(omni.dynamics(q, qd), tj, qd, a);
  const Vec3 qdd = model::forward_dynamics(omni, q, qd, cmd.tau);
  EXPECT_LT((tj.j * qdd + tj.j_dot * qd - a).norm(), 1e-10);
}

}  // namespace test_task_space_law_local
}  // namespace antsm::control
