// gpsqp: the SQP algorithm (docs/gpsqp.md). Each iteration: the QP model at x (QpModel,
// EqualityReduction), made strictly convex, the QP step (QpStrategy, or the ElasticQp
// when the linearisation is inconsistent), the line search (Globalization), the
// derivatives at the new point with the Hessian update (HessianUpdate) and the
// convergence test (ConvergenceTest). This file: setup, those phases and the solve;
// the loop over them is in sqp_iterate.cpp, the shared state in gpsqp_impl.hpp.
#include "ppfc/solvers/gpsqp.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <stdexcept>
#include <string>

#include "gpsqp_impl.hpp"

namespace ppfc::solvers {

namespace gpsqp {
void check_options(const SolverOptions& so, const GpsqpOptions& o);
}  // namespace gpsqp

// --- setup -------------------------------------------------------------------------------

void GpsqpSolver::Impl::setup(const nlp::ProblemStructure& s, const nlp::StageStructure* stages,
                              nlp::HessianMode mode, bool quasi_newton) {
  structured = use_structured(stages, s, mode, quasi_newton, *o);
  model.setup(s, mode, quasi_newton, *o, structured);
  const Index n = model.num_variables();
  const Index m = model.num_constraints();
  current.resize(n, m, s.jacobian.nnz());
  trial.resize(n, m, s.jacobian.nnz());
  multipliers.resize(n, m);
  qp_multipliers.resize(n, m);
  stationarity_work.setZero(n);
  step.setZero(n);
  zero.setZero(n);
  guess.reserve(n + m);
  reduced_guess.reserve(n + m);
  const bool secant =
      o->gauss_newton_secant && !quasi_newton && mode == nlp::HessianMode::kGaussNewton;
  hessian_update.setup(n, quasi_newton, secant, model.factor.is_sparse());
  full_strategy.setup(model.qp);
  full_gp.setup(model.qp);
  if (structured) stagewise.setup_stages(*stages, s, model);
  if (structured) stagewise.setup(model.qp);
  elastic_qp.setup(model, *o);
  globalization.setup(n, m);
  convergence.setup(n);
  last_shift = 0.0;
}

void GpsqpSolver::Impl::configure(Index n, Index m) {
  qp_settings.max_iterations =
      o->max_qp_iterations > 0 ? o->max_qp_iterations : 10 * static_cast<int>(n + m) + 100;
  qp_settings.bland_after = o->bland_after;
  qp_settings.feasibility_tolerance = o->feasibility_tolerance;
  qp_settings.dependency_tolerance = o->dependency_tolerance;
  qp_settings.multiplier_tolerance = o->multiplier_tolerance;
  qp_settings.clock = &clock;
  qp_settings.deadline = so->time_budget;
  projection_settings = qp_settings;
  projection_settings.max_iterations = 10 * static_cast<int>(n + m) + 100;
  projection_settings.deadline = 0.0;
  full_strategy.configure(qp_settings, projection_settings, o->cauchy_step);
  reduced_strategy.configure(qp_settings, projection_settings, o->cauchy_step);
  full_gp.configure(qp_settings, projection_settings, o->cauchy_step);
  reduced_gp.configure(qp_settings, projection_settings, o->cauchy_step);
  stagewise.configure(qp_settings, projection_settings, o->cauchy_step);
  hessian_update.set_damping(o->bfgs_damping);
}

// x from the problem or the result (clamped to the bounds); with a primal-dual start, the
// multipliers and the active set they predict.
void GpsqpSolver::Impl::start_point(const nlp::ProblemStructure& s, const SolveResult& result,
                                    StartPoint start) {
  const Index n = model.num_variables();
  const Index m = model.num_constraints();
  last_shift = 0.0;
  hessian_update.restart_bfgs(start == StartPoint::kPrimalDual);
  guess.clear();
  multipliers.set_zero();
  Vector& x = current.x;
  if (start == StartPoint::kProblemInitial) {
    x = s.x_initial;
  } else {
    if (result.x.size() != n) throw nlp::ProblemError("warm start: result.x has the wrong size");
    x = result.x;
    if (start == StartPoint::kPrimalDual) read_warm_multipliers(result, n, m, multipliers, guess);
  }
  if (!x.allFinite()) throw nlp::ProblemError("the start point is not finite");
  for (Index j = 0; j < n; ++j) x[j] = std::clamp(x[j], s.x_lower[j], s.x_upper[j]);
  // Exact Hessians only: Gauss-Newton and BFGS matrices need a shift only when singular.
  model.factor.set_shift_metric(
      x, o->relative_shift && model.mode() == nlp::HessianMode::kExact && !model.quasi_newton());
}

void GpsqpSolver::Impl::evaluate_all(const Iterate& at_x, Iterate& out) {
  out.f = eval->objective(at_x.x);
  eval->gradient(at_x.x, out.grad);
  if (model.num_constraints() > 0) {
    eval->constraints(at_x.x, out.g);
    eval->jacobian(at_x.x, out.jac);
  }
}

// Feasible path: an infeasible start is projected onto the linear feasible set first.
bool GpsqpSolver::Impl::project_start(const nlp::ProblemStructure& s) {
  const Index n = model.num_variables();
  {
    Timer t(timers, &nlp::SolveTimers::assembly);
    model.linearize(s, current);
  }
  {
    Timer t(timers, &nlp::SolveTimers::qp);
    if (!full_strategy.project(model.qp, step, counters)) return false;
  }
  current.x += step;
  for (Index j = 0; j < n; ++j) current.x[j] = std::clamp(current.x[j], s.x_lower[j], s.x_upper[j]);
  current.f = eval->objective(current.x);
  eval->gradient(current.x, current.grad);
  eval->constraints(current.x, current.g);
  eval->jacobian(current.x, current.jac);
  return true;
}

void GpsqpSolver::Impl::start_reduction(const nlp::ProblemStructure& s) {
  Timer t(timers, &nlp::SolveTimers::assembly);
  reducing = !structured && reduction.update(s, model, current.jac, *o);
  if (reduction.rebuilt()) {
    reduced_strategy.setup(reduction.qp);
    reduced_gp.setup(reduction.qp);
  }
  counters.eliminated_equalities = reducing ? static_cast<int>(reduction.eliminated()) : 0;
  const Index n = model.num_variables();
  hessian_update.restart_secant(reducing ? reduction.reduced_dim()
                                         : (model.factor.is_sparse() ? 0 : n));
}

// --- one SQP iteration's phases ------------------------------------------------------------

void GpsqpSolver::Impl::build_model(const nlp::ProblemStructure& s) {
  if (model.quasi_newton()) {
    Timer t(timers, &nlp::SolveTimers::assembly);
    model.factor.dense() = hessian_update.bfgs();
  } else {
    const bool dense = !reducing && !model.factor.is_sparse();
    model.evaluate_hessian(*eval, current.x, multipliers.lambda, dense);
    Timer t(timers, &nlp::SolveTimers::assembly);
    if (reducing) {
      reduction.reduce_hessian(model);
      hessian_update.apply_secant_reduced(reduction.factor.dense(), reduction);
    } else {
      model.scatter_hessian();
      if (dense) hessian_update.apply_secant(model.factor.dense());
    }
  }
  Timer t(timers, &nlp::SolveTimers::assembly);
  model.linearize(s, current);
  if (reducing) reduction.reduce_qp(model, current.grad);
}

// Strictly convex: H itself, H without the secant correction, the convexified H (exact
// Hessians on the full space), or H + shift I. Gauss-Newton (and BFGS) matrices are
// positive semidefinite by construction: a failed factor means singular, not indefinite,
// and a small shift is the right repair.
bool GpsqpSolver::Impl::factor_model(bool allow_convexification) {
  if (structured) return false;  // factored stage by stage inside the QP
  Timer t(timers, &nlp::SolveTimers::factorization);
  SpdFactor& f = reducing ? reduction.factor : model.factor;
  indefinite_model = false;
  if (f.factor(0.0)) {
    last_shift = 0.0;
    return false;
  }
  indefinite_model = true;
  // H_GN + S is not positive definite: forget S and use the Gauss-Newton matrix.
  if (hessian_update.drop_secant(f.dense()) && f.factor(0.0)) {
    last_shift = 0.0;
    return false;
  }
  if (allow_convexification && !reducing && model.mode() == nlp::HessianMode::kExact &&
      !model.quasi_newton() && (guess.size > 0 || model.num_constraints() > 0) &&
      model.convexify(guess, counters)) {
    last_shift = 0.0;
    return true;
  }
  last_shift =
      regularize(f, last_shift, *o,
                 reducing ? "the reduced QP Hessian could not be made positive definite"
                          : "the QP Hessian could not be made positive definite",
                 counters, model.mode() == nlp::HessianMode::kExact && !model.quasi_newton());
  return false;
}

QpStatus GpsqpSolver::Impl::solve_qp(bool allow_cauchy) {
  Timer t(timers, &nlp::SolveTimers::qp);
  const QpStart start{reducing ? reduced_guess : guess, guess.size > 0, allow_cauchy};
  if (!reducing) {
    QpStrategy& full = structured ? static_cast<QpStrategy&>(stagewise) : full_qp();
    const QpStatus st = full.solve(model.qp, start, step, counters);
    if (st == QpStatus::kInfeasible) return st;
    take_full_multipliers(full.multipliers(), model.num_variables());
    remember_active_set(full);
    return st;
  }
  // In the null space of the equalities: the guess in the reduced ids (without the
  // eliminated equalities), the step and multipliers back in the full space.
  reduced_guess.clear();
  for (Index c = 0; c < guess.size; ++c) {
    const Index id = reduction.reduced_id(guess.ids[uz(c)]);
    if (id >= 0) reduced_guess.push(id, guess.sigmas[uz(c)]);
  }
  QpStrategy& rq = reduced_qp();
  const QpStatus st = rq.solve(reduction.qp, start, reduction.step, counters);
  if (st == QpStatus::kInfeasible) return st;
  reduction.expand(model, current.grad, rq.multipliers(), step, qp_multipliers);
  guess.clear();
  for (Index pos = 0; pos < rq.num_active(); ++pos) {
    guess.push(reduction.original_id(rq.active_id(pos)), rq.active_sigma(pos));
  }
  return st;
}

LineSearchResult GpsqpSolver::Impl::line_search(const nlp::ProblemStructure& s, bool elastic) {
  Timer t(timers, &nlp::SolveTimers::line_search);
  return globalization.search(*eval, s, model, current, trial, step, qp_multipliers.lambda, elastic,
                              *this, counters, *so);
}

QpStatus GpsqpSolver::Impl::solve_elastic(double rho) {
  Timer t(timers, &nlp::SolveTimers::qp);
  const QpStatus st = elastic_qp.solve(model, current.jac, rho, qp_settings, *o, step, counters);
  take_full_multipliers(elastic_qp.multipliers(), elastic_qp.dim());
  remember_working_set(elastic_qp.working_set(), elastic_qp.dim());
  return st;
}

// The SOC QP's multipliers are discarded: the main step's are kept in qp_multipliers.
QpStatus GpsqpSolver::Impl::solve_correction() {
  multipliers.swap(qp_multipliers);
  const QpStatus st = solve_qp(false);
  multipliers.swap(qp_multipliers);
  return st;
}

void GpsqpSolver::Impl::take_full_multipliers(const Vector& y, Index dim) {
  for (Index j = 0; j < model.num_variables(); ++j) {
    qp_multipliers.z_lower[j] = std::max(0.0, y[j]);
    qp_multipliers.z_upper[j] = std::max(0.0, -y[j]);
  }
  for (Index r = 0; r < model.num_constraints(); ++r) qp_multipliers.lambda[r] = -y[dim + r];
}

void GpsqpSolver::Impl::remember_active_set(const QpStrategy& strategy) {
  guess.clear();
  for (Index pos = 0; pos < strategy.num_active(); ++pos) {
    guess.push(strategy.active_id(pos), strategy.active_sigma(pos));
  }
}

// Ids of a QP with `dim` variables (the first n those of d) in the full QP's ids.
void GpsqpSolver::Impl::remember_working_set(const WorkingSet& w, Index dim) {
  const Index n = model.num_variables();
  guess.clear();
  for (Index pos = 0; pos < w.size(); ++pos) {
    const Index id = w.id(pos);
    Index mapped = -1;
    if (id < n) {
      mapped = id;
    } else if (id >= dim) {
      mapped = n + (id - dim);
    }
    if (mapped >= 0) guess.push(mapped, w.sigma(pos));  // else an elastic slack bound
  }
}

// --- the solver ----------------------------------------------------------------------------

GpsqpSolver::GpsqpSolver(const SolverOptions& options, const GpsqpOptions& extra)
    : options_(options), extra_(extra), impl_(std::make_unique<Impl>()) {
  try {
    check_options(options_, extra_);
  } catch (const std::exception& e) {
    option_error_ = e.what();
  }
}

GpsqpSolver::~GpsqpSolver() = default;

namespace {

void fail(SolveResult& result, SolveStatus status, const std::string& message,
          const Stopwatch& clock) {
  result.status = status;
  result.message = message;
  result.wall_time = clock.seconds();
}

}  // namespace

void GpsqpSolver::solve(nlp::Problem& problem, SolveResult& result, StartPoint start) {
  Impl& im = *impl_;
  im.clock = Stopwatch();
  im.o = &extra_;
  im.so = &options_;
  im.counters = {};
  im.timers.reset();
  im.factorizations_before = im.total_factorizations();
  result.iterations = 0;
  Evaluator eval(problem, im.counters, im.timers);
  im.eval = &eval;
  auto finish = [&](SolveStatus st, const char* msg) {
    result.status = st;
    // Capacity for every message of this backend, so that re-solves never allocate.
    if (result.message.capacity() < 128) result.message.reserve(128);
    result.message = msg;
    result.wall_time = im.clock.seconds();
    im.counters.factorizations =
        static_cast<int>(im.total_factorizations() - im.factorizations_before);
    result.counters = im.counters;
    result.timers = im.timers.timers();
  };
  if (!option_error_.empty())
    return fail(result, SolveStatus::kInvalidOption, option_error_, im.clock);
  try {
    const nlp::ProblemStructure& s = problem.structure();
    nlp::HessianMode mode;
    try {
      mode = resolve_hessian(options_.hessian, s);
    } catch (const nlp::ProblemError& e) {
      return fail(result, SolveStatus::kInvalidOption, std::string("gpsqp: ") + e.what(), im.clock);
    }
    const bool qn = mode == nlp::HessianMode::kNone;
    if (qn && extra_.linear_solver == GpsqpOptions::LinearSolver::kSparse) {
      return fail(result, SolveStatus::kInvalidOption,
                  "gpsqp: the quasi-Newton (BFGS) matrix is dense; linear_solver=sparse "
                  "needs an exact or Gauss-Newton Hessian",
                  im.clock);
    }
    if (!im.model.same_structure(s, mode, qn, extra_.linear_solver)) {
      nlp::validate_structure(s);
      im.setup(s, problem.stage_structure(), mode, qn);
      im.factorizations_before = im.total_factorizations();
    } else {
      check_bounds(s);  // bounds may have changed since the last solve
    }
    const Index n = im.model.num_variables();
    const Index m = im.model.num_constraints();
    im.counters.sparse_linear_algebra = im.structured ? 2 : (im.model.factor.is_sparse() ? 1 : 0);
    im.counters.constraint_blocks = static_cast<int>(im.full_strategy.num_blocks());
    im.configure(n, m);
    im.start_point(s, result, start);
    im.evaluate_all(im.current, im.current);
    if (im.model.all_linear() && m > 0 &&
        ConvergenceTest::violation_inf(s, im.current.x, im.current.g) >
            std::max(extra_.feasibility_tolerance, 0.0) &&
        !im.project_start(s)) {
      result.x = im.current.x;
      result.lambda.setZero(m);
      result.z_lower.setZero(n);
      result.z_upper.setZero(n);
      result.g = im.current.g;
      result.objective = im.current.f;
      result.constraint_violation = ConvergenceTest::violation_inf(s, im.current.x, im.current.g);
      result.constraint_violation_scaled =
          nlp::scaled_constraint_violation(s, im.current.x, im.current.g, im.current.jac);
      result.kkt_residual = 0.0;
      return finish(SolveStatus::kInfeasible, "the linear constraints are inconsistent");
    }
    im.start_reduction(s);

    SolveStatus status = SolveStatus::kMaxIterations;
    const char* message = "iteration limit reached";
    double kkt = -1.0;  // < 0: no convergence test ran
    im.iterate(s, result, status, message, kkt);
    // Result at x.
    result.x = im.current.x;
    result.objective = im.current.f;
    result.g = im.current.g;
    result.lambda = im.multipliers.lambda;
    result.z_lower = im.multipliers.z_lower;
    result.z_upper = im.multipliers.z_upper;
    result.constraint_violation = ConvergenceTest::violation_inf(s, im.current.x, im.current.g);
    result.constraint_violation_scaled =
        nlp::scaled_constraint_violation(s, im.current.x, im.current.g, im.current.jac);
    if (kkt < 0.0) kkt = im.convergence.dual_infeasibility(im.model, im.current, im.multipliers);
    result.kkt_residual = kkt;
    finish(status, message);
  } catch (const Failure& fl) {
    finish(fl.status, fl.message);
  } catch (const nlp::EvaluationError& e) {
    fail(result, SolveStatus::kEvaluationError, std::string("gpsqp: ") + e.what(), im.clock);
  } catch (const nlp::ProblemError& e) {
    im.model.invalidate();
    fail(result, SolveStatus::kInvalidProblem, std::string("gpsqp: ") + e.what(), im.clock);
  } catch (const std::exception& e) {
    im.model.invalidate();
    fail(result, SolveStatus::kNumericalFailure, std::string("gpsqp: ") + e.what(), im.clock);
  } catch (...) {
    im.model.invalidate();
    fail(result, SolveStatus::kNumericalFailure, "gpsqp: unknown exception", im.clock);
  }
}

std::unique_ptr<Solver> make_gpsqp_solver(const SolverOptions& options) {
  GpsqpOptions extra;
  std::string error;
  try {
    extra = parse_gpsqp_options(options);
  } catch (const std::invalid_argument& e) {
    error = e.what();
  }
  auto solver = std::make_unique<GpsqpSolver>(options, extra);
  if (!error.empty()) solver->option_error_ = error;
  return solver;
}

}  // namespace ppfc::solvers

// Registration with nlp::make_solver; the symbol is kept by consumers' linkers
// (solvers/CMakeLists.txt).
extern "C" {
extern const bool ppfc_gpsqp_registered;
const bool ppfc_gpsqp_registered =
    ppfc::nlp::register_solver("gpsqp", &ppfc::solvers::make_gpsqp_solver);
}
