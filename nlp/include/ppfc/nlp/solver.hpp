#pragma once
// The solver contract: what every NLP backend offers and returns. It lives in nlp/ (as
// ifopt's core does) so that problems, controllers and users depend on the contract
// only; each backend (ppfc::ipopt, ppfc::gpsqp) is its own library that registers a
// factory under its name, so make_solver works with whichever backends are linked.
// A solver is created once (by name, with options) and re-used: receding-horizon
// control re-solves the same problem structure every period, warm-started from the
// previous result.
#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "ppfc/nlp/problem.hpp"
#include "ppfc/nlp/types.hpp"

namespace ppfc::nlp {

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
HessianMode resolve_hessian(HessianChoice choice, const ProblemStructure& s);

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
  // Where the log goes when print_level > 0: every piece of text a backend prints (Ipopt's
  // journal, gpsqp's iteration lines) is passed here; unset: stdout.
  std::function<void(std::string_view text)> log;
  // Backend-specific options by name ("mu_strategy" -> "adaptive", ...). Unknown names
  // or values make the solve return kInvalidOption with a message.
  std::map<std::string, std::variant<int, double, std::string>> backend;
};

// What a solve did, typed (acados-style statistics). Every backend sets the fields that
// apply to it and leaves the others at zero; for_each lists them by name for logs,
// summaries and benchmark counters.
struct SolveCounters {
  int qp_solves = 0;                 // QP subproblems solved (gpsqp)
  int qp_iterations = 0;             // active-set / projection iterations over all QPs
  int active_set_changes = 0;        // constraints added to or dropped from working sets
  int cauchy_steps = 0;              // projected-gradient steps before the active set
  int elastic_qps = 0;               // QPs relaxed because the linearisation was inconsistent
  int projections = 0;               // Euclidean projections onto the linear constraints
  int regularizations = 0;           // Hessian shifts to make the QP model convex
  int convexifications = 0;          // augmented-Lagrangian convexifications
  int line_search_backtracks = 0;    // step reductions of the globalisation
  int second_order_corrections = 0;  // SOC trial steps
  int factorizations = 0;            // KKT / reduced-Hessian factorisations
  int eliminated_equalities = 0;     // linear equality rows removed by null-space elimination
  int constraint_blocks = 0;         // independent blocks of the constraint Jacobian
  int sparse_linear_algebra = 0;     // 1: the sparse (CHOLMOD) path was used
  int function_evaluations = 0;      // objective + constraint evaluations
  int derivative_evaluations = 0;    // gradient + Jacobian + Hessian evaluations

  // Adds the counts of `other` (a later solve); the three structural fields
  // (eliminated_equalities, constraint_blocks, sparse_linear_algebra) describe a solve's
  // structure, not events, and are taken from `other`.
  void add(const SolveCounters& other) {
    for_each_field([&](const char*, int SolveCounters::*field, bool structural) {
      this->*field = structural ? other.*field : this->*field + other.*field;
    });
  }
  // f(name, value, structural) for every field, in declaration order.
  template <class F>
  void for_each(F&& f) const {
    for_each_field([&](const char* name, int SolveCounters::*field, bool structural) {
      f(name, this->*field, structural);
    });
  }
  template <class F>
  static void for_each_field(F&& f) {
    f("qp_solves", &SolveCounters::qp_solves, false);
    f("qp_iterations", &SolveCounters::qp_iterations, false);
    f("active_set_changes", &SolveCounters::active_set_changes, false);
    f("cauchy_steps", &SolveCounters::cauchy_steps, false);
    f("elastic_qps", &SolveCounters::elastic_qps, false);
    f("projections", &SolveCounters::projections, false);
    f("regularizations", &SolveCounters::regularizations, false);
    f("convexifications", &SolveCounters::convexifications, false);
    f("line_search_backtracks", &SolveCounters::line_search_backtracks, false);
    f("second_order_corrections", &SolveCounters::second_order_corrections, false);
    f("factorizations", &SolveCounters::factorizations, false);
    f("eliminated_equalities", &SolveCounters::eliminated_equalities, true);
    f("constraint_blocks", &SolveCounters::constraint_blocks, true);
    f("sparse_linear_algebra", &SolveCounters::sparse_linear_algebra, true);
    f("function_evaluations", &SolveCounters::function_evaluations, false);
    f("derivative_evaluations", &SolveCounters::derivative_evaluations, false);
  }
};

// Wall time by phase [s] (the split acados reports). The phases need not add up to
// SolveResult::wall_time: what no phase claims is bookkeeping.
struct SolveTimers {
  double evaluation = 0.0;     // problem callbacks (objective, constraints, derivatives)
  double assembly = 0.0;       // building the QP / KKT model from the evaluations
  double factorization = 0.0;  // factorising the Hessian or KKT matrix
  double qp = 0.0;             // solving the QP subproblems (without their factorisations)
  double line_search = 0.0;    // globalisation: merit evaluations, backtracking, SOC

  void add(const SolveTimers& other) {
    evaluation += other.evaluation;
    assembly += other.assembly;
    factorization += other.factorization;
    qp += other.qp;
    line_search += other.line_search;
  }
  template <class F>
  void for_each(F&& f) const {
    f("evaluation", evaluation);
    f("assembly", assembly);
    f("factorization", factorization);
    f("qp", qp);
    f("line_search", line_search);
  }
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
  double wall_time = 0.0;                    // seconds
  double constraint_violation = 0.0;         // largest absolute bound or row violation
  double constraint_violation_scaled = 0.0;  // rows scaled by their Jacobian (problem.hpp)
  double kkt_residual = 0.0;                 // inf-norm of grad f + J^T lambda - z_l + z_u
  SolveCounters counters;  // what the solve did (backends fill what applies to them)
  SolveTimers timers;      // where its wall time went
};

class Solver {
 public:
  virtual ~Solver() = default;
  virtual std::string_view name() const = 0;
  virtual const SolverOptions& options() const = 0;
  // Solves `problem`; with StartPoint::kPrimal / kPrimalDual, `result` holds the start on
  // entry (a receding-horizon loop shifts it in place). Never throws for a failed solve:
  // the status and message say what happened.
  virtual void solve(Problem& problem, SolveResult& result,
                     StartPoint start = StartPoint::kProblemInitial) = 0;
  // What the backend refused of its options (SolverOptions::backend and the common
  // ones), "" if it accepted them all. A solver with refused options returns
  // kInvalidOption with this text from every solve, so a program can refuse its input
  // up front instead (the scenario reader does: solver.backend).
  virtual std::string option_problems() const { return {}; }

  // Real-time iterations (Diehl, Bock and Schloeder 2005; docs/gpsqp.md section 14): one
  // SQP iteration per control period, split at the measurement. prepare() builds and
  // factors the QP model at result.x (the shifted guess; `start` as for solve) with the
  // problem's parameters as they are (the predicted state), before the measurement
  // arrives. feedback() then evaluates the gradient and the constraint values at the same
  // x with the problem's new parameters (the measured state), solves one QP on the
  // prepared model and writes the full step's iterate into `result` (status
  // kMaxIterations: one iteration, usable). The problem's structure must not change in
  // between. A backend without them returns kInvalidOption from both.
  virtual bool offers_real_time_iterations() const { return false; }
  virtual void prepare(Problem& problem, SolveResult& result, StartPoint start);
  virtual void feedback(Problem& problem, SolveResult& result);

  SolveResult solve(Problem& problem) {
    SolveResult r;
    solve(problem, r, StartPoint::kProblemInitial);
    return r;
  }
};

// The backend registry. A backend library registers its factory from a static
// initialiser (and makes its consumers keep that object when linking statically, see
// solvers/CMakeLists.txt), so make_solver knows exactly the backends that are linked.
using SolverFactory = std::unique_ptr<Solver> (*)(const SolverOptions& options);
// Returns true; throws std::logic_error if `name` is taken by another factory.
bool register_solver(std::string_view name, SolverFactory factory);
// Creates a solver by name ("ipopt", "gpsqp", ...). Throws std::invalid_argument for an
// unknown name, listing the registered ones.
std::unique_ptr<Solver> make_solver(std::string_view name, const SolverOptions& options = {});
// The registered backends' names, sorted.
std::vector<std::string> solver_names();

// Fills result.g, objective, constraint_violation and kkt_residual from x and the
// multipliers (the multipliers must be sized; zero vectors are fine).
void evaluate_result(Problem& problem, SolveResult& result);

// Writes printf-formatted text to options.log, or to stdout when it is unset (how the
// backends print their logs; longer texts are cut at 1023 characters).
void log_printf(const SolverOptions& options, const char* format, ...)
    __attribute__((format(printf, 2, 3)));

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

}  // namespace ppfc::nlp
