#pragma once
// The banded test problem of the expression layer (tests/expr and bench/expr): n
// variables, the chained Rosenbrock objective and n - 2 constraints coupling x_i, x_i+1
// and x_i+2. Its Hessian of the Lagrangian has exactly
//   n (diagonal) + (n - 1) (first subdiagonal) + (n - 2) (second subdiagonal)
// structural nonzeros in the lower triangle, and its Jacobian 3 (n - 2).
#include "ppfc/nlp/opti.hpp"

namespace ppfc::testing {

using nlp::Expr;
using nlp::ExprVector;
using nlp::Index;
using nlp::Opti;
using nlp::Vector;

inline void banded_model(Opti& opti, Index n) {
  const ExprVector x = opti.variable("x", n, -10.0, 10.0, Vector::Constant(n, -1.2));
  std::vector<Expr> terms;
  for (Index i = 0; i + 1 < n; ++i) {
    terms.push_back(100 * square(x[i + 1] - square(x[i])) + square(1 - x[i]));
  }
  opti.minimize(nlp::sum(terms));
  for (Index i = 0; i + 2 < n; ++i) {
    opti.subject_to((-2.0 <= x[i] * x[i + 2] + sin(x[i + 1])) <= 2.0);
  }
}

inline Index banded_hessian_nnz(Index n) {
  return n + (n - 1) + (n - 2);
}

}  // namespace ppfc::testing
