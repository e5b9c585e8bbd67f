#include "sil/scenario/expression.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace antsm::sil {
namespace {

TEST(Expression, PrecedenceAndAssociativity) {
  EXPECT_DOUBLE_EQ(Expression::parse("1 + 2 * 3")(0), 7.0);
  EXPECT_DOUBLE_EQ(Expression::parse("(1 + 2) * 3")(0), 9.0);
  EXPECT_DOUBLE_EQ(Expression::parse("2 ^ 3 ^ 2")(0), 512.0);  // right-associative
  EXPECT_DOUBLE_EQ(Expression::parse("-2 ^ 2")(0), -4.0);      // ^ binds tighter than unary -
  EXPECT_DOUBLE_EQ(Expression::parse("8 / 4 / 2")(0), 1.0);    // left-associative
  EXPECT_DOUBLE_EQ(Expression::parse("1e-3 * 2")(0), 2e-3);
}

TEST(Expression, ThesisSignals) {
  const std::map<std::string, double> c{{"f", std::numbers::pi / 10.0}};
  const auto h = Expression::parse("0.03*sin(f*t)+0.1", c);  // §6.3 human force, x
  for (double t : {0.0, 1.3, 7.7}) {
    EXPECT_NEAR(h(t), 0.03 * std::sin(std::numbers::pi / 10.0 * t) + 0.1, 1e-15);
  }
  const auto q = Expression::parse("0.8*sin(pi/40*t)");  // §4.2.3 leader joint 2
  EXPECT_NEAR(q(20.0), 0.8, 1e-15);
}

TEST(Expression, DerivativesMatchFiniteDifferences) {
  const std::map<std::string, double> c{{"w", 0.7}};
  for (const char* text :
       {"0.8*sin(w*t)", "t^3 - 2*t", "exp(-t)*cos(3*t)", "tanh(2*t) + sqrt(t + 1)",
        "log(t + 2) / (t + 1)", "abs(t - 1)", "tan(0.3*t)", "2^t", "-t"}) {
    const auto e = Expression::parse(text, c);
    const auto d = e.derivative();
    const auto dd = d.derivative();
    for (double t : {0.3, 1.7, 2.9}) {
      const double h = 1e-5;
      EXPECT_NEAR(d(t), (e(t + h) - e(t - h)) / (2 * h), 1e-7) << text << " at " << t;
      EXPECT_NEAR(dd(t), (d(t + h) - d(t - h)) / (2 * h), 1e-6) << text << " at " << t;
    }
  }
}

TEST(Expression, ConstantsFoldInDerivatives) {
  EXPECT_TRUE(Expression::parse("3*pi").is_constant());
  EXPECT_FALSE(Expression::parse("3*t").is_constant());
  EXPECT_TRUE(Expression::parse("0.8*sin(t)")
                  .derivative()
                  .derivative()
                  .derivative()
                  .derivative()
                  .is_constant() == false);
  EXPECT_EQ(Expression::parse("5 + 2*pi").derivative()(1.0), 0.0);
}

TEST(Expression, ErrorsNameThePosition) {
  try {
    (void)Expression::parse("0.8*sin(f*t)");
    FAIL() << "unknown constant accepted";
  } catch (const ExpressionError& e) {
    EXPECT_EQ(e.position(), 8U);
    EXPECT_NE(std::string(e.what()).find("unknown name 'f'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("character 9"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)Expression::parse("sin(t"), ExpressionError);
  EXPECT_THROW((void)Expression::parse("2 *"), ExpressionError);
  EXPECT_THROW((void)Expression::parse("foo(t)"), ExpressionError);
  EXPECT_THROW((void)Expression::parse("1 2"), ExpressionError);
  EXPECT_THROW((void)Expression::parse(""), ExpressionError);
}

}  // namespace
}  // namespace antsm::sil
