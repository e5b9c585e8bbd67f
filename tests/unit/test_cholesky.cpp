#include "firmware/math/cholesky.hpp"
#include "firmware/math/ldlt.hpp"

#include "tests/support/numeric.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace antsm::math {
namespace test_cholesky_local {

template <int N>
Mat<double, N, N> random_spd(test::Sampler& s) {
  Mat<double, N, N> a;
  for (int c = 0; c < N; ++c) {
    a.col(c) = s.uniform<N>(-1.0, 1.0);
  }
  return a * a.transpose() + 0.1 * Mat<double, N, N>::Identity();
}

TEST(Cholesky, FactorReproducesTheMatrix) {
  test::Sampler s(91);
  for (int k = 0; k < 100; ++k) {
    const auto a = random_spd<6>(s);
    const Cholesky<6> c(a);
    ASSERT_TRUE(c.ok());
    const auto& l = c.matrix_l();
    EXPECT_LT((l * l.transpose() - a).norm(), 1e-12);
    EXPECT_LT(l.template triangularView<Eigen::StrictlyUpper>().toDenseMatrix().norm(),
              0.0 + 1e-300);
  }
}

TEST(Cholesky, SolveAndInverse) {
  test::Sampler s(92);
  for (int k = 0; k < 100; ++k) {
    const auto a = random_spd<3>(s);
    const Vec3 b = s.uniform<3>(-1.0, 1.0);
    const Cholesky<3> c(a);
    EXPECT_LT((a * c.solve<1>(b) - b).norm(), 1e-12);
    EXPECT_LT((a * c.inverse() - Mat3::Identity()).norm(), 1e-11);
  }
}

TEST(Cholesky, RejectsNonPositiveDefiniteAndNonFinite) {
  Mat3 a = Mat3::Identity();
  a(2, 2) = -1.0;
  EXPECT_FALSE(Cholesky<3>(a).ok());
  a(2, 2) = 0.0;
  EXPECT_FALSE(Cholesky<3>(a).ok());
  a(2, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(Cholesky<3>(a).ok());
  Mat<double, 2, 2> b;
  b << 1.0, 2.0, 2.0, 1.0;  // symmetric, indefinite
  EXPECT_FALSE(Cholesky<2>(b).ok());
}

TEST(Ldlt, SolveMatchesCholesky) {
  test::Sampler s(93);
  for (int k = 0; k < 100; ++k) {
    const auto a = random_spd<3>(s);
    const Vec3 b = s.uniform<3>(-1.0, 1.0);
    const Ldlt<3> l(a);
    ASSERT_TRUE(l.ok());
    EXPECT_LT((a * l.solve(b) - b).norm(), 1e-12);
    EXPECT_LT((l.solve(b) - Cholesky<3>(a).solve<1>(b)).norm(), 1e-12);
  }
  Mat3 bad = Mat3::Identity();
  bad(1, 1) = -2.0;
  EXPECT_FALSE(Ldlt<3>(bad).ok());
  bad(1, 1) = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(Ldlt<3>(bad).ok());
}

}  // namespace test_cholesky_local
}  // namespace antsm::math
