// gpsqp: the SQP loop (docs/gpsqp.md) — model, convexity, QP step (or the elastic QP),
// line search, acceptance with the Hessian update, convergence test, and the saddle
// escape at a degenerate converged point (section 16).
#include <cmath>

#include "gpsqp_impl.hpp"

namespace ppfc::solvers {

// The trial point becomes the iterate: its derivatives, the Hessian update from the step.
void GpsqpSolver::Impl::accept(double alpha, bool feasible_path) {
  eval->gradient(trial.x, trial.grad);
  if (model.num_constraints() > 0) {
    // Affine constraints have a constant Jacobian: the one from the start is kept.
    if (feasible_path) {
      trial.jac = current.jac;
    } else {
      eval->jacobian(trial.x, trial.jac);
    }
  }
  if (hessian_update.wants_pairs()) {
    Timer t(timers, &nlp::SolveTimers::assembly);
    hessian_update.step() = trial.x - current.x;
    Vector& y = hessian_update.gradient_change();
    if (hessian_update.secant() && feasible_path) {
      y = trial.grad - current.grad;  // the same constant J' lambda cancels
    } else {
      const Vector& lam = qp_multipliers.lambda;
      model.stationarity(trial.grad, trial.jac, lam, zero, zero, y);
      model.stationarity(current.grad, current.jac, lam, zero, zero, stationarity_work);
      y -= stationarity_work;
    }
    hessian_update.record(alpha);
  }
  current.swap(trial);
  multipliers.lambda = qp_multipliers.lambda;
  multipliers.z_lower = qp_multipliers.z_lower;
  multipliers.z_upper = qp_multipliers.z_upper;
}

// The SQP iterations from the current iterate, until a stop.
void GpsqpSolver::Impl::iterate(const nlp::ProblemStructure& s, SolveResult& result,
                                SolveStatus& status, const char*& message, double& kkt) {
  const bool feasible_path = model.all_linear();
  globalization.start(feasible_path, *o);
  convergence.start();
  int escapes = 0;
  for (int iter = 0; iter < so->max_iterations; ++iter) {
    if (so->time_budget > 0.0 && clock.seconds() > so->time_budget) {
      status = SolveStatus::kTimeBudget;
      message = "time budget reached";
      return;
    }
    build_model(s);
    const bool convexified = factor_model(true);
    QpStatus qst = solve_qp(true);
    bool elastic = false;
    if (qst == QpStatus::kInfeasible) {
      if (feasible_path) {
        status = SolveStatus::kInfeasible;
        message = "the linear constraints are inconsistent";
        return;
      }
      qst = solve_elastic(
          std::max(o->elastic_penalty, 10.0 * multipliers.lambda.lpNorm<Eigen::Infinity>()));
      elastic = true;
    }
    if (qst == QpStatus::kNumerical) {
      status = SolveStatus::kNumericalFailure;
      message = "the QP method broke down (dependent working set)";
      return;
    }
    LineSearchResult ls = line_search(s, elastic);
    // The convexified QP's step need not descend when a predicted-active row is inactive
    // (it is pulled towards it; HS66): once, the model again with the diagonal shift.
    if (!ls.accepted && convexified && !elastic) {
      build_model(s);
      factor_model(false);
      qst = solve_qp(true);
      if (qst == QpStatus::kOptimal || qst == QpStatus::kIterationLimit) ls = line_search(s, false);
    }
    if (!ls.accepted) {
      // At an acceptable point the merit's decrease is below its evaluation noise (seen on
      // HS111, whose rows' gradients reach 1e-9): the point is the answer, not a failure.
      const bool acc = convergence.acceptable();
      status = acc ? SolveStatus::kAcceptable : SolveStatus::kNumericalFailure;
      message = acc ? "acceptable point (the line search failed below the acceptable tolerance)"
                    : "the line search failed";
      return;
    }
    accept(ls.alpha, feasible_path);
    result.iterations = iter + 1;

    // Convergence test at the new point with the QP multipliers.
    const KktMeasures k = convergence.measure(s, model, current, multipliers);
    kkt = k.dual;
    if (so->print_level > 0) {
      nlp::log_printf(*so, "gpsqp %3d f=% .10e viol=%.2e dual=%.2e compl=%.2e alpha=%.2e%s\n", iter,
                      current.f, k.violation, k.dual, k.complementarity, ls.alpha,
                      elastic ? " elastic" : "");
    }
    if (qst == QpStatus::kTimeBudget) {
      status = SolveStatus::kTimeBudget;
      message = "time budget reached inside the QP";
      return;
    }
    const bool stalled = ls.alpha * globalization.last_step_norm() <=
                         1e-15 * (1.0 + current.x.lpNorm<Eigen::Infinity>());
    if (convergence.decide(s, model, current, k, elastic, stalled, *o, so->tolerance, status,
                           message)) {
      // Only where the last model was indefinite (a positive definite H has no negative
      // curvature to leave along), and small enough for the dense eigenproblem.
      if (status != SolveStatus::kConverged || escapes >= o->saddle_escapes || structured ||
          !indefinite_model || model.mode() != nlp::HessianMode::kExact || model.quasi_newton() ||
          model.num_variables() > 500 ||
          !escape_saddle(*eval, s, model, current, multipliers, trial.x)) {
        return;
      }
      ++escapes;  // a saddle: on from the lower point (section 16)
      evaluate_all(trial, trial);
      current.swap(trial);
      globalization.start(feasible_path, *o);
    }
  }
}

}  // namespace ppfc::solvers
