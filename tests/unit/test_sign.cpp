#include "firmware/math/sign.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace antsm::math {
namespace test_sign_local {

TEST(Sign, Definition338) {
  EXPECT_EQ(sgn(2.5), 1.0);
  EXPECT_EQ(sgn(-1e-300), -1.0);
  EXPECT_EQ(sgn(0.0), 0.0);
  EXPECT_EQ(sgn(-0.0), 0.0);
  EXPECT_EQ(sgn(std::numeric_limits<double>::quiet_NaN()), 0.0);
  EXPECT_EQ(sgn(-std::numeric_limits<double>::infinity()), -1.0);
  EXPECT_EQ(sgn(Vec3(-2.0, 0.0, 1e-9)), Vec3(-1.0, 0.0, 1.0));
}

TEST(Saturation, OutsideTheLayerIsTheSignFunction) {
  const Vec3 s(0.05, -0.04, 0.0);  // ||s||_1 = 0.09 >= 0.08
  EXPECT_EQ((saturation<double, 3>(s, 0.08)), Vec3(1.0, -1.0, 0.0));
}

TEST(Saturation, InsideTheLayerScalesAllComponentsByTheL1Ratio) {
  // (4.22): ||s/Delta||_1 sgn(s) with ||s||_1 = 0.04, Delta = 0.08 -> 0.5 sgn(s).
  const Vec3 s(0.03, -0.01, 0.0);
  const Vec3 r = saturation<double, 3>(s, 0.08);
  EXPECT_NEAR(r(0), 0.5, 1e-15);
  EXPECT_NEAR(r(1), -0.5, 1e-15);
  EXPECT_EQ(r(2), 0.0);
  // Continuous at the layer edge: approaching ||s||_1 = Delta from inside tends to sgn(s).
  const Vec3 edge = saturation<double, 3>(Vec3(0.0799999, 0.0, 0.0), 0.08);
  EXPECT_NEAR(edge(0), 1.0, 1e-5);
}

TEST(Saturation, DegenerateDeltaFallsBackToSign) {
  const Vec3 s(0.01, -0.02, 0.0);
  EXPECT_EQ((saturation<double, 3>(s, 0.0)), sgn(s));
  EXPECT_EQ((saturation<double, 3>(s, -1.0)), sgn(s));
  EXPECT_EQ((saturation<double, 3>(s, std::numeric_limits<double>::quiet_NaN())), sgn(s));
}

TEST(BoundaryLayer, ElementWiseClamp) {
  const Vec3 s(0.02, -0.5, 0.0);
  const Vec3 r = boundary_layer<double, 3>(s, 0.08);
  EXPECT_NEAR(r(0), 0.25, 1e-15);  // not pulled up by the large second component
  EXPECT_EQ(r(1), -1.0);
  EXPECT_EQ(r(2), 0.0);
  EXPECT_EQ((boundary_layer<double, 3>(Vec3(std::nan(""), 1.0, -1.0), 0.1)), Vec3(0.0, 1.0, -1.0));
}

}  // namespace test_sign_local
}  // namespace antsm::math
