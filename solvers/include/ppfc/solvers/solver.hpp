#pragma once
// The common interface of ppfc's NLP solvers. A solver is created once (by name, with
// options) and re-used: receding-horizon control re-solves the same problem structure
// every period, warm-started from the previous result.
#include <chrono>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "ppfc/nlp/problem.hpp"

namespace ppfc::solvers {

using nlp::Index;
using nlp::Vector;

enum class SolveStatus {
  kConverged,         // KKT conditions met to the tolerance
  kAcceptable,        // stopped at a point meeting a looser tolerance (Ipopt's "acceptable")
  kMaxIterations,     // iteration cap reached; x is the best iterate
  kTimeBudget,        // wall-time budget reached; x is the best iterate
  kInfeasible,        // the constraints appear to be inconsistent
  kNumericalFailure,  // the method broke down (singular system, failed line search, ...)
  kEvaluationError,   // a callback threw or returned NaN/Inf
  kInvalidProblem,    // sizes, bounds or patterns are inconsistent
  kInvalidOption,     // an option name or value is not accepted
};

const char* to_string(SolveStatus status);
// True for kConverged and kAcceptable.
bool succeeded(SolveStatus status);
// True when x is usable as a (possibly suboptimal) answer: converged, acceptable, or a
// budget stop at a feasible iterate.
bool usable(SolveStatus status);

// Which Hessian the solver asks of the problem.
enum class HessianChoice {
  kAuto,  // exact if offered, else Gauss-Newton if offered, else quasi-Newton
  kExact,
  kGaussNewton,
  kQuasiNewton,  // Ipopt: limited-memory BFGS; gpsqp: damped BFGS
};
const char* to_string(HessianChoice choice);
// The mode a choice resolves to for a given problem; throws if it is not offered.
nlp::HessianMode resolve_hessian(HessianChoice choice, const nlp::ProblemStructure& s);

// How a solve starts.
enum class StartPoint {
  kProblemInitial,  // structure().x_initial, no multipliers
  kPrimal,          // result.x on entry
  kPrimalDual,      // result.x, result.lambda, result.z_lower, result.z_upper on entry
};

struct SolverOptions {
  double tolerance = 1e-8;  // KKT tolerance
  int max_iterations = 1000;
  double time_budget = 0.0;  // seconds of wall time; <= 0: none
  HessianChoice hessian = HessianChoice::kAuto;
  int print_level = 0;  // 0: silent
  // Backend-specific options by name ("mu_strategy" -> "adaptive", ...). Unknown names
  // or values make the solve return kInvalidOption with a message.
  std::map<std::string, std::variant<int, double, std::string>> backend;
};

struct SolveResult {
  SolveStatus status = SolveStatus::kInvalidProblem;
  std::string message;  // what happened, in words
  Vector x;
  double objective = 0.0;
  Vector g;                 // constraint values at x
  Vector lambda;            // constraint multipliers (L = f + lambda^T g)
  Vector z_lower, z_upper;  // bound multipliers (>= 0)
  int iterations = 0;
  double wall_time = 0.0;  // seconds
  double constraint_violation = 0.0;
  double kkt_residual = 0.0;  // inf-norm of grad f + J^T lambda - z_l + z_u
  // Solver-specific counters (QP iterations, active-set changes, ...).
  std::map<std::string, double> counters;
};

class Solver {
 public:
  virtual ~Solver() = default;
  virtual std::string_view name() const = 0;
  virtual const SolverOptions& options() const = 0;
  // Solves `problem`; with StartPoint::kPrimal / kPrimalDual, `result` holds the start on
  // entry (a receding-horizon loop shifts it in place). Never throws for a failed solve:
  // the status and message say what happened.
  virtual void solve(nlp::Problem& problem, SolveResult& result,
                     StartPoint start = StartPoint::kProblemInitial) = 0;

  SolveResult solve(nlp::Problem& problem) {
    SolveResult r;
    solve(problem, r, StartPoint::kProblemInitial);
    return r;
  }
};

// Creates a solver by name: "ipopt" or "gpsqp". Throws std::invalid_argument for an
// unknown name, listing the known ones.
std::unique_ptr<Solver> make_solver(std::string_view name, const SolverOptions& options = {});
std::vector<std::string> solver_names();

// Fills result.g, objective, constraint_violation and kkt_residual from x and the
// multipliers (the multipliers must be sized; zero vectors are fine).
void evaluate_result(nlp::Problem& problem, SolveResult& result);

// Wall-clock helper.
class Stopwatch {
 public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_;
};

}  // namespace ppfc::solvers
