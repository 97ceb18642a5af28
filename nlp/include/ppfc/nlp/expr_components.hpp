#pragma once
// Components of a CompositeProblem written as expressions: a cost term, a least-squares
// term and a constraint set, each compiled once into tapes (expr_tape.hpp) for its
// values and exact sparse derivatives. They work like hand-written components and mix
// with them in one problem; Opti (opti.hpp) builds them from the maths.
//
// Variable index j of the expressions is local index j of the component (the
// concatenation of its dependencies, as for every component). Parameter k reads
// (*parameters)[k] at every evaluation, so parameters change without rebuilding
// (call CompositeProblem::invalidate_point() after changing them).
//
// Expressions with external functions (expr_external.hpp) have first derivatives only:
// the components then offer no exact Hessian (has_hessian() false; ExpressionResidual
// keeps Gauss-Newton).
#include <memory>
#include <string>
#include <vector>

#include "ppfc/nlp/components.hpp"
#include "ppfc/nlp/expr_tape.hpp"

namespace ppfc::nlp {

using ParameterValues = std::shared_ptr<const std::vector<double>>;

// What the expression components share: sizes and the parameter store.
struct ExpressionContext {
  int num_variables = 0;       // local size the expressions are written for
  ParameterValues parameters;  // may be null when there are none
  int num_parameters() const { return parameters ? static_cast<int>(parameters->size()) : 0; }
  const double* parameter_data() const { return parameters ? parameters->data() : nullptr; }
};

// f(x, p) with its gradient and exact Hessian.
class ExpressionCost final : public CostTerm {
 public:
  ExpressionCost(std::string name, std::vector<std::string> dependencies, Expr f,
                 ExpressionContext context);
  void on_bind() override;
  double value(const ConstVectorRef& x) override;
  void gradient(const ConstVectorRef& x, VectorRef grad) override;
  bool has_hessian() const override { return twice_differentiable_; }
  SparsityPattern hessian_sparsity() const override { return hessian_pattern_; }
  void hessian_values(const ConstVectorRef& x, double factor, VectorRef values) override;
  const Expr& expression() const { return f_; }

 private:
  Expr f_;
  ExpressionContext context_;
  Tape value_, gradient_, hessian_;
  SparsityPattern hessian_pattern_;
  double out_ = 0.0;
  bool twice_differentiable_ = true;
};

// weight * sum_i w_i r_i(x, p)^2 with the residuals' sparse Jacobian and, for the exact
// Hessian, their second derivatives: Gauss-Newton through LeastSquaresTerm.
class ExpressionResidual final : public LeastSquaresTerm {
 public:
  ExpressionResidual(std::string name, std::vector<std::string> dependencies,
                     std::vector<Expr> residuals, ExpressionContext context);
  void on_bind() override;
  void residual(const ConstVectorRef& x, VectorRef r) override;
  SparsityPattern residual_jacobian_sparsity() const override { return jacobian_pattern_; }
  void residual_jacobian_values(const ConstVectorRef& x, VectorRef values) override;
  bool is_affine() const override { return affine_; }
  bool has_residual_hessian() const override { return !affine_ && twice_differentiable_; }
  SparsityPattern residual_hessian_sparsity() const override { return hessian_pattern_; }
  void residual_hessian_values(const ConstVectorRef& x, const ConstVectorRef& c,
                               VectorRef values) override;
  // Instructions of all its tapes (for the size of its evaluations).
  std::size_t tape_size() const {
    return residual_.instructions() + jacobian_.instructions() + hessian_.instructions();
  }

 private:
  std::vector<Expr> r_;
  ExpressionContext context_;
  Tape residual_, jacobian_, hessian_;
  SparsityPattern jacobian_pattern_, hessian_pattern_;
  bool affine_ = false;
  bool twice_differentiable_ = true;
};

// lower <= g(x, p) <= upper, with the sparse Jacobian and the exact Hessian of
// lambda^T g. The set is linear (is_linear) when no Jacobian entry depends on x.
class ExpressionConstraints final : public ConstraintSet {
 public:
  ExpressionConstraints(std::string name, std::vector<std::string> dependencies,
                        std::vector<Expr> g, Vector lower, Vector upper, ExpressionContext context);
  void on_bind() override;
  void bounds(VectorRef lower, VectorRef upper) const override;
  bool is_linear() const override { return linear_; }
  void evaluate(const ConstVectorRef& x, VectorRef g) override;
  SparsityPattern jacobian_sparsity() const override { return jacobian_pattern_; }
  void jacobian_values(const ConstVectorRef& x, VectorRef values) override;
  bool has_hessian() const override { return twice_differentiable_; }
  SparsityPattern hessian_sparsity() const override { return hessian_pattern_; }
  void hessian_values(const ConstVectorRef& x, const ConstVectorRef& lambda,
                      VectorRef values) override;
  void set_bounds(const ConstVectorRef& lower, const ConstVectorRef& upper);
  std::size_t tape_size() const {
    return value_.instructions() + jacobian_.instructions() + hessian_.instructions();
  }

 private:
  std::vector<Expr> g_;
  Vector lower_, upper_;
  ExpressionContext context_;
  Tape value_, jacobian_, hessian_;
  SparsityPattern jacobian_pattern_, hessian_pattern_;
  bool linear_ = false;
  bool twice_differentiable_ = true;
};

}  // namespace ppfc::nlp
