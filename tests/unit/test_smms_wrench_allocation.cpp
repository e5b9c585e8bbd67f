// Optimal wrench allocation of Lemma 7.1, (7.24)-(7.26): the equal split of (7.24), the direct
// solution of the equality-constrained quadratic program (its KKT system solved here by LU), the
// resultant of the allocated wrenches, the torque compensation coefficients, and the internal
// (null-space) part of an allocation.
#include "firmware/control/smms/wrench_allocation.hpp"

#include "firmware/math/skew.hpp"
#include "tests/support/numeric.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>

#include <cmath>
#include <limits>

namespace antsm::control::smms {
namespace test_smms_wrench_allocation_local {

using Stacked2 = Vec<double, 12>;

Vec6 wrench(double fx, double fy, double fz, double tx, double ty, double tz) {
  Vec6 h;
  h << fx, fy, fz, tx, ty, tz;
  return h;
}

AllocationConfig<2> coefficients(double zeta0, double lambda0) {
  AllocationConfig<2> c;
  c.zeta = {zeta0, 1.0 - zeta0};
  c.lambda = {lambda0, 1.0 - lambda0};
  return c;
}

// min h^T W h s.t. G h = h_O: the KKT system [2W G^T; G 0] [h; mu] = [0; h_O], solved by LU.
template <int N>
Vec<double, 6 * N> kkt_solution(const PerArm<double, N>& zeta, const PerArm<Vec3, N>& r,
                                const Vec6& h_o) {
  constexpr int kN = 6 * N;
  Mat<double, kN + 6, kN + 6> kkt = Mat<double, kN + 6, kN + 6>::Zero();
  for (int i = 0; i < N; ++i) {
    kkt.template block<6, 6>(6 * i, 6 * i) =
        (2.0 / zeta[static_cast<std::size_t>(i)]) * Mat<double, 6, 6>::Identity();
  }
  const Mat<double, 6, kN> g = grasp_matrix<N>(r);
  kkt.template topRightCorner<kN, 6>() = g.transpose();
  kkt.template bottomLeftCorner<6, kN>() = g;
  Vec<double, kN + 6> rhs = Vec<double, kN + 6>::Zero();
  rhs.template tail<6>() = h_o;
  return kkt.fullPivLu().solve(rhs).template head<kN>();
}

TEST(SmmsWrenchAllocation, EqualSplitOf724WhenDeltaIsZero) {
  // Case 1 of §7.3: zeta = lambda = 0.5 and symmetric grasps r_1 = -r_0 (Delta = 0). The
  // allocation is the minimum-norm solution G^T (G G^T)^-1 h_O of (7.24) (computed here by LU),
  // and a pure weight splits 2.207/2.207 N (the thesis's "2.2 N each").
  auto alloc = WrenchAllocation<2>::create(coefficients(0.5, 0.5));
  ASSERT_TRUE(alloc.has_value());
  const PerArm<Vec3, 2> r{Vec3(0.01, 0.0, 0.0), Vec3(-0.01, 0.0, 0.0)};
  const Vec6 weight = wrench(0, 0, 0.45 * 9.81, 0, 0, 0);
  AllocationOutput<2> out = alloc->allocate(r, weight);
  ASSERT_EQ(out.status, StepStatus::kOk);
  EXPECT_LT(out.displacement.norm(), 1e-15);
  for (const Vec6& h : out.wrench) {
    EXPECT_NEAR(h(2), 0.5 * 0.45 * 9.81, 1e-12);
    EXPECT_LT((h - 0.5 * weight).norm(), 1e-12);  // no torque, no lateral force
  }
  const Vec6 general = wrench(0.3, -0.2, 4.4, 0.02, -0.05, 0.01);
  out = alloc->allocate(r, general);
  const Mat<double, 6, 12> g = grasp_matrix<2>(r);
  const Mat<double, 6, 6> ggt = g * g.transpose();
  const Stacked2 min_norm = g.transpose() * ggt.fullPivLu().solve(general);
  EXPECT_LT((WrenchAllocation<2>::stack(out.wrench) - min_norm).norm(), 1e-12);
}

TEST(SmmsWrenchAllocation, EqualsTheDirectSolutionOfTheQuadraticProgram) {
  // (7.25) for random grasps and coefficients, lambda = zeta, 2 and 3 arms: the closed form
  // agrees with the KKT solution to round-off of a well-conditioned 18x18 / 24x24 LU (1e-10).
  test::Sampler rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const double z = rng.uniform(0.05, 0.95);
    const PerArm<Vec3, 2> r{rng.uniform<3>(-0.3, 0.3), rng.uniform<3>(-0.3, 0.3)};
    const Vec6 h_o = rng.uniform<6>(-5.0, 5.0);
    auto alloc = WrenchAllocation<2>::create(coefficients(z, z));
    ASSERT_TRUE(alloc.has_value());
    const AllocationOutput<2> out = alloc->allocate(r, h_o);
    const Stacked2 expected = kkt_solution<2>({z, 1.0 - z}, r, h_o);
    EXPECT_LT((WrenchAllocation<2>::stack(out.wrench) - expected).norm(), 1e-10) << trial;
    EXPECT_GT(out.displacement.norm(), 0.0);
  }
  AllocationConfig<3> c3;
  c3.zeta = {0.2, 0.5, 0.3};
  c3.lambda = c3.zeta;
  auto alloc3 = WrenchAllocation<3>::create(c3);
  ASSERT_TRUE(alloc3.has_value());
  const PerArm<Vec3, 3> r3{Vec3(0.1, 0.05, 0.0), Vec3(-0.08, 0.1, 0.02), Vec3(0.0, -0.12, -0.03)};
  const Vec6 h3 = wrench(1.0, -0.5, 6.0, 0.2, 0.1, -0.3);
  const AllocationOutput<3> out3 = alloc3->allocate(r3, h3);
  EXPECT_LT((WrenchAllocation<3>::stack(out3.wrench) - kkt_solution<3>(c3.zeta, r3, h3)).norm(),
            1e-10);
}

TEST(SmmsWrenchAllocation, ResultantReproducesTheObjectWrenchForAnyCoefficients) {
  // G h = h_O for every zeta and lambda (lambda != zeta: feasible, not optimal); checked with
  // the independent G of grasp_matrix() and reported in `resultant`. Round-off: 1e-12.
  test::Sampler rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    const PerArm<Vec3, 2> r{rng.uniform<3>(-0.3, 0.3), rng.uniform<3>(-0.3, 0.3)};
    const Vec6 h_o = rng.uniform<6>(-5.0, 5.0);
    auto alloc =
        WrenchAllocation<2>::create(coefficients(rng.uniform(0.05, 0.95), rng.uniform(0.0, 1.0)));
    ASSERT_TRUE(alloc.has_value());
    const AllocationOutput<2> out = alloc->allocate(r, h_o);
    const Vec6 resultant = grasp_matrix<2>(r) * WrenchAllocation<2>::stack(out.wrench);
    EXPECT_LT((resultant - h_o).norm(), 1e-12) << trial;
    EXPECT_LT((out.resultant - h_o).norm(), 1e-12) << trial;
  }
}

TEST(SmmsWrenchAllocation, Case2LoadsTheFollowerAndCompensatesTheAdditionalTorque) {
  // Case 2 of §7.3: zeta = lambda = (0.3, 0.7), grasps at +-10 mm along x. The forces split
  // 0.3/0.7 up to O(|r|^2) = 1e-4 relative; the unequal split about O makes tau_Delta =
  // Delta x f_O with Delta = 0.3 r_0 + 0.7 r_1 = (-4 mm, 0, 0), which the allocated couples
  // cancel: the grippers' torques about O sum to zero (no object torque demanded).
  auto alloc = WrenchAllocation<2>::create(coefficients(0.3, 0.3));
  ASSERT_TRUE(alloc.has_value());
  const PerArm<Vec3, 2> r{Vec3(0.01, 0.0, 0.0), Vec3(-0.01, 0.0, 0.0)};
  const double f = 0.45 * 9.81;
  const AllocationOutput<2> out = alloc->allocate(r, wrench(0, 0, f, 0, 0, 0));
  EXPECT_NEAR(out.wrench[0](2), 0.3 * f, 1e-4 * f);
  EXPECT_NEAR(out.wrench[1](2), 0.7 * f, 1e-4 * f);
  EXPECT_LT((out.displacement - Vec3(-0.004, 0.0, 0.0)).norm(), 1e-15);
  EXPECT_NEAR(out.additional_torque(1), 0.004 * f, 1e-12);  // Delta x f_O about y
  Vec3 couples = Vec3::Zero();
  Vec3 moments = Vec3::Zero();
  for (int i = 0; i < 2; ++i) {
    const Vec6& h = out.wrench[static_cast<std::size_t>(i)];
    couples += h.tail<3>();
    moments += r[static_cast<std::size_t>(i)].cross(Vec3(h.head<3>()));
  }
  EXPECT_GT(couples.norm(), 1e-3);  // torques are allocated (Fig. 7.13 (d))
  EXPECT_LT((couples + moments).norm(), 1e-12);
}

TEST(SmmsWrenchAllocation, PrintedPseudoInverseIsNoRightInverse) {
  // The printed G^+ blocks [zeta_i I, zeta_i S(r_i) K; 0, zeta_i K] (Delta = 0): G G^+ != I,
  // while the corrected sign (-S(r_i) = S^T(r_i)) gives G G^+ = I; both built here by hand.
  const PerArm<Vec3, 2> r{Vec3(0.05, 0.02, 0.0), Vec3(-0.05, -0.02, 0.0)};
  const Mat3 s0 = math::skew<double>(r[0]);
  const Mat3 s1 = math::skew<double>(r[1]);
  const Mat3 k = (Mat3::Identity() + 0.5 * (s0.transpose() * s0 + s1.transpose() * s1)).inverse();
  Mat<double, 12, 6> printed = Mat<double, 12, 6>::Zero();
  Mat<double, 12, 6> corrected = Mat<double, 12, 6>::Zero();
  for (int i = 0; i < 2; ++i) {
    const Mat3 s = i == 0 ? s0 : s1;
    for (auto* m : {&printed, &corrected}) {
      m->block<3, 3>(6 * i, 0) = 0.5 * Mat3::Identity();
      m->block<3, 3>(6 * i + 3, 3) = 0.5 * k;
    }
    printed.block<3, 3>(6 * i, 3) = 0.5 * s * k;
    corrected.block<3, 3>(6 * i, 3) = -0.5 * s * k;
  }
  const Mat<double, 6, 12> g = grasp_matrix<2>(r);
  EXPECT_GT((g * printed - Mat<double, 6, 6>::Identity()).norm(), 1e-3);
  EXPECT_LT((g * corrected - Mat<double, 6, 6>::Identity()).norm(), 1e-12);
}

TEST(SmmsWrenchAllocation, InternalWrenchZeroForOptimalPositiveForASqueeze) {
  // A squeeze: equal and opposite forces along the line between the grasps, c (r_0 - r_1), add
  // nothing to G h; the null-space part of the allocation is exactly that squeeze.
  const PerArm<Vec3, 2> r{Vec3(0.05, 0.01, 0.0), Vec3(-0.05, -0.01, 0.0)};
  const PerArm<double, 2> zeta{0.4, 0.6};
  auto alloc = WrenchAllocation<2>::create(coefficients(0.4, 0.4));
  ASSERT_TRUE(alloc.has_value());
  const Stacked2 best =
      WrenchAllocation<2>::stack(alloc->allocate(r, wrench(0.1, 0, 4.4, 0, 0.01, 0)).wrench);
  const AllocationInternalWrench<2> none = allocation_internal_wrench<2>(zeta, r, best);
  ASSERT_TRUE(none.valid);
  EXPECT_LT(none.wrench.norm(), 1e-12);
  EXPECT_LT(none.metric, 1e-24);
  Stacked2 squeeze = Stacked2::Zero();
  const Vec3 line = 2.0 * (r[0] - r[1]).normalized();  // 2 N squeeze
  squeeze.head<3>() = -line;
  squeeze.segment<3>(6) = line;
  ASSERT_LT((grasp_matrix<2>(r) * squeeze).norm(), 1e-12);
  const AllocationInternalWrench<2> squeezed =
      allocation_internal_wrench<2>(zeta, r, best + squeeze);
  EXPECT_LT((squeezed.wrench - squeeze).norm(), 1e-12);
  EXPECT_NEAR(squeezed.metric, 4.0 / 0.4 + 4.0 / 0.6, 1e-9);
}

TEST(SmmsWrenchAllocation, RejectsBadCoefficientsAndNonFiniteInput) {
  EXPECT_FALSE(WrenchAllocation<2>::create(coefficients(0.0, 0.5)).has_value());  // zeta_0 = 0
  AllocationConfig<2> c = coefficients(0.5, 0.5);
  c.zeta[1] = 0.6;  // sum 1.1
  EXPECT_FALSE(WrenchAllocation<2>::create(c).has_value());
  c = coefficients(0.5, 0.5);
  c.lambda = {1.2, -0.2};
  EXPECT_FALSE(WrenchAllocation<2>::create(c).has_value());
  c.lambda = {1.0, 0.0};  // lambda_i = 0 is allowed
  ASSERT_TRUE(WrenchAllocation<2>::create(c).has_value());
  auto alloc = WrenchAllocation<2>::create(AllocationConfig<2>::equal());
  ASSERT_TRUE(alloc.has_value());
  const PerArm<Vec3, 2> r{Vec3(0.01, 0, 0), Vec3(-0.01, 0, 0)};
  Vec6 bad = wrench(0, 0, 4.4, 0, 0, 0);
  bad(4) = std::numeric_limits<double>::quiet_NaN();
  const AllocationOutput<2> out = alloc->allocate(r, bad);
  EXPECT_EQ(out.status, StepStatus::kRejectedNonFinite);
  EXPECT_EQ(out.wrench[0], Vec6::Zero());
  EXPECT_EQ(out.wrench[1], Vec6::Zero());
  PerArm<Vec3, 2> r_bad = r;
  r_bad[1](0) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(alloc->allocate(r_bad, wrench(0, 0, 4.4, 0, 0, 0)).status,
            StepStatus::kRejectedNonFinite);
  EXPECT_EQ(alloc->rejected(), 2U);
}

}  // namespace test_smms_wrench_allocation_local
}  // namespace antsm::control::smms
