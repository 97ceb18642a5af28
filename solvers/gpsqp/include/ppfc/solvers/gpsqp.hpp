#pragma once
// gpsqp: the paper's solver, a sequential quadratic programming method whose QP steps
// are computed by a primal gradient-projection / active-set method (docs/gpsqp.md).
//
//   * At every iterate: a strictly convex QP model with the problem's Hessian (exact or
//     Gauss-Newton, per SolverOptions::hessian) or a damped BFGS matrix, made positive
//     definite (exact Hessians: augmented-Lagrangian convexification on the predicted
//     active set, then a diagonal shift), with the linearised constraints and bounds.
//   * QP: range-space active-set method. The step is the Rosen projection, in the
//     metric of the Hessian, of the Newton step onto the null space of the working
//     set; constraints are added by a ratio test and dropped by the sign of their
//     multipliers; Bland's smallest-index rule after a run of degenerate steps.
//     A projected-gradient (Cauchy) step, through an exact Euclidean projection that
//     decomposes over the independent blocks of the constraint Jacobian, can change
//     many active constraints at once before the active-set refinement.
//   * Problems with only linear constraints are solved on a feasible path (the start
//     is first projected onto the feasible set); general problems use an l1 merit
//     function with a backtracking line search and an elastic QP when the linearised
//     constraints are inconsistent.
//   * Dense Eigen Cholesky for small problems, SuiteSparse CHOLMOD for large sparse
//     ones; all workspaces are sized on the first solve of a structure, re-solves of
//     the same structure allocate nothing.
//
// Options come from two places: SolverOptions (tolerance, max_iterations, time_budget,
// hessian, print_level) and GpsqpOptions below. make_gpsqp_solver / make_solver("gpsqp")
// read GpsqpOptions from SolverOptions::backend by the field names below, e.g.
// backend["linear_solver"] = "sparse", backend["cauchy_step"] = "never",
// backend["sparse_threshold"] = 100. Unknown names or bad values: kInvalidOption.
#include <memory>
#include <string>
#include <vector>

#include "ppfc/nlp/solver.hpp"

namespace ppfc::solvers {

// The backends implement the contract of ppfc/nlp/solver.hpp.
using nlp::HessianChoice;
using nlp::Index;
using nlp::make_solver;
using nlp::Solver;
using nlp::SolveResult;
using nlp::SolverOptions;
using nlp::SolveStatus;
using nlp::StartPoint;
using nlp::Stopwatch;
using nlp::Vector;

struct GpsqpOptions {
  // --- linear algebra -------------------------------------------------------------
  enum class LinearSolver { kAuto, kDense, kSparse, kStructured };
  // "auto": sparse CHOLMOD when num_variables >= sparse_threshold and the Hessian
  // pattern fills at most sparse_max_density of the lower triangle; else dense Eigen LLT.
  // "dense" / "sparse" force a path (the quasi-Newton matrix is dense: with
  // HessianChoice::kQuasiNewton "sparse" is refused, "auto" picks dense).
  LinearSolver linear_solver = LinearSolver::kAuto;
  int sparse_threshold = 300;        // variables
  double sparse_max_density = 0.05;  // nnz(lower triangle) / (n (n + 1) / 2)
  // "structured": the stage-wise KKT factorisation (docs/gpsqp.md section 15) for a
  // problem that declares its stages (nlp/stages.hpp), linearly constrained, with an
  // exact or Gauss-Newton Hessian; "auto" takes it for such a problem from this many
  // stages (0: never). 16: the crossover against the null-space reduction measured on
  // the OCP's sparse formulation (bench_solve OcpHorizon, docs/gpsqp.md 15).
  int structured_min_stages = 16;

  // --- QP (active-set) --------------------------------------------------------------
  // The QP method of the SQP iterations (full and reduced QPs; the structured path and
  // real-time iterations keep the active-set method): "active_set" (primal range-space,
  // warm-started from the previous working set) or "gradient_projection" (the letter's:
  // Nocedal & Wright 16.7 / 18.6, Cauchy point on the projected-gradient arc and subspace
  // minimisation; cold: docs/gpsqp.md section 17).
  enum class QpMethod { kActiveSet, kGradientProjection };
  QpMethod qp_method = QpMethod::kActiveSet;
  // When to take a projected-gradient (Cauchy) step before the active-set iterations:
  // "auto": when the QP starts without a working set from a previous QP or from the
  // multipliers on entry; "always"; "never".
  enum class CauchyStep { kAuto, kAlways, kNever };
  CauchyStep cauchy_step = CauchyStep::kAuto;
  int max_qp_iterations = 0;            // per QP; 0: 10 (n + m) + 100
  int bland_after = 3;                  // consecutive zero-length steps before Bland's rule
  double feasibility_tolerance = 1e-9;  // QP: constraint activity / feasibility (scaled)
  double dependency_tolerance = 1e-10;  // relative norm below which a normal is dependent
  double multiplier_tolerance = 1e-12;  // drop only multipliers more negative than this

  // --- SQP --------------------------------------------------------------------------
  double acceptable_tolerance = 1e-6;  // kAcceptable after acceptable_iterations stalls
  int acceptable_iterations = 10;
  double armijo = 1e-4;          // sufficient-decrease constant of the line search
  double backtrack = 0.5;        // step reduction factor
  double min_step = 1e-12;       // line search gives up below this step length
  double penalty_initial = 1.0;  // l1 merit penalty, raised to 1.1 |lambda|_inf + 1e-6
  // One l1 penalty weight per row, w_i = max(1.1 |lambda_i|, (w_i + 1.1 |lambda_i|) / 2)
  // (Powell 1978), instead of one uniform, never decreasing weight: rows whose multipliers
  // differ by orders of magnitude (badly scaled problems, HS106) no longer let the largest
  // multiplier amplify the curvature of the others in the merit function.
  bool row_penalties = true;
  // Exact Hessians: the diagonal shift is relative to the start point's magnitudes,
  // H + delta diag(1 / max(1, x0_j^2)), instead of H + delta I.
  bool relative_shift = true;
  // Exact Hessians, dense path: at a converged KKT point with a zero multiplier on an
  // active constraint, step along negative curvature of the Lagrangian if there is one
  // (a saddle that the multipliers' signs cannot reveal: HS33), at most this many times
  // per solve; 0: never (docs/gpsqp.md section 16).
  int saddle_escapes = 2;
  double elastic_penalty = 1e4;          // elastic QP: rho = max(elastic_penalty, 10 |lambda|)
  double elastic_regularization = 1e-6;  // eps/2 |s|^2 on the elastic slacks
  bool second_order_correction = true;   // one SOC trial when a full step is rejected
  double regularization_min = 1e-10;     // first shift tried if H is not pos. definite
  double regularization_max = 1e12;      // kNumericalFailure beyond
  double bfgs_damping = 0.2;             // Powell's damping threshold
  // Gauss-Newton Hessians only (dense path): a symmetric rank-one secant correction S,
  // updated from the steps of this solve, is added to the Gauss-Newton matrix, so that
  // the model also sees the residuals' own curvature (Dennis-Gay-Welsch structured
  // secant idea); dropped whenever H + S does not factor. Restarted by every solve.
  bool gauss_newton_secant = true;

  // --- linear equalities ---------------------------------------------------------------
  // On the feasible path (all constraints linear), eliminate the linear equality rows by
  // a variable-reduction null-space basis Z = P [-B^{-1} N; I] (B: basic columns chosen
  // by a fully pivoted LU of the equality Jacobian): the QP runs on the reduced Hessian
  // Z'HZ, which is positive definite whenever H is on the null space, instead of on H,
  // which may be singular (Gauss-Newton Hessian of a multiple-shooting OCP).
  // "auto": whenever the problem has linear equalities, is not quasi-Newton and
  // n - rank >= 1; "never".
  enum class EqualityElimination { kAuto, kNever };
  EqualityElimination equality_elimination = EqualityElimination::kAuto;
};

// Parses SolverOptions::backend into GpsqpOptions; throws std::invalid_argument naming
// the option for an unknown name or a bad value.
GpsqpOptions parse_gpsqp_options(const SolverOptions& options);

// Independent blocks of a constraint Jacobian: the connected components of the
// bipartite graph of rows and variables (an entry (i, j) joins row i and variable j).
struct ConstraintBlocks {
  Index count = 0;
  std::vector<Index> row_block;       // size m
  std::vector<Index> variable_block;  // size n; -1 for variables in no constraint
  std::vector<Index> rows_in_block, variables_in_block;  // sizes, per block
};
ConstraintBlocks find_constraint_blocks(const nlp::SparsityPattern& jacobian);

namespace gpsqp {
class RealTimeIteration;
}  // namespace gpsqp

class GpsqpSolver final : public Solver {
 public:
  explicit GpsqpSolver(const SolverOptions& options = {}, const GpsqpOptions& extra = {});
  ~GpsqpSolver() override;
  std::string_view name() const override { return "gpsqp"; }
  const SolverOptions& options() const override { return options_; }
  const GpsqpOptions& gpsqp_options() const { return extra_; }
  // result.counters: qp_solves, qp_iterations (active-set and projection iterations),
  // active_set_changes, cauchy_steps, elastic_qps, projections, regularizations
  // (diagonal shifts), convexifications, line_search_backtracks,
  // second_order_corrections, factorizations (numeric Cholesky factorisations of the
  // full or reduced QP Hessian; reused factors do not count), eliminated_equalities,
  // constraint_blocks, sparse_linear_algebra (0/1: which path ran),
  // function_evaluations (objective + constraint calls), derivative_evaluations
  // (gradient + Jacobian + Hessian calls).
  // result.timers (steady_clock, exclusive: a nested phase pauses the enclosing one):
  // evaluation (problem callbacks), assembly (Hessian scatter / reduction / secant or
  // BFGS update, linearised constraints, null-space basis), factorization (incl.
  // convexification and shifts), qp (QP and elastic QP solves, start projections),
  // line_search (merit, backtracking, SOC bookkeeping; its evaluations and SOC QP count
  // under evaluation / qp). Both are set unless the solve ends on an option error,
  // an invalid problem, an evaluation error or an exception.
  void solve(nlp::Problem& problem, SolveResult& result, StartPoint start) override;
  using Solver::solve;
  std::string option_problems() const override { return option_error_; }
  // Real-time iterations (nlp/solver.hpp; docs/gpsqp.md section 14): the Gauss-Newton or
  // exact Hessian (not BFGS), on the full space (linear equalities are not eliminated);
  // a feedback after the first preparation of a structure allocates nothing.
  bool offers_real_time_iterations() const override { return true; }
  void prepare(nlp::Problem& problem, SolveResult& result, StartPoint start) override;
  void feedback(nlp::Problem& problem, SolveResult& result) override;

 private:
  friend std::unique_ptr<Solver> make_gpsqp_solver(const SolverOptions& options);
  struct Impl;
  SolverOptions options_;
  GpsqpOptions extra_;
  std::string option_error_;  // non-empty: every solve returns kInvalidOption
  std::unique_ptr<Impl> impl_;
  struct RealTimeDeleter {
    void operator()(gpsqp::RealTimeIteration* p) const;
  };
  std::unique_ptr<gpsqp::RealTimeIteration, RealTimeDeleter> real_time_;  // on first use
};

// Never throws for bad backend options: the solve reports kInvalidOption instead.
std::unique_ptr<Solver> make_gpsqp_solver(const SolverOptions& options = {});

}  // namespace ppfc::solvers
