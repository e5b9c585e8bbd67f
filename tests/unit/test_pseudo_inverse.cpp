#include "firmware/math/pseudo_inverse.hpp"

#include "tests/support/numeric.hpp"

#include <gtest/gtest.h>
#include <Eigen/LU>
#include <Eigen/SVD>

#include <limits>

namespace antsm::math {
namespace test_pseudo_inverse_local {

TEST(PseudoInverse, SquareInvertibleIsTheInverse) {
  Mat3 j;
  j << 2, 1, 0, 0, 1, 3, 1, 0, 1;
  const auto p = pseudo_inverse<3, 3>(j, 1e-6);
  EXPECT_FALSE(p.singular);
  EXPECT_LT((p.inverse - j.inverse()).norm(), 1e-12);
}

TEST(PseudoInverse, TallFullRankSatisfiesMoorePenrose) {
  test::Sampler s(21);
  for (int k = 0; k < 50; ++k) {
    Mat<double, 7, 3> j;
    for (int c = 0; c < 3; ++c) {
      j.col(c) = s.uniform<7>(-1.0, 1.0);
    }
    const auto p = pseudo_inverse<7, 3>(j, 1e-9);
    const Mat<double, 3, 7>& x = p.inverse;
    EXPECT_LT((x * j - Mat3::Identity()).norm(), 1e-11);
    EXPECT_LT((j * x * j - j).norm(), 1e-11);
    EXPECT_LT(((j * x).transpose() - j * x).norm(), 1e-11);
    // Independent reference: the SVD-based solution.
    const Eigen::JacobiSVD<Mat<double, 7, 3>> svd(j, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Mat<double, 3, 7> ref = svd.solve(Mat<double, 7, 7>::Identity());
    EXPECT_LT((x - ref).norm(), 1e-10);
    EXPECT_NEAR(p.sigma_min, svd.singularValues()(2), 1e-10);
  }
}

TEST(PseudoInverse, WideFullRankIsARightInverse) {
  Mat<double, 2, 3> j;
  j << 1, 2, 0, 0, 1, 1;
  const auto p = pseudo_inverse<2, 3>(j, 1e-9);
  EXPECT_LT((j * p.inverse - Mat<double, 2, 2>::Identity()).norm(), 1e-12);
}

TEST(PseudoInverse, SingularJacobianIsGuardedAndBounded) {
  Mat3 j;
  j << 1, 0, 0, 0, 1, 0, 0, 0, 0;  // rank 2
  const double floor = 1e-3;
  const auto p = pseudo_inverse<3, 3>(j, floor);
  EXPECT_TRUE(p.singular);
  EXPECT_NEAR(p.sigma_min, 0.0, 1e-12);
  EXPECT_TRUE(p.inverse.allFinite());
  // The largest gain of the damped inverse is at most 1/floor... and here exactly 1 for the
  // well-conditioned directions and 0 for the null direction.
  const Eigen::JacobiSVD<Mat3> svd(p.inverse);
  EXPECT_LE(svd.singularValues()(0), 1.0 / floor);
  EXPECT_NEAR(p.inverse(0, 0), 1.0 / (1.0 + floor * floor), 1e-15);
}

TEST(PseudoInverse, NonFiniteJacobianIsInvalid) {
  Mat3 j = Mat3::Identity();
  j(1, 2) = std::numeric_limits<double>::quiet_NaN();
  const auto p = pseudo_inverse<3, 3>(j, 1e-3);
  EXPECT_FALSE(p.valid);
  EXPECT_EQ(p.inverse, Mat3::Zero());
}

}  // namespace test_pseudo_inverse_local
}  // namespace antsm::math
