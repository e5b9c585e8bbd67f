// The exact symbolic time derivative of an expression (expression.hpp), simplified as it is
// built so that derivatives of derivatives stay small; bounded by kMaxDerivativeTerms and
// kMaxExpressionDepth.
#include "sil/scenario/expression.hpp"

namespace antsm::sil {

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
  out.max_terms_ = kMaxDerivativeTerms;
  out.root_ = out.differentiate(*this, root_);
  return out;
}

}  // namespace antsm::sil
