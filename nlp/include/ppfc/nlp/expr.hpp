#pragma once
// A CasADi-style scalar expression graph: write the maths with operator overloading and
// the elementary functions, get exact sparse derivatives (expr_tape.hpp) and a problem
// (opti.hpp).
//
// An Expr is a shared, immutable node of a directed acyclic graph: leaves are constants
// and symbols (decision variables, parameters, multipliers), inner nodes apply one
// operation. Construction simplifies what is structurally known (constant folding, x + 0,
// x * 1, x * 0, x - x, pow(x, 1), ...), so that derivatives that are structurally zero
// vanish and the sparsity found is exact; subexpressions used twice are shared (the same
// node), and identical subexpressions built twice are merged when a tape is compiled.
//
// Elementary functions (all smooth where defined, except as noted):
//   + - * / (binary and with doubles), unary -, pow(x, double), pow(x, Expr),
//   sqrt, exp, log, sin, cos, tan, atan, atan2(y, x), tanh, square,
//   abs, min, max (non-smooth: derivative of abs is sign(x), 0 at 0; min/max take the
//   derivative of the first argument on ties), sign and step (piecewise constant,
//   derivative 0).
// Vectors and matrices are Eigen matrices of Expr (ExprVector, ExprMatrix): sums,
// products with double matrices and dot products work as for doubles.
#include <Eigen/Core>

#include <cstdint>
#include <iosfwd>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace ppfc::nlp {

enum class ExprOp : std::uint8_t {
  kConstant,
  kVariable,    // a decision variable (index: its position in x)
  kParameter,   // a value fixed during a solve (index: its position in p)
  kMultiplier,  // a Lagrange multiplier or objective factor of a derivative tape
  kAdd,
  kSub,
  kMul,
  kDiv,
  kNeg,
  kPowConst,  // a ^ value
  kPow,       // a ^ b
  kSqrt,
  kExp,
  kLog,
  kSin,
  kCos,
  kTan,
  kAtan,
  kAtan2,  // atan2(a, b)
  kTanh,
  kSquare,
  kAbs,
  kMin,
  kMax,
  kSign,  // -1, 0, 1
  kStep,  // a >= 0 ? 1 : 0
  // Output `index` of an external function applied to its arguments (expr_external.hpp).
  kExternal,
  // d output `index` / d argument `column` of an external function.
  kExternalJacobian,
};

// Number of Expr operands a, b of an operation (0 for leaves; 0 for the external nodes,
// whose operands are their call's arguments).
int arity(ExprOp op);
const char* to_string(ExprOp op);

struct ExternalCall;  // expr_external.hpp

struct ExprNode {
  ExprOp op = ExprOp::kConstant;
  double value = 0.0;  // constant, or the exponent of kPowConst
  int index = -1;      // symbol index; output of an external function
  int column = -1;     // argument of kExternalJacobian
  std::shared_ptr<const ExprNode> a, b;
  std::shared_ptr<const ExternalCall> call;  // kExternal, kExternalJacobian: the call
  std::uint64_t id = 0;  // creation number: a deterministic order for hashing and sorting
};

class Expr {
 public:
  // Default: the constant 0 (what Eigen's setZero and sums start from).
  Expr() : Expr(0.0) {}
  Expr(double value);  // NOLINT(google-explicit-constructor): constants mix with expressions
  Expr(int value) : Expr(static_cast<double>(value)) {}  // NOLINT(google-explicit-constructor)

  static Expr variable(int index);
  static Expr parameter(int index);
  static Expr multiplier(int index);
  // A node applying `op` (simplified where structurally possible).
  static Expr unary(ExprOp op, const Expr& a);
  static Expr binary(ExprOp op, const Expr& a, const Expr& b);
  static Expr pow_const(const Expr& a, double exponent);
  // Output `output` of `call` (kExternal), or its derivative in argument `column`
  // (kExternalJacobian, column >= 0).
  static Expr external(std::shared_ptr<const ExternalCall> call, int output, int column = -1);

  ExprOp op() const { return node_->op; }
  const ExprNode& node() const { return *node_; }
  const ExprNode* get() const { return node_.get(); }
  Expr a() const { return Expr(node_->a); }
  Expr b() const { return Expr(node_->b); }
  bool is_constant() const { return node_->op == ExprOp::kConstant; }
  bool is_constant(double v) const { return is_constant() && node_->value == v; }
  bool is_zero() const { return is_constant(0.0); }
  // The constant's value (throws std::logic_error for anything else).
  double constant_value() const;
  bool is_symbol() const;
  // Same node (not structural equality; see Tape for merging).
  bool same(const Expr& other) const { return node_ == other.node_; }

  Expr& operator+=(const Expr& e);
  Expr& operator-=(const Expr& e);
  Expr& operator*=(const Expr& e);
  Expr& operator/=(const Expr& e);

 private:
  explicit Expr(std::shared_ptr<const ExprNode> node) : node_(std::move(node)) {}
  std::shared_ptr<const ExprNode> node_;
};

Expr operator+(const Expr& a, const Expr& b);
Expr operator-(const Expr& a, const Expr& b);
Expr operator*(const Expr& a, const Expr& b);
Expr operator/(const Expr& a, const Expr& b);
Expr operator-(const Expr& a);
inline Expr operator+(const Expr& a) {
  return a;
}

Expr pow(const Expr& a, double exponent);
Expr pow(const Expr& a, const Expr& exponent);
Expr pow(double a, const Expr& exponent);
Expr sqrt(const Expr& a);
Expr exp(const Expr& a);
Expr log(const Expr& a);
Expr sin(const Expr& a);
Expr cos(const Expr& a);
Expr tan(const Expr& a);
Expr atan(const Expr& a);
Expr atan2(const Expr& y, const Expr& x);
Expr tanh(const Expr& a);
Expr square(const Expr& a);
Expr abs(const Expr& a);                 // non-smooth at 0
Expr min(const Expr& a, const Expr& b);  // non-smooth where a == b
Expr max(const Expr& a, const Expr& b);  // non-smooth where a == b
Expr sign(const Expr& a);
Expr step(const Expr& a);
// Eigen's name for the square (abs2) and its conjugate, for generic code.
inline Expr abs2(const Expr& a) {
  return square(a);
}
inline const Expr& conj(const Expr& a) {
  return a;
}
inline const Expr& real(const Expr& a) {
  return a;
}
inline Expr imag(const Expr&) {
  return Expr(0.0);
}

// Infix form, for messages and tests ("(x0 * sin(x1))").
std::string to_string(const Expr& e);
std::ostream& operator<<(std::ostream& os, const Expr& e);

// Number of distinct nodes reachable from e (the graph size).
std::size_t node_count(const Expr& e);

// --- vectors and matrices -------------------------------------------------------------
using ExprVector = Eigen::Matrix<Expr, Eigen::Dynamic, 1>;
using ExprMatrix = Eigen::Matrix<Expr, Eigen::Dynamic, Eigen::Dynamic>;

// sum_i v_i (a balanced sum keeps the graph shallow).
Expr sum(const ExprVector& v);
Expr sum(const std::vector<Expr>& v);
// sum_i v_i^2: what Opti recognises as a least-squares objective.
Expr sumsqr(const ExprVector& v);
Expr dot(const ExprVector& a, const ExprVector& b);
// A vector of expressions from doubles.
ExprVector to_expr(const Eigen::VectorXd& v);

// --- comparisons build constraints ----------------------------------------------------
// lower <= g <= upper (lower == upper: an equality). `g <= 3`, `1 <= g`, `g == 0` and the
// two-sided `1 <= g <= 3` (the second comparison completes the first) all give one.
struct ExprConstraint {
  Expr g;
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
};
ExprConstraint operator<=(const Expr& g, double upper);
ExprConstraint operator>=(const Expr& g, double lower);
ExprConstraint operator<=(double lower, const Expr& g);
ExprConstraint operator>=(double upper, const Expr& g);
ExprConstraint operator==(const Expr& g, double value);
ExprConstraint operator==(double value, const Expr& g);
// g <= h as g - h <= 0 (and so on).
ExprConstraint operator<=(const Expr& g, const Expr& h);
ExprConstraint operator>=(const Expr& g, const Expr& h);
ExprConstraint operator==(const Expr& g, const Expr& h);
// Two-sided: (lower <= g) <= upper, (upper >= g) >= lower.
ExprConstraint operator<=(ExprConstraint c, double upper);
ExprConstraint operator>=(ExprConstraint c, double lower);

}  // namespace ppfc::nlp

namespace Eigen {
template <>
struct NumTraits<ppfc::nlp::Expr> : NumTraits<double> {
  using Real = ppfc::nlp::Expr;
  using NonInteger = ppfc::nlp::Expr;
  using Nested = ppfc::nlp::Expr;
  using Literal = ppfc::nlp::Expr;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 1,
    AddCost = 3,
    MulCost = 3,
  };
};
template <typename BinaryOp>
struct ScalarBinaryOpTraits<ppfc::nlp::Expr, double, BinaryOp> {
  using ReturnType = ppfc::nlp::Expr;
};
template <typename BinaryOp>
struct ScalarBinaryOpTraits<double, ppfc::nlp::Expr, BinaryOp> {
  using ReturnType = ppfc::nlp::Expr;
};
}  // namespace Eigen
