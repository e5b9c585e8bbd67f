#include "sil/scenario/expression.hpp"

#include <cctype>
#include <cmath>
#include <numbers>

namespace antsm::sil {

ExpressionError::ExpressionError(const std::string& text, std::size_t position,
                                 const std::string& what)
    : std::runtime_error("expression \"" + text + "\", at character " +
                         std::to_string(position + 1) + ": " + what),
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
      return e_.add(Op::kNeg, 0.0, unary());
    }
    if (accept('+')) {
      return unary();
    }
    return power();
  }
  int power() {
    const int base = atom();
    if (accept('^')) {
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
};

Expression Expression::parse(const std::string& text,
                             const std::map<std::string, double>& constants) {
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
  nodes_.push_back(Node{op, value, a, b});
  return static_cast<int>(nodes_.size()) - 1;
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

// Adds op(a, b) folding constants and the identities 0 + x, x * 1, x * 0, ... so that
// derivatives of derivatives stay small.
int Expression::add_simplified(Op op, int a, int b) {
  const auto is_const = [this](int i, double v) {
    const Node& n = nodes_[static_cast<std::size_t>(i)];
    return n.op == Op::kConst && n.value == v;
  };
  const auto constant_node = [this](int i) {
    return i >= 0 && nodes_[static_cast<std::size_t>(i)].op == Op::kConst;
  };
  if (constant_node(a) && (b < 0 || constant_node(b))) {
    const int folded = add(op, 0.0, a, b);
    const double v = eval(folded, 0.0);
    nodes_.pop_back();
    return add(Op::kConst, v);
  }
  const bool a0 = is_const(a, 0.0);
  const bool b0 = b >= 0 && is_const(b, 0.0);
  const bool a1 = is_const(a, 1.0);
  const bool b1 = b >= 0 && is_const(b, 1.0);
  if ((op == Op::kAdd && a0) || (op == Op::kMul && a1)) {
    return b;
  }
  if (((op == Op::kAdd || op == Op::kSub) && b0) || ((op == Op::kMul || op == Op::kDiv) && b1)) {
    return a;
  }
  if ((op == Op::kMul && (a0 || b0)) || (op == Op::kDiv && a0)) {
    return add(Op::kConst, 0.0);
  }
  if (op == Op::kSub && a0) {
    return add(Op::kNeg, 0.0, b);
  }
  return add(op, 0.0, a, b);
}

int Expression::copy_from(const Expression& src, int node) {
  const Node& n = src.nodes_[static_cast<std::size_t>(node)];
  const int a = n.a >= 0 ? copy_from(src, n.a) : -1;
  const int b = n.b >= 0 ? copy_from(src, n.b) : -1;
  return add(n.op, n.value, a, b);
}

int Expression::differentiate(const Expression& src, int node) {
  const Node n = src.nodes_[static_cast<std::size_t>(node)];
  const auto c = [this](double v) { return add(Op::kConst, v); };
  const auto copy = [&](int i) { return copy_from(src, i); };
  const auto d = [&](int i) { return differentiate(src, i); };
  const auto mul = [this](int x, int y) { return add_simplified(Op::kMul, x, y); };
  const auto div = [this](int x, int y) { return add_simplified(Op::kDiv, x, y); };
  switch (n.op) {
    case Op::kConst:
      return c(0.0);
    case Op::kTime:
      return c(1.0);
    case Op::kAdd:
      return add_simplified(Op::kAdd, d(n.a), d(n.b));
    case Op::kSub:
      return add_simplified(Op::kSub, d(n.a), d(n.b));
    case Op::kNeg:
      return add_simplified(Op::kSub, c(0.0), d(n.a));
    case Op::kMul:
      return add_simplified(Op::kAdd, mul(d(n.a), copy(n.b)), mul(copy(n.a), d(n.b)));
    case Op::kDiv:
      return div(add_simplified(Op::kSub, mul(d(n.a), copy(n.b)), mul(copy(n.a), d(n.b))),
                 add_simplified(Op::kMul, copy(n.b), copy(n.b)));
    case Op::kPow: {
      if (!src.depends_on_time(n.b)) {  // (a^k)' = k a^(k-1) a'
        const int k = copy(n.b);
        const int km1 = add_simplified(Op::kSub, copy(n.b), c(1.0));
        return mul(mul(k, add_simplified(Op::kPow, copy(n.a), km1)), d(n.a));
      }
      // (a^b)' = a^b (b' log a + b a' / a)
      const int inner = add_simplified(Op::kAdd, mul(d(n.b), add(Op::kLog, 0.0, copy(n.a))),
                                       div(mul(copy(n.b), d(n.a)), copy(n.a)));
      return mul(copy(node), inner);
    }
    case Op::kSin:
      return mul(add(Op::kCos, 0.0, copy(n.a)), d(n.a));
    case Op::kCos:
      return mul(add_simplified(Op::kSub, c(0.0), add(Op::kSin, 0.0, copy(n.a))), d(n.a));
    case Op::kTan: {
      const int cs = add(Op::kCos, 0.0, copy(n.a));
      return div(d(n.a), mul(cs, add(Op::kCos, 0.0, copy(n.a))));
    }
    case Op::kExp:
      return mul(copy(node), d(n.a));
    case Op::kLog:
      return div(d(n.a), copy(n.a));
    case Op::kSqrt:
      return div(d(n.a), mul(c(2.0), copy(node)));
    case Op::kTanh: {
      const int th = copy(node);
      const int th2 = mul(th, copy(node));
      return mul(add_simplified(Op::kSub, c(1.0), th2), d(n.a));
    }
    case Op::kAbs:
      return mul(add(Op::kSign, 0.0, copy(n.a)), d(n.a));
    case Op::kSign:
      return c(0.0);
  }
  return c(0.0);
}

Expression Expression::derivative() const {
  Expression out;
  out.text_ = "d/dt(" + text_ + ")";
  out.root_ = out.differentiate(*this, root_);
  return out;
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
