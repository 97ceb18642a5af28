#include "ppfc/nlp/solver.hpp"

#include <cstdarg>
#include <cstdio>

#include <algorithm>
#include <stdexcept>
#include <utility>

namespace ppfc::nlp {

const char* to_string(SolveStatus status) {
  switch (status) {
    case SolveStatus::kConverged:
      return "converged";
    case SolveStatus::kAcceptable:
      return "acceptable";
    case SolveStatus::kMaxIterations:
      return "max_iterations";
    case SolveStatus::kTimeBudget:
      return "time_budget";
    case SolveStatus::kInfeasible:
      return "infeasible";
    case SolveStatus::kNumericalFailure:
      return "numerical_failure";
    case SolveStatus::kEvaluationError:
      return "evaluation_error";
    case SolveStatus::kInvalidProblem:
      return "invalid_problem";
    case SolveStatus::kInvalidOption:
      return "invalid_option";
  }
  return "unknown";
}

bool succeeded(SolveStatus status) {
  return status == SolveStatus::kConverged || status == SolveStatus::kAcceptable;
}

bool usable(SolveStatus status) {
  return succeeded(status) || status == SolveStatus::kMaxIterations ||
         status == SolveStatus::kTimeBudget;
}

const char* to_string(HessianChoice choice) {
  switch (choice) {
    case HessianChoice::kAuto:
      return "auto";
    case HessianChoice::kExact:
      return "exact";
    case HessianChoice::kGaussNewton:
      return "gauss-newton";
    case HessianChoice::kQuasiNewton:
      return "quasi-newton";
  }
  return "?";
}

HessianMode resolve_hessian(HessianChoice choice, const ProblemStructure& s) {
  switch (choice) {
    case HessianChoice::kAuto:
      if (s.has_exact_hessian) return HessianMode::kExact;
      if (s.has_gauss_newton_hessian) return HessianMode::kGaussNewton;
      return HessianMode::kNone;
    case HessianChoice::kExact:
      if (!s.has_exact_hessian) throw ProblemError("the problem offers no exact Hessian");
      return HessianMode::kExact;
    case HessianChoice::kGaussNewton:
      if (!s.has_gauss_newton_hessian) {
        throw ProblemError("the problem offers no Gauss-Newton Hessian");
      }
      return HessianMode::kGaussNewton;
    case HessianChoice::kQuasiNewton:
      return HessianMode::kNone;
  }
  return HessianMode::kNone;
}

namespace {

// Function-local so that registration from other libraries' static initialisers never
// runs before the registry exists.
std::vector<std::pair<std::string, SolverFactory>>& registry() {
  static std::vector<std::pair<std::string, SolverFactory>> r;
  return r;
}

}  // namespace

bool register_solver(std::string_view name, SolverFactory factory) {
  for (const auto& [n, f] : registry()) {
    if (n == name) {
      if (f == factory) return true;
      throw std::logic_error("two solver backends register the name '" + std::string(name) + "'");
    }
  }
  registry().emplace_back(std::string(name), factory);
  std::sort(registry().begin(), registry().end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  return true;
}

std::vector<std::string> solver_names() {
  std::vector<std::string> names;
  for (const auto& entry : registry()) names.push_back(entry.first);
  return names;
}

std::unique_ptr<Solver> make_solver(std::string_view name, const SolverOptions& options) {
  for (const auto& [n, factory] : registry()) {
    if (n == name) return factory(options);
  }
  std::string known;
  for (const auto& n : solver_names()) known += (known.empty() ? "" : ", ") + n;
  if (known.empty()) known = "none: link ppfc::ipopt or ppfc::gpsqp";
  throw std::invalid_argument("unknown solver '" + std::string(name) + "' (known: " + known + ")");
}

namespace {
void refuse_real_time(const Solver& solver, SolveResult& result) {
  result.status = SolveStatus::kInvalidOption;
  result.message = std::string(solver.name()) +
                   ": real-time iterations (prepare/feedback) are not offered by this backend";
}
}  // namespace

void Solver::prepare(Problem&, SolveResult& result, StartPoint) {
  refuse_real_time(*this, result);
}

void Solver::feedback(Problem&, SolveResult& result) {
  refuse_real_time(*this, result);
}

void log_printf(const SolverOptions& options, const char* format, ...) {
  char buffer[1024];
  va_list ap;
  va_start(ap, format);
  std::vsnprintf(buffer, sizeof buffer, format, ap);
  va_end(ap);
  if (options.log) {
    options.log(buffer);
  } else {
    std::fputs(buffer, stdout);
  }
}

void evaluate_result(Problem& problem, SolveResult& result) {
  const auto& s = problem.structure();
  const Index n = s.num_variables, m = s.num_constraints;
  result.objective = problem.objective(result.x);
  result.g.resize(m);
  if (m > 0) problem.constraints(result.x, result.g);
  result.constraint_violation = constraint_violation(s, result.x, result.g);
  // Stationarity: grad f + J^T lambda - z_l + z_u.
  Vector r(n);
  problem.gradient(result.x, r);
  result.constraint_violation_scaled = result.constraint_violation;
  if (m > 0) {
    Vector jac(s.jacobian.nnz());
    problem.jacobian_values(result.x, jac);
    result.constraint_violation_scaled = scaled_constraint_violation(s, result.x, result.g, jac);
    for (Index k = 0; k < s.jacobian.nnz(); ++k) {
      const auto uk = static_cast<std::size_t>(k);
      r[s.jacobian.col[uk]] += result.lambda[s.jacobian.row[uk]] * jac[k];
    }
  }
  if (result.z_lower.size() == n && result.z_upper.size() == n) {
    r += result.z_upper - result.z_lower;
  }
  result.kkt_residual = n > 0 ? r.lpNorm<Eigen::Infinity>() : 0.0;
}

}  // namespace ppfc::nlp
