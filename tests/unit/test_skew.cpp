#include "firmware/math/skew.hpp"

#include "tests/support/numeric.hpp"

#include <gtest/gtest.h>

namespace antsm::math {
namespace test_skew_local {

TEST(Skew, ProductIsCrossProduct) {
  test::Sampler s(1);
  for (int k = 0; k < 100; ++k) {
    const Vec3 a = s.uniform<3>(-2.0, 2.0);
    const Vec3 b = s.uniform<3>(-2.0, 2.0);
    EXPECT_LT((skew<double>(a) * b - a.cross(b)).norm(), 1e-14);
  }
}

TEST(Skew, IsSkewSymmetricAndVeeInvertsIt) {
  const Vec3 a(0.3, -1.2, 2.5);
  const Mat3 m = skew<double>(a);
  EXPECT_LT((m + m.transpose()).norm(), 1e-15);
  EXPECT_EQ(vee<double>(m), a);
}

TEST(Skew, MatchesTheThesisLayout) {
  // S(eps) = [0 -e3 e2; e3 0 -e1; -e2 e1 0] as printed in §3.2.4.
  const Mat3 m = skew<double>(Vec3(1.0, 2.0, 3.0));
  Mat3 expected;
  expected << 0, -3, 2, 3, 0, -1, -2, 1, 0;
  EXPECT_EQ(m, expected);
}

}  // namespace test_skew_local
}  // namespace antsm::math
