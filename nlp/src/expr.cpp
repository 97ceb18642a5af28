// The expression graph: node construction with structural simplification.
#include "ppfc/nlp/expr.hpp"

#include "ppfc/nlp/expr_external.hpp"

#include <atomic>
#include <cmath>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <unordered_set>

namespace ppfc::nlp {
namespace {

std::atomic<std::uint64_t> g_next_id{1};

std::shared_ptr<const ExprNode> make_node(ExprOp op, double value, int index,
                                          std::shared_ptr<const ExprNode> a = nullptr,
                                          std::shared_ptr<const ExprNode> b = nullptr) {
  auto n = std::make_shared<ExprNode>();
  n->op = op;
  n->value = value;
  n->index = index;
  n->a = std::move(a);
  n->b = std::move(b);
  n->id = g_next_id.fetch_add(1, std::memory_order_relaxed);
  return n;
}

}  // namespace

int arity(ExprOp op) {
  switch (op) {
    case ExprOp::kConstant:
    case ExprOp::kVariable:
    case ExprOp::kParameter:
    case ExprOp::kMultiplier:
    case ExprOp::kExternal:  // operands: the call's arguments
    case ExprOp::kExternalJacobian:
      return 0;
    case ExprOp::kAdd:
    case ExprOp::kSub:
    case ExprOp::kMul:
    case ExprOp::kDiv:
    case ExprOp::kPow:
    case ExprOp::kAtan2:
    case ExprOp::kMin:
    case ExprOp::kMax:
      return 2;
    default:
      return 1;
  }
}

const char* to_string(ExprOp op) {
  switch (op) {
    case ExprOp::kConstant:
      return "constant";
    case ExprOp::kVariable:
      return "x";
    case ExprOp::kParameter:
      return "p";
    case ExprOp::kMultiplier:
      return "w";
    case ExprOp::kAdd:
      return "+";
    case ExprOp::kSub:
      return "-";
    case ExprOp::kMul:
      return "*";
    case ExprOp::kDiv:
      return "/";
    case ExprOp::kNeg:
      return "neg";
    case ExprOp::kPowConst:
      return "pow";
    case ExprOp::kPow:
      return "pow";
    case ExprOp::kSqrt:
      return "sqrt";
    case ExprOp::kExp:
      return "exp";
    case ExprOp::kLog:
      return "log";
    case ExprOp::kSin:
      return "sin";
    case ExprOp::kCos:
      return "cos";
    case ExprOp::kTan:
      return "tan";
    case ExprOp::kAtan:
      return "atan";
    case ExprOp::kAtan2:
      return "atan2";
    case ExprOp::kTanh:
      return "tanh";
    case ExprOp::kSquare:
      return "square";
    case ExprOp::kAbs:
      return "abs";
    case ExprOp::kMin:
      return "min";
    case ExprOp::kMax:
      return "max";
    case ExprOp::kSign:
      return "sign";
    case ExprOp::kStep:
      return "step";
    case ExprOp::kExternal:
      return "external";
    case ExprOp::kExternalJacobian:
      return "external_jacobian";
  }
  return "?";
}

Expr::Expr(double value) : node_(make_node(ExprOp::kConstant, value, -1)) {}

Expr Expr::variable(int index) {
  return Expr(make_node(ExprOp::kVariable, 0.0, index));
}
Expr Expr::parameter(int index) {
  return Expr(make_node(ExprOp::kParameter, 0.0, index));
}
Expr Expr::multiplier(int index) {
  return Expr(make_node(ExprOp::kMultiplier, 0.0, index));
}

double Expr::constant_value() const {
  if (!is_constant())
    throw std::logic_error("constant_value() of the non-constant " + to_string(*this));
  return node_->value;
}

bool Expr::is_symbol() const {
  return op() == ExprOp::kVariable || op() == ExprOp::kParameter || op() == ExprOp::kMultiplier;
}

// The value of a unary operation on a double (constant folding; the tape uses the same).
double apply_unary(ExprOp op, double a, double c);
double apply_binary(ExprOp op, double a, double b);

double apply_unary(ExprOp op, double a, double c) {
  switch (op) {
    case ExprOp::kNeg:
      return -a;
    case ExprOp::kPowConst:
      return std::pow(a, c);
    case ExprOp::kSqrt:
      return std::sqrt(a);
    case ExprOp::kExp:
      return std::exp(a);
    case ExprOp::kLog:
      return std::log(a);
    case ExprOp::kSin:
      return std::sin(a);
    case ExprOp::kCos:
      return std::cos(a);
    case ExprOp::kTan:
      return std::tan(a);
    case ExprOp::kAtan:
      return std::atan(a);
    case ExprOp::kTanh:
      return std::tanh(a);
    case ExprOp::kSquare:
      return a * a;
    case ExprOp::kAbs:
      return std::abs(a);
    case ExprOp::kSign:
      return a > 0 ? 1.0 : (a < 0 ? -1.0 : 0.0);
    case ExprOp::kStep:
      return a >= 0 ? 1.0 : 0.0;
    default:
      throw std::logic_error(std::string("not a unary operation: ") + to_string(op));
  }
}

double apply_binary(ExprOp op, double a, double b) {
  switch (op) {
    case ExprOp::kAdd:
      return a + b;
    case ExprOp::kSub:
      return a - b;
    case ExprOp::kMul:
      return a * b;
    case ExprOp::kDiv:
      return a / b;
    case ExprOp::kPow:
      return std::pow(a, b);
    case ExprOp::kAtan2:
      return std::atan2(a, b);
    case ExprOp::kMin:
      return a <= b ? a : b;
    case ExprOp::kMax:
      return a >= b ? a : b;
    default:
      throw std::logic_error(std::string("not a binary operation: ") + to_string(op));
  }
}

Expr Expr::external(std::shared_ptr<const ExternalCall> call, int output, int column) {
  if (!call) throw std::invalid_argument("Expr::external: no call");
  auto n = std::make_shared<ExprNode>();
  n->op = column < 0 ? ExprOp::kExternal : ExprOp::kExternalJacobian;
  n->index = output;
  n->column = column;
  n->call = std::move(call);
  n->id = g_next_id.fetch_add(1, std::memory_order_relaxed);
  return Expr(std::move(n));
}

Expr Expr::unary(ExprOp op, const Expr& a) {
  if (arity(op) != 1 || op == ExprOp::kPowConst) {
    throw std::logic_error(std::string("Expr::unary: ") + to_string(op));
  }
  if (a.is_constant()) return Expr(apply_unary(op, a.constant_value(), 0.0));
  if (op == ExprOp::kNeg && a.op() == ExprOp::kNeg) return a.a();
  if (op == ExprOp::kSign && a.op() == ExprOp::kSign) return a;
  return Expr(make_node(op, 0.0, -1, a.node_));
}

Expr Expr::pow_const(const Expr& a, double exponent) {
  if (a.is_constant()) return Expr(std::pow(a.constant_value(), exponent));
  if (exponent == 0.0) return Expr(1.0);
  if (exponent == 1.0) return a;
  if (exponent == 2.0) return unary(ExprOp::kSquare, a);
  if (exponent == 0.5) return unary(ExprOp::kSqrt, a);
  return Expr(make_node(ExprOp::kPowConst, exponent, -1, a.node_));
}

Expr Expr::binary(ExprOp op, const Expr& a, const Expr& b) {
  if (arity(op) != 2) throw std::logic_error(std::string("Expr::binary: ") + to_string(op));
  if (a.is_constant() && b.is_constant()) {
    return Expr(apply_binary(op, a.constant_value(), b.constant_value()));
  }
  switch (op) {
    case ExprOp::kAdd:
      if (a.is_zero()) return b;
      if (b.is_zero()) return a;
      if (b.op() == ExprOp::kNeg) return binary(ExprOp::kSub, a, b.a());
      break;
    case ExprOp::kSub:
      if (b.is_zero()) return a;
      if (a.is_zero()) return unary(ExprOp::kNeg, b);
      if (a.same(b)) return Expr(0.0);
      if (b.op() == ExprOp::kNeg) return binary(ExprOp::kAdd, a, b.a());
      break;
    case ExprOp::kMul:
      if (a.is_zero() || b.is_zero()) return Expr(0.0);
      if (a.is_constant(1.0)) return b;
      if (b.is_constant(1.0)) return a;
      if (a.is_constant(-1.0)) return unary(ExprOp::kNeg, b);
      if (b.is_constant(-1.0)) return unary(ExprOp::kNeg, a);
      if (a.same(b)) return unary(ExprOp::kSquare, a);
      // Constants first, so that c1 * (c2 * x) folds.
      if (b.is_constant()) return binary(ExprOp::kMul, b, a);
      if (a.is_constant() && b.op() == ExprOp::kMul && b.a().is_constant()) {
        return binary(ExprOp::kMul, Expr(a.constant_value() * b.a().constant_value()), b.b());
      }
      break;
    case ExprOp::kDiv:
      if (a.is_zero()) return Expr(0.0);
      if (b.is_constant(1.0)) return a;
      if (b.is_constant()) return binary(ExprOp::kMul, Expr(1.0 / b.constant_value()), a);
      break;
    case ExprOp::kPow:
      if (b.is_constant()) return pow_const(a, b.constant_value());
      break;
    default:
      break;
  }
  return Expr(make_node(op, 0.0, -1, a.node_, b.node_));
}

Expr& Expr::operator+=(const Expr& e) {
  return *this = *this + e;
}
Expr& Expr::operator-=(const Expr& e) {
  return *this = *this - e;
}
Expr& Expr::operator*=(const Expr& e) {
  return *this = *this * e;
}
Expr& Expr::operator/=(const Expr& e) {
  return *this = *this / e;
}

Expr operator+(const Expr& a, const Expr& b) {
  return Expr::binary(ExprOp::kAdd, a, b);
}
Expr operator-(const Expr& a, const Expr& b) {
  return Expr::binary(ExprOp::kSub, a, b);
}
Expr operator*(const Expr& a, const Expr& b) {
  return Expr::binary(ExprOp::kMul, a, b);
}
Expr operator/(const Expr& a, const Expr& b) {
  return Expr::binary(ExprOp::kDiv, a, b);
}
Expr operator-(const Expr& a) {
  return Expr::unary(ExprOp::kNeg, a);
}

Expr pow(const Expr& a, double exponent) {
  return Expr::pow_const(a, exponent);
}
Expr pow(const Expr& a, const Expr& exponent) {
  return Expr::binary(ExprOp::kPow, a, exponent);
}
Expr pow(double a, const Expr& exponent) {
  return Expr::binary(ExprOp::kPow, Expr(a), exponent);
}
Expr sqrt(const Expr& a) {
  return Expr::unary(ExprOp::kSqrt, a);
}
Expr exp(const Expr& a) {
  return Expr::unary(ExprOp::kExp, a);
}
Expr log(const Expr& a) {
  return Expr::unary(ExprOp::kLog, a);
}
Expr sin(const Expr& a) {
  return Expr::unary(ExprOp::kSin, a);
}
Expr cos(const Expr& a) {
  return Expr::unary(ExprOp::kCos, a);
}
Expr tan(const Expr& a) {
  return Expr::unary(ExprOp::kTan, a);
}
Expr atan(const Expr& a) {
  return Expr::unary(ExprOp::kAtan, a);
}
Expr atan2(const Expr& y, const Expr& x) {
  return Expr::binary(ExprOp::kAtan2, y, x);
}
Expr tanh(const Expr& a) {
  return Expr::unary(ExprOp::kTanh, a);
}
Expr square(const Expr& a) {
  return Expr::unary(ExprOp::kSquare, a);
}
Expr abs(const Expr& a) {
  return Expr::unary(ExprOp::kAbs, a);
}
Expr min(const Expr& a, const Expr& b) {
  return Expr::binary(ExprOp::kMin, a, b);
}
Expr max(const Expr& a, const Expr& b) {
  return Expr::binary(ExprOp::kMax, a, b);
}
Expr sign(const Expr& a) {
  return Expr::unary(ExprOp::kSign, a);
}
Expr step(const Expr& a) {
  return Expr::unary(ExprOp::kStep, a);
}

namespace {
void print(std::ostream& os, const Expr& e);

// name[k](args) or d name[k] / d arg j (args).
void print_external(std::ostream& os, const ExprNode& n) {
  if (n.op == ExprOp::kExternalJacobian) os << "d ";
  os << n.call->function->name() << "[" << n.index << "]";
  if (n.op == ExprOp::kExternalJacobian) os << " / d arg" << n.column;
  os << "(";
  for (std::size_t k = 0; k < n.call->args.size(); ++k) {
    if (k > 0) os << ", ";
    print(os, n.call->args[k]);
  }
  os << ")";
}

void print(std::ostream& os, const Expr& e) {
  const ExprNode& n = e.node();
  switch (arity(n.op)) {
    case 0:
      if (n.op == ExprOp::kConstant) {
        os << n.value;
      } else if (n.call) {
        print_external(os, n);
      } else {
        os << to_string(n.op) << n.index;
      }
      return;
    case 1:
      if (n.op == ExprOp::kNeg) {
        os << "(-";
        print(os, e.a());
        os << ")";
      } else {
        os << to_string(n.op) << "(";
        print(os, e.a());
        if (n.op == ExprOp::kPowConst) os << ", " << n.value;
        os << ")";
      }
      return;
    default:
      if (n.op == ExprOp::kAdd || n.op == ExprOp::kSub || n.op == ExprOp::kMul ||
          n.op == ExprOp::kDiv) {
        os << "(";
        print(os, e.a());
        os << " " << to_string(n.op) << " ";
        print(os, e.b());
        os << ")";
      } else {
        os << to_string(n.op) << "(";
        print(os, e.a());
        os << ", ";
        print(os, e.b());
        os << ")";
      }
  }
}
}  // namespace

std::string to_string(const Expr& e) {
  std::ostringstream os;
  print(os, e);
  return os.str();
}

std::ostream& operator<<(std::ostream& os, const Expr& e) {
  print(os, e);
  return os;
}

std::size_t node_count(const Expr& e) {
  std::unordered_set<const ExprNode*> seen;
  std::vector<const ExprNode*> stack{e.get()};
  while (!stack.empty()) {
    const ExprNode* n = stack.back();
    stack.pop_back();
    if (!seen.insert(n).second) continue;
    if (n->a) stack.push_back(n->a.get());
    if (n->b) stack.push_back(n->b.get());
    if (n->call) {
      for (const Expr& arg : n->call->args) stack.push_back(arg.get());
    }
  }
  return seen.size();
}

namespace {
Expr sum_range(const std::vector<Expr>& v, std::size_t begin, std::size_t end) {
  if (begin == end) return Expr(0.0);
  if (end - begin == 1) return v[begin];
  const std::size_t mid = begin + (end - begin) / 2;
  return sum_range(v, begin, mid) + sum_range(v, mid, end);
}
}  // namespace

Expr sum(const std::vector<Expr>& v) {
  return sum_range(v, 0, v.size());
}
Expr sum(const ExprVector& v) {
  return sum(std::vector<Expr>(v.data(), v.data() + v.size()));
}

Expr sumsqr(const ExprVector& v) {
  std::vector<Expr> squares;
  squares.reserve(static_cast<std::size_t>(v.size()));
  for (Eigen::Index i = 0; i < v.size(); ++i) squares.push_back(square(v[i]));
  return sum(squares);
}

Expr dot(const ExprVector& a, const ExprVector& b) {
  if (a.size() != b.size()) throw std::invalid_argument("dot: sizes differ");
  std::vector<Expr> terms;
  for (Eigen::Index i = 0; i < a.size(); ++i) terms.push_back(a[i] * b[i]);
  return sum(terms);
}

ExprVector to_expr(const Eigen::VectorXd& v) {
  ExprVector e(v.size());
  for (Eigen::Index i = 0; i < v.size(); ++i) e[i] = Expr(v[i]);
  return e;
}

// --- constraints ----------------------------------------------------------------------
ExprConstraint operator<=(const Expr& g, double upper) {
  return {g, -INFINITY, upper};
}
ExprConstraint operator>=(const Expr& g, double lower) {
  return {g, lower, INFINITY};
}
ExprConstraint operator<=(double lower, const Expr& g) {
  return {g, lower, INFINITY};
}
ExprConstraint operator>=(double upper, const Expr& g) {
  return {g, -INFINITY, upper};
}
ExprConstraint operator==(const Expr& g, double value) {
  return {g, value, value};
}
ExprConstraint operator==(double value, const Expr& g) {
  return {g, value, value};
}
ExprConstraint operator<=(const Expr& g, const Expr& h) {
  return {g - h, -INFINITY, 0.0};
}
ExprConstraint operator>=(const Expr& g, const Expr& h) {
  return {g - h, 0.0, INFINITY};
}
ExprConstraint operator==(const Expr& g, const Expr& h) {
  return {g - h, 0.0, 0.0};
}
ExprConstraint operator<=(ExprConstraint c, double upper) {
  if (c.upper != INFINITY) throw std::invalid_argument("constraint already has an upper bound");
  c.upper = upper;
  return c;
}
ExprConstraint operator>=(ExprConstraint c, double lower) {
  if (c.lower != -INFINITY) throw std::invalid_argument("constraint already has a lower bound");
  c.lower = lower;
  return c;
}

}  // namespace ppfc::nlp
