#include "firmware/math/symmetric_eigen.hpp"

#include "tests/support/numeric.hpp"

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

namespace antsm::math {
namespace test_symmetric_eigen_local {

template <int N>
void expect_matches_eigen(std::uint32_t seed) {
  test::Sampler s(seed);
  for (int k = 0; k < 100; ++k) {
    Mat<double, N, N> a;
    for (int c = 0; c < N; ++c) {
      a.col(c) = s.template uniform<N>(-2.0, 2.0);
    }
    a = (a + a.transpose()).eval();
    const auto ours = symmetric_eigenvalues<N>(a);
    const Eigen::SelfAdjointEigenSolver<Mat<double, N, N>> ref(a, Eigen::EigenvaluesOnly);
    EXPECT_TRUE(ours.converged);
    EXPECT_LT((ours.values - ref.eigenvalues()).norm(), 1e-12 * (1.0 + a.norm()));
  }
}

TEST(SymmetricEigen, MatchesEigenSolver2) {
  expect_matches_eigen<2>(101);
}
TEST(SymmetricEigen, MatchesEigenSolver3) {
  expect_matches_eigen<3>(102);
}
TEST(SymmetricEigen, MatchesEigenSolver7) {
  expect_matches_eigen<7>(103);
}

TEST(SymmetricEigen, DiagonalAndRepeatedEigenvalues) {
  Mat3 a = Mat3::Zero();
  a.diagonal() << 3.0, -1.0, 3.0;
  const auto r = symmetric_eigenvalues<3>(a);
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.values, Vec3(-1.0, 3.0, 3.0));
  EXPECT_TRUE(symmetric_eigenvalues<3>(Mat3::Zero().eval()).converged);
}

TEST(SymmetricEigen, NonFiniteInputDoesNotClaimConvergence) {
  Mat3 a = Mat3::Identity();
  a(0, 1) = a(1, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(symmetric_eigenvalues<3>(a).converged);
}

}  // namespace test_symmetric_eigen_local
}  // namespace antsm::math
