// gpsqp: real-time iterations (docs/gpsqp.md section 14). The preparation does what the
// measurement cannot change, or changes only through H: the derivatives at the shifted
// guess, the Hessian model and its Cholesky factor. The feedback re-evaluates what the
// new parameters do change, the gradient and the constraint values at the same point,
// and solves one QP on the prepared factor; its full step is the iterate (no line search:
// on the feasible path x + d satisfies the linear constraints of the new parameters).
#include "real_time.hpp"

#include <algorithm>
#include <exception>
#include <string>

#include "ppfc/solvers/gpsqp.hpp"

namespace ppfc::solvers {

namespace gpsqp {

namespace {
using Timer = PhaseTimers::Scope;
}  // namespace

void RealTimeIteration::setup(const nlp::ProblemStructure& s, nlp::HessianMode mode,
                              const GpsqpOptions& o) {
  nlp::validate_structure(s);
  model.setup(s, mode, false, o, /*structured=*/false);
  const Index n = model.num_variables();
  const Index m = model.num_constraints();
  point.resize(n, m, s.jacobian.nnz());
  multipliers.resize(n, m);
  qp_multipliers.resize(n, m);
  guess.reserve(n + m);
  step.setZero(n);
  hessian_step.setZero(n);
  strategy.setup(model.qp);
  last_shift = 0.0;
}

// The settings of GpsqpSolver's QPs; no time budget (one QP, capped by its iterations).
void RealTimeIteration::configure(const GpsqpOptions& o) {
  const int size = static_cast<int>(model.num_variables() + model.num_constraints());
  qp_settings.max_iterations = o.max_qp_iterations > 0 ? o.max_qp_iterations : 10 * size + 100;
  qp_settings.bland_after = o.bland_after;
  qp_settings.feasibility_tolerance = o.feasibility_tolerance;
  qp_settings.dependency_tolerance = o.dependency_tolerance;
  qp_settings.multiplier_tolerance = o.multiplier_tolerance;
  qp_settings.clock = &clock;
  qp_settings.deadline = 0.0;
  projection_settings = qp_settings;
  projection_settings.max_iterations = 10 * size + 100;
  strategy.configure(qp_settings, projection_settings, o.cauchy_step);
}

// As GpsqpSolver's start: x clamped to the bounds; with multipliers, the active set they
// predict (the QP's starting working set) and the Hessian's multipliers.
void RealTimeIteration::start_point(const nlp::ProblemStructure& s, const SolveResult& result,
                                    StartPoint start, const GpsqpOptions& o) {
  const Index n = model.num_variables();
  const Index m = model.num_constraints();
  guess.clear();
  multipliers.set_zero();
  if (start == StartPoint::kProblemInitial) {
    point.x = s.x_initial;
  } else {
    if (result.x.size() != n) throw nlp::ProblemError("warm start: result.x has the wrong size");
    point.x = result.x;
  }
  if (start == StartPoint::kPrimalDual) read_warm_multipliers(result, n, m, multipliers, guess);
  if (!point.x.allFinite()) throw nlp::ProblemError("the start point is not finite");
  for (Index j = 0; j < n; ++j) point.x[j] = std::clamp(point.x[j], s.x_lower[j], s.x_upper[j]);
  model.factor.set_shift_metric(point.x,
                                o.relative_shift && model.mode() == nlp::HessianMode::kExact);
}

// The derivatives, the Hessian model at (x, lambda) and its factor; the QP's Jacobian.
void RealTimeIteration::build_and_factor(Evaluator& eval, const nlp::ProblemStructure& s,
                                         const GpsqpOptions& o) {
  point.f = eval.objective(point.x);
  eval.gradient(point.x, point.grad);
  if (model.num_constraints() > 0) {
    eval.constraints(point.x, point.g);
    eval.jacobian(point.x, point.jac);
  }
  const bool dense = !model.factor.is_sparse();
  model.evaluate_hessian(eval, point.x, multipliers.lambda, dense);
  {
    Timer t(timers, &nlp::SolveTimers::assembly);
    model.scatter_hessian();
    model.linearize(s, point);
  }
  Timer t(timers, &nlp::SolveTimers::factorization);
  if (model.factor.factor(0.0)) {
    last_shift = 0.0;
  } else {
    last_shift = regularize(model.factor, last_shift, o,
                            "the QP Hessian could not be made positive definite", counters);
  }
}

void RealTimeIteration::finish(SolveResult& result, SolveStatus status, const char* message) {
  result.status = status;
  if (result.message.capacity() < 128) result.message.reserve(128);
  result.message = message;
  result.wall_time = clock.seconds();
  result.counters = counters;
  result.timers = timers.timers();
}

void RealTimeIteration::prepare(nlp::Problem& problem, const SolverOptions& so,
                                const GpsqpOptions& o, SolveResult& result, StartPoint start) {
  clock = Stopwatch();
  counters = {};
  timers.reset();
  prepared = false;
  const nlp::ProblemStructure& s = problem.structure();
  const nlp::HessianMode mode = resolve_hessian(so.hessian, s);
  if (mode == nlp::HessianMode::kNone) {
    throw Failure{SolveStatus::kInvalidOption,
                  "gpsqp: real-time iterations need an exact or Gauss-Newton Hessian (the "
                  "problem offers neither, or hessian = quasi_newton)"};
  }
  if (!model.same_structure(s, mode, false, o.linear_solver)) setup(s, mode, o);
  const long factorizations = model.factor.factorizations();
  configure(o);
  start_point(s, result, start, o);
  Evaluator eval(problem, counters, timers);
  build_and_factor(eval, s, o);
  counters.factorizations = static_cast<int>(model.factor.factorizations() - factorizations);
  counters.sparse_linear_algebra = model.factor.is_sparse() ? 1 : 0;
  counters.constraint_blocks = static_cast<int>(strategy.num_blocks());
  prepared = true;
  warm = start == StartPoint::kPrimalDual;
  result.iterations = 0;
  finish(result, SolveStatus::kMaxIterations, "real-time iteration: prepared");
}

void RealTimeIteration::feedback(nlp::Problem& problem, SolveResult& result) {
  clock = Stopwatch();
  counters = {};
  timers.reset();
  const nlp::ProblemStructure& s = problem.structure();
  if (!prepared || s.num_variables != model.num_variables() ||
      s.num_constraints != model.num_constraints()) {
    throw Failure{SolveStatus::kInvalidProblem,
                  "gpsqp: feedback without a preparation of this problem"};
  }
  prepared = false;  // one feedback per preparation: the factor is of this point only
  Evaluator eval(problem, counters, timers);
  // The new parameters: the gradient and the constraint values at the same x.
  point.f = eval.objective(point.x);
  eval.gradient(point.x, point.grad);
  if (model.num_constraints() > 0) eval.constraints(point.x, point.g);
  {
    Timer t(timers, &nlp::SolveTimers::assembly);
    model.linearize(s, point);
  }
  QpStatus st;
  {
    Timer t(timers, &nlp::SolveTimers::qp);
    // A primal-dual start predicts its active set, an empty one too: no Cauchy step
    // (it would only re-find that set, at the price of a projection in the latency).
    st = strategy.solve(model.qp, QpStart{guess, warm || guess.size > 0, true}, step, counters);
  }
  if (st == QpStatus::kInfeasible) {
    return finish(result, SolveStatus::kInfeasible,
                  "real-time iteration: the linearised constraints are inconsistent");
  }
  if (st == QpStatus::kNumerical) {
    return finish(result, SolveStatus::kNumericalFailure,
                  "real-time iteration: the QP method broke down (dependent working set)");
  }
  const Vector& y = strategy.multipliers();
  const Index n = model.num_variables();
  for (Index j = 0; j < n; ++j) {
    qp_multipliers.z_lower[j] = std::max(0.0, y[j]);
    qp_multipliers.z_upper[j] = std::max(0.0, -y[j]);
  }
  for (Index r = 0; r < model.num_constraints(); ++r) qp_multipliers.lambda[r] = -y[n + r];
  write_result(s, result);
  result.iterations = 1;
  finish(result, SolveStatus::kMaxIterations, "real-time iteration: one SQP step");
}

// x + d (clamped: the QP's bounds are the variables'), the QP's multipliers, and the
// values the linearisation predicts there: g + J d and f + c'd + d'Hd / 2 (the point is
// evaluated by the next preparation, not in the latency).
void RealTimeIteration::write_result(const nlp::ProblemStructure& s, SolveResult& result) {
  const Index n = model.num_variables();
  const Index m = model.num_constraints();
  result.x.resize(n);
  for (Index j = 0; j < n; ++j)
    result.x[j] = std::clamp(point.x[j] + step[j], s.x_lower[j], s.x_upper[j]);
  result.g.resize(m);
  for (Index r = 0; r < m; ++r) result.g[r] = point.g[r] + model.qp.a.dot(r, step.data());
  model.qp.metric.multiply(step.data(), hessian_step.data());
  result.objective = point.f + point.grad.dot(step) + 0.5 * step.dot(hessian_step);
  result.lambda = qp_multipliers.lambda;
  result.z_lower = qp_multipliers.z_lower;
  result.z_upper = qp_multipliers.z_upper;
  result.constraint_violation = ConvergenceTest::violation_inf(s, result.x, result.g);
  // Stationarity at the linearisation point with the QP's multipliers: to first order
  // |H d|, how far this iterate is from a KKT point.
  model.stationarity(point.grad, point.jac, qp_multipliers.lambda, qp_multipliers.z_lower,
                     qp_multipliers.z_upper, hessian_step);
  result.kkt_residual = hessian_step.lpNorm<Eigen::Infinity>();
}

}  // namespace gpsqp

// --- GpsqpSolver's real-time interface -------------------------------------------------------

void GpsqpSolver::RealTimeDeleter::operator()(gpsqp::RealTimeIteration* p) const {
  delete p;
}

namespace {

template <class F>
void guarded(SolveResult& result, F&& f) {
  try {
    f();
  } catch (const gpsqp::Failure& fl) {
    result.status = fl.status;
    result.message = fl.message;
  } catch (const nlp::EvaluationError& e) {
    result.status = SolveStatus::kEvaluationError;
    result.message = std::string("gpsqp: ") + e.what();
  } catch (const nlp::ProblemError& e) {
    result.status = SolveStatus::kInvalidProblem;
    result.message = std::string("gpsqp: ") + e.what();
  } catch (const std::exception& e) {
    result.status = SolveStatus::kNumericalFailure;
    result.message = std::string("gpsqp: ") + e.what();
  }
}

}  // namespace

void GpsqpSolver::prepare(nlp::Problem& problem, SolveResult& result, StartPoint start) {
  if (!option_error_.empty()) {
    result.status = SolveStatus::kInvalidOption;
    result.message = option_error_;
    return;
  }
  if (!real_time_) real_time_.reset(new gpsqp::RealTimeIteration());
  guarded(result, [&] { real_time_->prepare(problem, options_, extra_, result, start); });
}

void GpsqpSolver::feedback(nlp::Problem& problem, SolveResult& result) {
  if (!real_time_) {
    result.status = SolveStatus::kInvalidProblem;
    result.message = "gpsqp: feedback without a preparation";
    return;
  }
  guarded(result, [&] { real_time_->feedback(problem, result); });
}

}  // namespace ppfc::solvers
