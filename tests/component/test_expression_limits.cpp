// The limits on scenario expressions (sil/scenario/expression.hpp; sil/scenarios/README.md,
// "Limits"): length, nesting, terms and the size of their derivatives. Each refusal is an
// error naming the key, the value and the limit, never a recursion deeper than the limit.
#include "sil/scenario/expression.hpp"
#include "sil/scenario/scenario.hpp"
#include "sil/scenario/toml_reader.hpp"
#include "tests/support/limits_scenario.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

namespace antsm::sil {
namespace {
// Named for the unity build (host-asan), which joins test files into one unit.
namespace expression_limits_test {

using test::chain;
using test::limits_scenario;
using test::load_error;

std::string repeat(const std::string& s, std::size_t n) {
  std::string out;
  for (std::size_t i = 0; i < n; ++i) {
    out += s;
  }
  return out;
}

std::string nested(std::size_t depth) {
  return repeat("(", depth) + "t" + repeat(")", depth);
}

// n terms joined by op: "t+t+...+t" has 2n - 1 nodes.
std::string parse_error(const std::string& text) {
  try {
    (void)Expression::parse(text);
  } catch (const ExpressionError& e) {
    return e.what();
  }
  return "";
}

TEST(ExpressionLimits, ADepthOf100000IsRefusedForItsLengthWithoutRecursing) {
  const std::string text = nested(100000);
  const std::string e = parse_error(text);
  EXPECT_NE(e.find("is 200001 characters long; expected at most 4096"), std::string::npos) << e;
  EXPECT_LT(e.size(), 200U) << "the message shows the start of the expression, not all of it";
}

TEST(ExpressionLimits, NestingBeyond64LevelsIsRefusedAtItsPosition) {
  EXPECT_DOUBLE_EQ(Expression::parse(nested(64))(2.0), 2.0);
  const std::string e = parse_error(nested(65));
  EXPECT_NE(e.find("at character 66: nested more than 64 levels deep; expected at most 64 levels "
                   "of parentheses, function calls, signs and powers"),
            std::string::npos)
      << e;
  // Function calls, signs and exponents nest too.
  EXPECT_NE(parse_error(repeat("sin(", 65) + "t" + repeat(")", 65)).find("nested more than 64"),
            std::string::npos);
  EXPECT_NE(parse_error(repeat("-", 65) + "t").find("nested more than 64"), std::string::npos);
  EXPECT_NE(parse_error(chain("1", "^", 66)).find("nested more than 64"), std::string::npos);
  EXPECT_EQ(parse_error(repeat("-", 64) + "t"), "");
}

TEST(ExpressionLimits, MoreThan1024TermsAreRefused) {
  EXPECT_DOUBLE_EQ(Expression::parse(chain("t", "+", 512))(1.0), 512.0);  // 1023 terms
  const std::string e = parse_error(chain("t", "+", 513));                // 1025
  EXPECT_NE(e.find("has more than 1024 terms; expected at most 1024 (numbers, names, operators "
                   "and functions)"),
            std::string::npos)
      << e;
}

TEST(ExpressionLimits, ARunawayDerivativeIsRefused) {
  // Each product rule copies the other factors: the terms of the derivatives of a product of
  // n factors grow as n^2 and n^3.
  const Expression e = Expression::parse(chain("sin(t)", "*", 120));
  const Expression d = e.derivative();
  EXPECT_LT(d.size(), kMaxDerivativeTerms);
  try {
    (void)d.derivative();
    FAIL() << "the second derivative has " << d.derivative().size() << " terms";
  } catch (const ExpressionError& err) {
    EXPECT_NE(std::string(err.what())
                  .find("its symbolic time derivative has more than 65536 "
                        "terms; expected at most 65536"),
              std::string::npos)
        << err.what();
  }
}

TEST(ExpressionLimits, RealisticExpressionsStayFarBelowTheLimits) {
  // A 40-term Fourier series and a damped, modulated chirp: their second derivatives, which a
  // leader evaluates every control period, are a small fraction of the derivative limit.
  std::ostringstream fourier;
  for (int k = 1; k <= 40; ++k) {
    fourier << (k > 1 ? "+" : "") << 1.0 / k << "*sin(" << k << "*0.3*t+" << 0.1 * k << ")";
  }
  for (const std::string& text :
       {fourier.str(), std::string("exp(-0.1*t)*sin(2*t+0.5*t^2)*(1+0.2*cos(5*t))/(1+t^2)")}) {
    const Expression e = Expression::parse(text);
    EXPECT_LT(e.derivative().derivative().size(), kMaxDerivativeTerms / 10) << text;
  }
}

TEST(ExpressionLimits, LoaderErrorsNameTheKey) {
  const auto leader = [](const std::string& x) {
    return limits_scenario("kind = \"task\"\nposition = [\"" + x + "\", \"0\", \"0\"]");
  };
  EXPECT_EQ(load_error(leader("0.1*sin(t)")), "");
  const std::string deep = load_error(leader(nested(65)));
  EXPECT_NE(deep.find("limits.toml:6: leader.position[1]: expression"), std::string::npos) << deep;
  EXPECT_NE(deep.find("nested more than 64 levels deep"), std::string::npos) << deep;
  // The leader takes two derivatives of its expressions: the loader builds them once.
  const std::string blowup = load_error(leader(chain("sin(t)", "*", 120)));
  EXPECT_NE(blowup.find("leader.position[1]: expression \"d/dt(d/dt(sin(t)*sin(t)"),
            std::string::npos)
      << blowup;
  EXPECT_NE(blowup.find("more than 65536 terms"), std::string::npos) << blowup;
  // Constants are expressions too.
  const std::string constant =
      load_error("[constants]\nw = \"" + nested(70) + "\"\n" + leader("w*t"));
  EXPECT_NE(constant.find("constants.w: expression"), std::string::npos) << constant;
}

}  // namespace expression_limits_test
}  // namespace
}  // namespace antsm::sil
