#include "ppfc/nlp/problem.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace ppfc::nlp {

bool ProblemStructure::all_constraints_linear() const {
  return std::all_of(linear_constraint.begin(), linear_constraint.end(), [](bool b) { return b; });
}

const SparsityPattern& ProblemStructure::hessian(HessianMode mode) const {
  static const SparsityPattern kEmpty;
  switch (mode) {
    case HessianMode::kExact:
      return hessian_exact;
    case HessianMode::kGaussNewton:
      return hessian_gauss_newton;
    case HessianMode::kNone:
      break;
  }
  return kEmpty;
}

bool ProblemStructure::offers(HessianMode mode) const {
  switch (mode) {
    case HessianMode::kExact:
      return has_exact_hessian;
    case HessianMode::kGaussNewton:
      return has_gauss_newton_hessian;
    case HessianMode::kNone:
      return true;
  }
  return false;
}

bool Problem::hessian_dense(HessianMode, const ConstVectorRef&, double, const ConstVectorRef&,
                            MatrixRef) {
  return false;
}

std::string Problem::variable_name(Index j) const {
  return "x[" + std::to_string(j) + "]";
}
std::string Problem::constraint_name(Index i) const {
  return "g[" + std::to_string(i) + "]";
}
std::string Problem::constraint_block(Index) const {
  return "constraints";
}

namespace {
void check_bounds(const char* what, const Vector& lower, const Vector& upper, Index size) {
  if (lower.size() != size || upper.size() != size) {
    std::ostringstream os;
    os << what << " bounds have sizes " << lower.size() << " and " << upper.size() << ", expected "
       << size;
    throw ProblemError(os.str());
  }
  for (Index i = 0; i < size; ++i) {
    if (std::isnan(lower[i]) || std::isnan(upper[i]) || lower[i] > upper[i] ||
        lower[i] == kInfinity || upper[i] == -kInfinity) {
      std::ostringstream os;
      os << what << " bound " << i << " is invalid: [" << lower[i] << ", " << upper[i] << "]";
      throw ProblemError(os.str());
    }
  }
}
}  // namespace

void validate_structure(const ProblemStructure& s) {
  if (s.num_variables < 0 || s.num_constraints < 0) {
    throw ProblemError("negative problem size");
  }
  check_bounds("variable", s.x_lower, s.x_upper, s.num_variables);
  check_bounds("constraint", s.g_lower, s.g_upper, s.num_constraints);
  if (s.x_initial.size() != s.num_variables) {
    throw ProblemError("initial point has size " + std::to_string(s.x_initial.size()) +
                       ", expected " + std::to_string(s.num_variables));
  }
  if (!s.x_initial.allFinite()) throw ProblemError("initial point is not finite");
  if (static_cast<Index>(s.linear_constraint.size()) != s.num_constraints) {
    throw ProblemError("linear_constraint flags do not match the number of constraints");
  }
  if (s.jacobian.rows != s.num_constraints || s.jacobian.cols != s.num_variables) {
    throw ProblemError("Jacobian pattern has the wrong shape");
  }
  s.jacobian.validate("constraint Jacobian");
  if (s.has_exact_hessian) s.hessian_exact.validate("exact Hessian", true);
  if (s.has_gauss_newton_hessian) s.hessian_gauss_newton.validate("Gauss-Newton Hessian", true);
}

double constraint_violation(const ProblemStructure& s, const ConstVectorRef& x,
                            const ConstVectorRef& g) {
  double v = 0.0;
  for (Index j = 0; j < s.num_variables; ++j) {
    v = std::max({v, s.x_lower[j] - x[j], x[j] - s.x_upper[j]});
  }
  for (Index i = 0; i < s.num_constraints; ++i) {
    v = std::max({v, s.g_lower[i] - g[i], g[i] - s.g_upper[i]});
  }
  return v;
}

double scaled_constraint_violation(const ProblemStructure& s, const ConstVectorRef& x,
                                   const ConstVectorRef& g, const ConstVectorRef& jacobian) {
  double v = 0.0;
  for (Index j = 0; j < s.num_variables; ++j) {
    v = std::max({v, s.x_lower[j] - x[j], x[j] - s.x_upper[j]});
  }
  // Without a workspace (solvers call this after every solve, allocation-free): a row's
  // scale is found by a pass over the pattern, only for rows whose absolute violation
  // exceeds the largest scaled one so far (scales are >= 1, so no other row can raise it).
  for (Index i = 0; i < s.num_constraints; ++i) {
    const double violation = std::max({0.0, s.g_lower[i] - g[i], g[i] - s.g_upper[i]});
    if (violation <= v) continue;
    double scale = 1.0;
    for (Index k = 0; k < s.jacobian.nnz(); ++k) {
      if (s.jacobian.row[static_cast<std::size_t>(k)] == i)
        scale = std::max(scale, std::abs(jacobian[k]));
    }
    v = std::max(v, violation / scale);
  }
  return v;
}

}  // namespace ppfc::nlp
