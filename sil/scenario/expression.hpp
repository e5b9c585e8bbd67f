// Expressions of time in scenario files, e.g. "0.8*sin(f*t)" or "0.03*sin(pi/10*t)+0.1".
//
// Grammar (usual precedence, ^ right-associative and above unary minus):
//   expr   := term (('+'|'-') term)*
//   term   := unary (('*'|'/') unary)*
//   unary  := '-' unary | power
//   power  := atom ('^' unary)?
//   atom   := number | name | name '(' expr ')' | '(' expr ')'
// Names: t, the constants pi and e, and any constants the scenario defines. Functions: sin,
// cos, tan, exp, log, sqrt, tanh, abs. Parsed once at set-up into a node array; evaluating
// does not allocate. derivative() builds the exact symbolic time derivative, so the leader's
// velocity and acceleration are analytic, not finite differences.
// Limits (ExpressionError beyond them, checked while parsing, so nothing recurses deeper):
// kMaxExpressionChars characters, kMaxExpressionNesting levels of parentheses, function calls,
// signs and powers, kMaxExpressionTerms terms (numbers, names, operators, functions); a
// derivative at most kMaxDerivativeTerms terms and kMaxExpressionDepth levels deep (nested
// products and chain rules grow derivatives quickly: see sil/scenarios/README.md, "Limits").
#pragma once

#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace antsm::sil {

inline constexpr std::size_t kMaxExpressionChars = 4096;
inline constexpr int kMaxExpressionNesting = 64;
inline constexpr std::size_t kMaxExpressionTerms = 1024;
inline constexpr std::size_t kMaxDerivativeTerms = 65536;
inline constexpr int kMaxExpressionDepth = 4096;

class ExpressionError : public std::runtime_error {
 public:
  // The message shows text (shortened if long), the 1-based position unless it is npos, and
  // what went wrong.
  ExpressionError(const std::string& text, std::size_t position, const std::string& what);
  std::size_t position() const { return position_; }

 private:
  std::size_t position_;
};

class Expression {
 public:
  // Parses text; constants maps names to values. Throws ExpressionError naming the position.
  static Expression parse(const std::string& text,
                          const std::map<std::string, double>& constants = {});
  static Expression constant(double value);

  // Terms (nodes) held, including those a derivative's simplification left unused.
  std::size_t size() const { return nodes_.size(); }
  double operator()(double t) const { return eval(root_, t); }
  // Throws ExpressionError if the derivative exceeds kMaxDerivativeTerms or
  // kMaxExpressionDepth.
  Expression derivative() const;
  const std::string& text() const { return text_; }
  bool is_constant() const;

 private:
  enum class Op : std::uint8_t {
    kConst,
    kTime,
    kAdd,
    kSub,
    kMul,
    kDiv,
    kPow,
    kNeg,
    kSin,
    kCos,
    kTan,
    kExp,
    kLog,
    kSqrt,
    kTanh,
    kAbs,
    kSign,
  };
  struct Node {
    Op op;
    int depth;     // levels of the subtree this node roots (1: a leaf)
    double value;  // kConst
    int a;         // first operand index, -1 if none
    int b;         // second operand index, -1 if none
  };
  class Parser;
  friend class Parser;

  int add(Op op, double value = 0.0, int a = -1, int b = -1);
  [[noreturn]] void too_large(bool too_deep) const;
  int add_simplified(Op op, int a, int b = -1);
  int copy_from(const Expression& src, int node);
  int differentiate(const Expression& src, int node);
  double eval(int node, double t) const;
  bool depends_on_time(int node) const;

  std::vector<Node> nodes_;
  int root_ = -1;
  std::string text_;
  std::size_t max_terms_ = kMaxExpressionTerms;  // kMaxDerivativeTerms for a derivative
};

}  // namespace antsm::sil
