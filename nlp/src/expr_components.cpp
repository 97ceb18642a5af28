// Expression components: tapes for values and exact sparse derivatives.
#include "ppfc/nlp/expr_components.hpp"

#include <utility>

#include "ppfc/nlp/expr_external.hpp"

namespace ppfc::nlp {
namespace {

// The Jacobian of `rows` as (pattern, entries in pattern order).
SparsityPattern jacobian_of(const std::vector<Expr>& rows, int n, std::vector<Expr>& entries,
                            bool& constant) {
  SparsityPattern p;
  p.rows = static_cast<Index>(rows.size());
  p.cols = n;
  constant = true;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const SparseGradient g = gradient(rows[i]);
    for (std::size_t k = 0; k < g.index.size(); ++k) {
      p.add(static_cast<Index>(i), g.index[k]);
      entries.push_back(g.value[k]);
      if (constant && depends_on_variables(g.value[k])) constant = false;
    }
  }
  return p;
}

SparsityPattern hessian_of(const std::vector<Expr>& y, int n, std::vector<Expr>& entries) {
  SparseHessian h = lagrangian_hessian(y);
  SparsityPattern p;
  p.rows = n;
  p.cols = n;
  for (std::size_t k = 0; k < h.row.size(); ++k) p.add(h.row[k], h.col[k]);
  entries = std::move(h.value);
  return p;
}

void check_size(const Component& c, const ExpressionContext& context, const char* kind) {
  if (c.local_size() != context.num_variables) {
    throw ProblemError(std::string(kind) + " '" + c.name() + "' is written for " +
                       std::to_string(context.num_variables) +
                       " variables but its dependencies have " + std::to_string(c.local_size()));
  }
}

}  // namespace

// --- ExpressionCost -------------------------------------------------------------------
ExpressionCost::ExpressionCost(std::string name, std::vector<std::string> dependencies, Expr f,
                               ExpressionContext context)
    : CostTerm(std::move(name), std::move(dependencies)), f_(std::move(f)), context_(context) {
  const int n = context_.num_variables, np = context_.num_parameters();
  value_ = Tape({f_}, n, np, 0);
  std::vector<Expr> dense(static_cast<std::size_t>(n), Expr(0.0));
  const SparseGradient g = nlp::gradient(f_);
  for (std::size_t k = 0; k < g.index.size(); ++k) dense[g.index[k]] = g.value[k];
  gradient_ = Tape(dense, n, np, 0);
  twice_differentiable_ = nlp::twice_differentiable(f_);
  if (!twice_differentiable_) return;  // external nodes: gradient only
  std::vector<Expr> entries;
  hessian_pattern_ = hessian_of({f_}, n, entries);
  hessian_ = Tape(entries, n, np, 1);
}

void ExpressionCost::on_bind() {
  check_size(*this, context_, "expression cost");
}

double ExpressionCost::value(const ConstVectorRef& x) {
  value_.evaluate(x.data(), context_.parameter_data(), nullptr, &out_);
  return out_;
}

void ExpressionCost::gradient(const ConstVectorRef& x, VectorRef grad) {
  gradient_.evaluate(x.data(), context_.parameter_data(), nullptr, grad.data());
}

void ExpressionCost::hessian_values(const ConstVectorRef& x, double factor, VectorRef values) {
  hessian_.evaluate(x.data(), context_.parameter_data(), &factor, values.data());
}

// --- ExpressionResidual ---------------------------------------------------------------
ExpressionResidual::ExpressionResidual(std::string name, std::vector<std::string> dependencies,
                                       std::vector<Expr> residuals, ExpressionContext context)
    : LeastSquaresTerm(std::move(name), static_cast<Index>(residuals.size()),
                       std::move(dependencies)),
      r_(std::move(residuals)),
      context_(context) {
  const int n = context_.num_variables, np = context_.num_parameters();
  residual_ = Tape(r_, n, np, 0);
  std::vector<Expr> entries;
  bool constant = false;
  jacobian_pattern_ = jacobian_of(r_, n, entries, constant);
  jacobian_ = Tape(entries, n, np, 0);
  twice_differentiable_ = nlp::twice_differentiable(r_);
  if (!twice_differentiable_) {  // external nodes: Gauss-Newton only
    affine_ = constant;
    return;
  }
  hessian_pattern_ = hessian_of(r_, n, entries);
  affine_ = hessian_pattern_.nnz() == 0;
  hessian_ = Tape(entries, n, np, static_cast<int>(r_.size()));
}

void ExpressionResidual::on_bind() {
  check_size(*this, context_, "expression residual");
  LeastSquaresTerm::on_bind();
}

void ExpressionResidual::residual(const ConstVectorRef& x, VectorRef r) {
  residual_.evaluate(x.data(), context_.parameter_data(), nullptr, r.data());
}

void ExpressionResidual::residual_jacobian_values(const ConstVectorRef& x, VectorRef values) {
  jacobian_.evaluate(x.data(), context_.parameter_data(), nullptr, values.data());
}

void ExpressionResidual::residual_hessian_values(const ConstVectorRef& x, const ConstVectorRef& c,
                                                 VectorRef values) {
  hessian_.evaluate(x.data(), context_.parameter_data(), c.data(), values.data());
}

// --- ExpressionConstraints ------------------------------------------------------------
ExpressionConstraints::ExpressionConstraints(std::string name,
                                             std::vector<std::string> dependencies,
                                             std::vector<Expr> g, Vector lower, Vector upper,
                                             ExpressionContext context)
    : ConstraintSet(std::move(name), static_cast<Index>(g.size()), std::move(dependencies)),
      g_(std::move(g)),
      context_(context) {
  set_bounds(lower, upper);
  const int n = context_.num_variables, np = context_.num_parameters();
  value_ = Tape(g_, n, np, 0);
  std::vector<Expr> entries;
  jacobian_pattern_ = jacobian_of(g_, n, entries, linear_);
  jacobian_ = Tape(entries, n, np, 0);
  twice_differentiable_ = nlp::twice_differentiable(g_);
  if (!twice_differentiable_) return;  // external nodes: no Hessian of lambda^T g
  hessian_pattern_ = hessian_of(g_, n, entries);
  hessian_ = Tape(entries, n, np, static_cast<int>(g_.size()));
}

void ExpressionConstraints::set_bounds(const ConstVectorRef& lower, const ConstVectorRef& upper) {
  if (lower.size() != rows() || upper.size() != rows()) {
    throw ProblemError("expression constraints '" + name() + "': " + std::to_string(rows()) +
                       " rows but bounds of size " + std::to_string(lower.size()) + " and " +
                       std::to_string(upper.size()));
  }
  lower_ = lower;
  upper_ = upper;
}

void ExpressionConstraints::on_bind() {
  check_size(*this, context_, "expression constraints");
}

void ExpressionConstraints::bounds(VectorRef lower, VectorRef upper) const {
  lower = lower_;
  upper = upper_;
}

void ExpressionConstraints::evaluate(const ConstVectorRef& x, VectorRef g) {
  value_.evaluate(x.data(), context_.parameter_data(), nullptr, g.data());
}

void ExpressionConstraints::jacobian_values(const ConstVectorRef& x, VectorRef values) {
  jacobian_.evaluate(x.data(), context_.parameter_data(), nullptr, values.data());
}

void ExpressionConstraints::hessian_values(const ConstVectorRef& x, const ConstVectorRef& lambda,
                                           VectorRef values) {
  hessian_.evaluate(x.data(), context_.parameter_data(), lambda.data(), values.data());
}

}  // namespace ppfc::nlp
