#pragma once
// The callback contract between a problem and any solver (in the spirit of Ipopt's
// TNLP, but independent of it):
//
//     min f(x)  s.t.  g_l <= g(x) <= g_u,  x_l <= x <= x_u
//
// Structure first: sizes, bounds, the starting point and the sparsity patterns of the
// constraint Jacobian and of the Hessian of the Lagrangian are fixed once (structure())
// and never change. Values second: every evaluation fills caller-owned arrays in the
// order of those patterns and allocates nothing.
//
// Lagrangian and sign conventions (shared by every solver of ppfc):
//     L(x, lambda) = sigma f(x) + lambda^T g(x)
//     KKT:  grad f + J^T lambda - z_l + z_u = 0,   z_l, z_u >= 0.
#include <string>
#include <vector>

#include "ppfc/nlp/sparsity.hpp"
#include "ppfc/nlp/stages.hpp"
#include "ppfc/nlp/types.hpp"

namespace ppfc::nlp {

struct ProblemStructure {
  Index num_variables = 0;
  Index num_constraints = 0;
  Vector x_lower, x_upper;   // size n; +-kInfinity where unbounded
  Vector g_lower, g_upper;   // size m; g_lower == g_upper marks an equality
  Vector x_initial;          // size n
  SparsityPattern jacobian;  // m x n, canonical
  // Rows of g that are affine in x (their Hessian is zero; a feasible-path solver
  // keeps them satisfied). Size m.
  std::vector<bool> linear_constraint;
  // Lower triangle, canonical; has_hessian[mode] says whether the mode is offered.
  SparsityPattern hessian_exact;
  SparsityPattern hessian_gauss_newton;
  bool has_exact_hessian = false;
  bool has_gauss_newton_hessian = false;

  bool all_constraints_linear() const;
  const SparsityPattern& hessian(HessianMode mode) const;
  bool offers(HessianMode mode) const;
};

class Problem {
 public:
  virtual ~Problem() = default;
  Problem() = default;
  Problem(const Problem&) = delete;
  Problem& operator=(const Problem&) = delete;

  virtual const ProblemStructure& structure() const = 0;

  virtual double objective(const ConstVectorRef& x) = 0;
  virtual void gradient(const ConstVectorRef& x, VectorRef grad) = 0;
  virtual void constraints(const ConstVectorRef& x, VectorRef g) = 0;
  // Values in structure().jacobian order.
  virtual void jacobian_values(const ConstVectorRef& x, VectorRef values) = 0;
  // Lower triangle of sigma * hess f + sum_i lambda_i hess g_i in
  // structure().hessian(mode) order (for kGaussNewton: its approximation).
  virtual void hessian_values(HessianMode mode, const ConstVectorRef& x, double sigma,
                              const ConstVectorRef& lambda, VectorRef values) = 0;
  // Optional dense form of hessian_values: writes the same matrix, both triangles, into
  // H (n x n) and returns true. Returns false, writing nothing, when the problem does not
  // offer it (the default); the solver then assembles H from hessian_values. Same
  // checks as hessian_values (non-finite values throw EvaluationError), allocation-free.
  virtual bool hessian_dense(HessianMode mode, const ConstVectorRef& x, double sigma,
                             const ConstVectorRef& lambda, MatrixRef H);

  // The stage structure (stages.hpp), or nullptr when the problem declares none (the
  // default); a declared one has passed validate_stage_structure.
  virtual const StageStructure* stage_structure() const { return nullptr; }

  // Names for messages and derivative reports ("mu[12]", "joint_limits[3]").
  virtual std::string variable_name(Index j) const;
  virtual std::string constraint_name(Index i) const;
  // The block (component) a constraint row belongs to, for per-block reports.
  virtual std::string constraint_block(Index i) const;

  Index num_variables() const { return structure().num_variables; }
  Index num_constraints() const { return structure().num_constraints; }

 protected:
  // Derived problems may be movable (a builder returns them by value); never sliced.
  Problem(Problem&&) = default;
  Problem& operator=(Problem&&) = default;
};

// Checks a structure for consistency (sizes, finite and ordered bounds, patterns in
// range, lower triangles); throws ProblemError naming the first problem found.
void validate_structure(const ProblemStructure& s);

// Largest violation of the bounds and constraints at x, given g(x).
double constraint_violation(const ProblemStructure& s, const ConstVectorRef& x,
                            const ConstVectorRef& g);
// The same with every constraint row's violation divided by max(1, max_j |dg_i/dx_j|)
// (the row's largest Jacobian entry, values in s.jacobian order), bounds unscaled: the
// violation as a scaling solver sees it, where rows with large coefficients (HS106's
// 1.25e6) make the absolute one large at a point that is feasible to round-off.
double scaled_constraint_violation(const ProblemStructure& s, const ConstVectorRef& x,
                                   const ConstVectorRef& g, const ConstVectorRef& jacobian);

}  // namespace ppfc::nlp
