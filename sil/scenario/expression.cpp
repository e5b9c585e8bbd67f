#include "sil/scenario/expression.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <numbers>

namespace antsm::sil {

namespace {

// The expression as an error shows it: whole up to 80 characters, else its start.
std::string shown(const std::string& text) {
  if (text.size() <= 80) {
    return "\"" + text + "\"";
  }
  return "\"" + text.substr(0, 60) + "...\" (" + std::to_string(text.size()) + " characters)";
}

std::string where(std::size_t position) {
  return position == std::string::npos ? "" : ", at character " + std::to_string(position + 1);
}

}  // namespace

ExpressionError::ExpressionError(const std::string& text, std::size_t position,
                                 const std::string& what)
    : std::runtime_error("expression " + shown(text) + where(position) + ": " + what),
      position_(position) {}

class Expression::Parser {
 public:
  Parser(Expression& e, const std::string& text, const std::map<std::string, double>& constants)
      : e_(e), s_(text), constants_(constants) {}

  int parse() {
    const int root = expr();
    skip_space();
    if (pos_ != s_.size()) {
      fail("unexpected '" + std::string(1, s_[pos_]) + "'");
    }
    return root;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const { throw ExpressionError(s_, pos_, what); }

  // One level of nesting (a parenthesis, a function's argument, a sign, an exponent) while it
  // lives; the parser's recursion is never deeper than kMaxExpressionNesting of them.
  class Nested {
   public:
    explicit Nested(Parser& p) : p_(p) {
      if (p_.nesting_ == kMaxExpressionNesting) {
        p_.fail("nested more than " + std::to_string(kMaxExpressionNesting) +
                " levels deep; expected at most " + std::to_string(kMaxExpressionNesting) +
                " levels of parentheses, function calls, signs and powers");
      }
      ++p_.nesting_;
    }
    ~Nested() { --p_.nesting_; }
    Nested(const Nested&) = delete;
    Nested& operator=(const Nested&) = delete;
    Nested(Nested&&) = delete;
    Nested& operator=(Nested&&) = delete;

   private:
    Parser& p_;
  };

  void skip_space() {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_])) != 0) {
      ++pos_;
    }
  }
  bool accept(char c) {
    skip_space();
    if (pos_ < s_.size() && s_[pos_] == c) {
      ++pos_;
      return true;
    }
    return false;
  }

  int expr() {
    int left = term();
    for (;;) {
      if (accept('+')) {
        left = e_.add(Op::kAdd, 0.0, left, term());
      } else if (accept('-')) {
        left = e_.add(Op::kSub, 0.0, left, term());
      } else {
        return left;
      }
    }
  }
  int term() {
    int left = unary();
    for (;;) {
      if (accept('*')) {
        left = e_.add(Op::kMul, 0.0, left, unary());
      } else if (accept('/')) {
        left = e_.add(Op::kDiv, 0.0, left, unary());
      } else {
        return left;
      }
    }
  }
  int unary() {
    if (accept('-')) {
      const Nested level(*this);
      return e_.add(Op::kNeg, 0.0, unary());
    }
    if (accept('+')) {
      const Nested level(*this);
      return unary();
    }
    return power();
  }
  int power() {
    const int base = atom();
    if (accept('^')) {
      const Nested level(*this);
      return e_.add(Op::kPow, 0.0, base, unary());
    }
    return base;
  }
  int atom() {
    skip_space();
    if (pos_ >= s_.size()) {
      fail("expected a number, a name or '('");
    }
    if (accept('(')) {
      const Nested level(*this);
      const int inner = expr();
      if (!accept(')')) {
        fail("expected ')'");
      }
      return inner;
    }
    const char c = s_[pos_];
    if ((std::isdigit(static_cast<unsigned char>(c)) != 0) || c == '.') {
      return number();
    }
    if ((std::isalpha(static_cast<unsigned char>(c)) != 0) || c == '_') {
      return name();
    }
    fail("unexpected '" + std::string(1, c) + "'");
  }
  int number() {
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(s_.substr(pos_), &used);
    } catch (const std::exception&) {
      fail("malformed number");
    }
    pos_ += used;
    return e_.add(Op::kConst, v);
  }
  int name() {
    const std::size_t start = pos_;
    while (pos_ < s_.size() &&
           ((std::isalnum(static_cast<unsigned char>(s_[pos_])) != 0) || s_[pos_] == '_')) {
      ++pos_;
    }
    const std::string id = s_.substr(start, pos_ - start);
    if (accept('(')) {
      const Op op = function(id, start);
      const Nested level(*this);
      const int arg = expr();
      if (!accept(')')) {
        fail("expected ')' after the argument of " + id);
      }
      return e_.add(op, 0.0, arg);
    }
    if (id == "t") {
      return e_.add(Op::kTime);
    }
    if (const auto it = constants_.find(id); it != constants_.end()) {
      return e_.add(Op::kConst, it->second);
    }
    if (id == "pi") {
      return e_.add(Op::kConst, std::numbers::pi);
    }
    if (id == "e") {
      return e_.add(Op::kConst, std::numbers::e);
    }
    pos_ = start;
    fail("unknown name '" + id + "' (expected t, pi, e or a constant defined by the scenario)");
  }
  Op function(const std::string& id, std::size_t start) {
    static const std::map<std::string, Op> functions{
        {"sin", Op::kSin},   {"cos", Op::kCos}, {"tan", Op::kTan},
        {"exp", Op::kExp},   {"log", Op::kLog}, {"sqrt", Op::kSqrt},
        {"tanh", Op::kTanh}, {"abs", Op::kAbs}, {"sign", Op::kSign},
    };
    const auto it = functions.find(id);
    if (it == functions.end()) {
      pos_ = start;
      fail("unknown function '" + id +
           "' (expected sin, cos, tan, exp, log, sqrt, tanh, abs, sign)");
    }
    return it->second;
  }

  Expression& e_;
  const std::string& s_;
  const std::map<std::string, double>& constants_;
  std::size_t pos_ = 0;
  int nesting_ = 0;
};

Expression Expression::parse(const std::string& text,
                             const std::map<std::string, double>& constants) {
  if (text.size() > kMaxExpressionChars) {
    throw ExpressionError(text, std::string::npos,
                          "is " + std::to_string(text.size()) +
                              " characters long; expected at most " +
                              std::to_string(kMaxExpressionChars));
  }
  Expression e;
  e.text_ = text;
  Parser p(e, text, constants);
  e.root_ = p.parse();
  return e;
}

Expression Expression::constant(double value) {
  Expression e;
  e.root_ = e.add(Op::kConst, value);
  e.text_ = std::to_string(value);
  return e;
}

int Expression::add(Op op, double value, int a, int b) {
  const auto depth_of = [this](int i) {
    return i >= 0 ? nodes_[static_cast<std::size_t>(i)].depth : 0;
  };
  const int depth = 1 + std::max(depth_of(a), depth_of(b));
  if (nodes_.size() >= max_terms_ || depth > kMaxExpressionDepth) {
    too_large(depth > kMaxExpressionDepth);
  }
  nodes_.push_back(Node{op, depth, value, a, b});
  return static_cast<int>(nodes_.size()) - 1;
}

void Expression::too_large(bool too_deep) const {
  const bool derivative = max_terms_ == kMaxDerivativeTerms;
  const std::string what = derivative ? "its symbolic time derivative" : "it";
  if (too_deep) {
    throw ExpressionError(text_, std::string::npos,
                          what + " is more than " + std::to_string(kMaxExpressionDepth) +
                              " levels deep; expected at most " +
                              std::to_string(kMaxExpressionDepth));
  }
  throw ExpressionError(
      text_, std::string::npos,
      what + " has more than " + std::to_string(max_terms_) + " terms; expected at most " +
          std::to_string(max_terms_) +
          (derivative ? " (nested products and chain rules multiply the terms of a derivative: "
                        "expected a simpler expression)"
                      : " (numbers, names, operators and functions)"));
}

bool Expression::depends_on_time(int node) const {
  const Node& n = nodes_[static_cast<std::size_t>(node)];
  if (n.op == Op::kTime) {
    return true;
  }
  return (n.a >= 0 && depends_on_time(n.a)) || (n.b >= 0 && depends_on_time(n.b));
}

bool Expression::is_constant() const {
  return !depends_on_time(root_);
}

double Expression::eval(int node, double t) const {
  const Node& n = nodes_[static_cast<std::size_t>(node)];
  const auto a = [&] { return eval(n.a, t); };
  const auto b = [&] { return eval(n.b, t); };
  switch (n.op) {
    case Op::kConst:
      return n.value;
    case Op::kTime:
      return t;
    case Op::kAdd:
      return a() + b();
    case Op::kSub:
      return a() - b();
    case Op::kMul:
      return a() * b();
    case Op::kDiv:
      return a() / b();
    case Op::kPow:
      return std::pow(a(), b());
    case Op::kNeg:
      return -a();
    case Op::kSin:
      return std::sin(a());
    case Op::kCos:
      return std::cos(a());
    case Op::kTan:
      return std::tan(a());
    case Op::kExp:
      return std::exp(a());
    case Op::kLog:
      return std::log(a());
    case Op::kSqrt:
      return std::sqrt(a());
    case Op::kTanh:
      return std::tanh(a());
    case Op::kAbs:
      return std::fabs(a());
    case Op::kSign: {
      const double v = a();
      return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0);
    }
  }
  return 0.0;
}

}  // namespace antsm::sil
