#pragma once
// Central finite-difference check of a problem's first and second derivatives, reported
// per block (the objective, each constraint set, the Hessian of the Lagrangian) with the
// worst absolute and relative error and where it occurs.
//
// Error measure: abs = |analytic - fd|, rel = abs / max(1, |fd|) (relative where the
// derivative is large, absolute where it is small).
#include <iosfwd>
#include <string>
#include <vector>

#include "ppfc/nlp/problem.hpp"

namespace ppfc::nlp {

struct DerivativeCheckOptions {
  // Central-difference step: h_j = step * max(1, |x_j|) (cube root of eps is optimal).
  double step = 6e-6;
  // A block passes when its worst relative error is at most this.
  double tolerance = 1e-6;
  bool check_gradient = true;
  bool check_jacobian = true;
  // Hessian of the Lagrangian (finite differences of its gradient), for this mode;
  // kGaussNewton is checked against 2 J^T W J only by the least-squares checker.
  bool check_hessian = true;
  HessianMode hessian_mode = HessianMode::kExact;
  // Multipliers for the Hessian check (empty: a fixed pseudo-random vector).
  Vector lambda;
  double sigma = 1.0;
};

struct BlockCheck {
  std::string block;  // "gradient", "jacobian:<set>", "hessian"
  double max_abs_error = 0;
  double max_rel_error = 0;
  std::string where;    // "(row name, column name)" of the worst entry
  double analytic = 0;  // at the worst entry
  double finite_difference = 0;
  Index entries = 0;  // entries compared
  bool passed = true;
};

struct DerivativeReport {
  std::vector<BlockCheck> blocks;
  bool passed() const;
  double max_rel_error() const;
  // A readable table, one row per block.
  void print(std::ostream& os) const;
};

DerivativeReport check_derivatives(Problem& problem, const ConstVectorRef& x,
                                   const DerivativeCheckOptions& options = {});

}  // namespace ppfc::nlp
