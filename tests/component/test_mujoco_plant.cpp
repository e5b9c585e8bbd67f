// Our plant against MuJoCo 2.2 (issue 19 item 2): the MJCF models of sil/plant/mjcf/ have
// the joint-space dynamics of our Omni (Table 3.3) and 2-link arm (§3.3.3), and the two RK4
// integrators follow the same zero-torque release. The timing of both steps is in
// tests/bench/bench_mujoco.cpp.
#include "firmware/model/joint_dynamics.hpp"
#include "tests/support/mujoco_arm.hpp"

#include <gtest/gtest.h>

#include <iostream>
#include <random>

namespace antsm::test {
namespace {

template <typename A>
void expect_same_dynamics(const A& arm, std::uint64_t seed) {
  constexpr int n = A::kDof;
  MujocoArm<n> mj(mjcf_path(mjcf_file<A>()));
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> angle(-3.0, 3.0);
  std::uniform_real_distribution<double> rate(-4.0, 4.0);
  for (int trial = 0; trial < 200; ++trial) {
    typename A::JointVector q;
    typename A::JointVector qd;
    for (int k = 0; k < n; ++k) {
      q(k) = angle(rng);
      qd(k) = rate(rng);
    }
    mj.set_state(q, qd);
    const model::DynamicsTerms<n> ours = arm.dynamics(q, qd);
    const double m_scale = ours.inertia.cwiseAbs().maxCoeff();
    const typename A::JointVector bias = ours.coriolis_qd + ours.gravity;
    const double b_scale = 1.0 + bias.cwiseAbs().maxCoeff();
    EXPECT_LE((mj.inertia() - ours.inertia).cwiseAbs().maxCoeff(), 1e-12 * m_scale)
        << "M(q) at q = " << q.transpose() << "\nMuJoCo:\n"
        << mj.inertia() << "\nours:\n"
        << ours.inertia;
    EXPECT_LE((mj.bias() - bias).cwiseAbs().maxCoeff(), 1e-12 * b_scale)
        << "C(q, qd) qd + G(q) at q = " << q.transpose() << ", qd = " << qd.transpose()
        << "\nMuJoCo: " << mj.bias().transpose() << "\nours:   " << bias.transpose();
  }
}

TEST(MujocoPlant, OmniMjcfHasTheJointSpaceDynamicsOfTable33) {
  expect_same_dynamics(model::PhantomOmni{}, 33);
}

TEST(MujocoPlant, TwoLinkMjcfHasTheJointSpaceDynamicsOfSection333) {
  expect_same_dynamics(model::TwoLinkPlanar{}, 333);
}

TEST(MujocoPlant, ModelsStepWithRk4AtTheSilPhysicsStep) {
  const MujocoArm<3> omni(mjcf_path(mjcf_file<model::PhantomOmni>()));
  EXPECT_TRUE(omni.uses_rk4());
  EXPECT_DOUBLE_EQ(omni.timestep_s(), 1e-4);
  const MujocoArm<2> two(mjcf_path(mjcf_file<model::TwoLinkPlanar>()));
  EXPECT_TRUE(two.uses_rk4());
  EXPECT_DOUBLE_EQ(two.timestep_s(), 1e-4);
}

// The same RK4 on the same equations: after 2 s of a free fall under gravity the joint
// angles agree to kReleaseAngleTolerance (mujoco_arm.hpp; measured: 8e-15 rad on the Omni,
// 9e-16 rad on the 2-link arm), while the arm has travelled more than a radian. A 0.1 % change
// of one mass in the MJCF moves the Omni's trajectory by 4e-3 rad.
template <typename A>
void expect_release_agrees() {
  const ReleaseAgreement r = zero_torque_release<A>(release_pose<A>(), 2.0);
  std::cout << "  largest difference over 2 s: " << r.max_angle_difference_rad << " rad, "
            << r.max_rate_difference_radps << " rad/s; largest joint travel "
            << r.final_angle_travel_rad << " rad\n";
  EXPECT_LE(r.max_angle_difference_rad, kReleaseAngleTolerance);
  EXPECT_LE(r.max_rate_difference_radps, kReleaseRateTolerance);
  EXPECT_GT(r.final_angle_travel_rad, 1.0);
}

TEST(MujocoPlant, OmniZeroTorqueReleaseAgreesAfterTwoSeconds) {
  expect_release_agrees<model::PhantomOmni>();
}

TEST(MujocoPlant, TwoLinkZeroTorqueReleaseAgreesAfterTwoSeconds) {
  expect_release_agrees<model::TwoLinkPlanar>();
}

}  // namespace
}  // namespace antsm::test
