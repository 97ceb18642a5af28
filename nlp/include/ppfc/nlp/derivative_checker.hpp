#pragma once
// Central finite-difference check of a problem's first and second derivatives, reported
// per block (the objective, each constraint set, the Hessian of the Lagrangian) with the
// worst absolute and relative error and where it occurs.
//
// Error measure, per block: max_abs_error = max |analytic - fd| over its entries, and the
// normwise relative error max_rel_error = max_abs_error / max(1, max |fd|) (relative to
// the block's size where it is large, absolute where it is small). Entry-wise relative
// errors would fail on the round-off of tiny entries next to large ones.
#include <iosfwd>
#include <string>
#include <vector>

#include "ppfc/nlp/problem.hpp"

namespace ppfc::nlp {

struct DerivativeCheckOptions {
  // Central-difference step: h_j = step * max(1, |x_j|). With Richardson extrapolation
  // (the default) the truncation error is O(h^4), so a larger step keeps round-off
  // small even for badly scaled objectives; without it, O(h^2) (step ~ eps^(1/3)).
  double step = 1e-4;
  bool richardson = true;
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
  double max_rel_error = 0;  // normwise: max_abs_error / max(1, scale)
  double scale = 0;          // max |fd| over the block
  std::string where;         // "(row name, column name)" of the entry with the largest error
  double analytic = 0;       // at the worst entry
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
