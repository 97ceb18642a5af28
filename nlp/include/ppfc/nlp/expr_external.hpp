#pragma once
// External functions in the expression graph (CasADi's "external" / callback functions):
// a vector function y = F(u) whose value and Jacobian come from C++ code, applied to
// argument expressions u(x, p). Its outputs are expressions like any other, so residuals
// written around it (y_0 - p_0, y . w, ...) get their derivatives by the chain rule:
// the gradient of an output in x is sum_j dF_k/du_j du_j/dx, with dF_k/du_j an
// expression node that the tape fills from F's Jacobian.
//
// F supplies first derivatives only: a graph with external nodes has exact gradients
// and Jacobians (so Gauss-Newton for least squares) but no exact Hessian;
// twice_differentiable() tells, and the expression components then offer no Hessian
// (ExpressionResidual: Gauss-Newton only). Structurally zero Jacobian entries
// (jacobian_nonzero) are never built, so the sparsity stays exact.
//
// A tape evaluates F at most once per evaluation (value) and its Jacobian at most once
// (the first node that reads them triggers the call), into buffers sized when the tape
// is compiled: no allocation. F is called through a non-const reference (it may keep a
// workspace); a function shared by several tapes is called by each.
#include <memory>
#include <string>
#include <vector>

#include "ppfc/nlp/expr.hpp"

namespace ppfc::nlp {

class ExternalFunction {
 public:
  virtual ~ExternalFunction() = default;
  virtual std::string name() const = 0;
  virtual int num_inputs() const = 0;
  virtual int num_outputs() const = 0;
  // False if output k never depends on input j (default: dense).
  virtual bool jacobian_nonzero(int /*output*/, int /*input*/) const { return true; }
  // y = F(u): u has num_inputs() entries, y num_outputs().
  virtual void eval(const double* u, double* y) = 0;
  // dF/du at u, row-major num_outputs() x num_inputs() (entries that jacobian_nonzero
  // declares zero are ignored).
  virtual void jacobian(const double* u, double* J) = 0;
};

// One application of a function to argument expressions (shared by its output nodes).
struct ExternalCall {
  std::shared_ptr<ExternalFunction> function;
  std::vector<Expr> args;
};

// The outputs F(args) as expressions; throws std::invalid_argument if args.size() is not
// F's number of inputs.
ExprVector call(const std::shared_ptr<ExternalFunction>& function, const ExprVector& args);

// False if e (any of es) contains an external node: its second derivatives are unknown.
bool twice_differentiable(const Expr& e);
bool twice_differentiable(const std::vector<Expr>& es);

}  // namespace ppfc::nlp
