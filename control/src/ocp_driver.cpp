#include "ppfc/control/ocp_driver.hpp"

#include <string>

namespace ppfc::control {

namespace {

void accumulate(const nlp::SolveResult& inner, OcpSolution& sol) {
  sol.inner_iterations += inner.iterations;
  sol.counters.add(inner.counters);
  sol.timers.add(inner.timers);
}

}  // namespace

OcpDriver::OcpDriver(problems::PpfcOcp& ocp) : ocp_(ocp) {}

OcpSolution OcpDriver::solve(nlp::Solver& solver, const Eigen::VectorXd& mu_guess) {
  OcpSolution sol;
  solve(solver, mu_guess, sol);
  return sol;
}

void OcpDriver::solve(nlp::Solver& solver, const Eigen::VectorXd& mu_guess, OcpSolution& sol) {
  nlp::Stopwatch clock;
  sol.status = nlp::SolveStatus::kInvalidProblem;
  sol.message.clear();
  sol.objective = 0.0;
  sol.outer_iterations = sol.inner_iterations = sol.retries = 0;
  sol.solve_time = sol.constraint_violation = 0.0;
  sol.counters = {};
  sol.timers = {};
  const int nu = ocp_.num_inputs();
  if (mu_guess.size() != nu || !mu_guess.allFinite()) {
    sol.message = "initial guess mu has size " + std::to_string(mu_guess.size()) +
                  " or is not finite (expected " + std::to_string(nu) + ")";
    return;
  }
  nlp::CompositeProblem& problem = ocp_.problem();
  const auto& s = problem.structure();
  const auto lo = s.x_lower.head(nu), up = s.x_upper.head(nu);
  mu_work_ = mu_guess.cwiseMax(lo).cwiseMin(up);
  for (int it = 1; it <= ocp_.options().max_outer_iterations; ++it) {
    ocp_.track(mu_work_, k_work_);
    ocp_.freeze_segments(k_work_);
    ocp_.variables_from_mu(mu_work_, inner_.x);
    const bool duals = inner_.lambda.size() == s.num_constraints &&
                       inner_.z_lower.size() == s.num_variables && inner_.lambda.allFinite();
    solver.solve(problem, inner_, duals ? nlp::StartPoint::kPrimalDual : nlp::StartPoint::kPrimal);
    if (duals && !nlp::usable(inner_.status)) {
      // Multipliers from another state or other segments can mislead an interior-point
      // warm start; retry from the primal guess alone before giving up.
      accumulate(inner_, sol);
      ++sol.retries;
      ocp_.variables_from_mu(mu_work_, inner_.x);
      solver.solve(problem, inner_, nlp::StartPoint::kPrimal);
    }
    sol.outer_iterations = it;
    accumulate(inner_, sol);
    sol.status = inner_.status;
    sol.message = inner_.message;
    if (!nlp::usable(inner_.status) || !inner_.x.allFinite()) {
      sol.mu = mu_work_;
      sol.segments = k_work_;
      inner_.lambda.resize(0);  // do not warm-start from a failed solve
      sol.solve_time = clock.seconds();
      return;
    }
    mu_prev_ = mu_work_;
    ocp_.mu_from_variables(inner_.x, mu_work_);
    sol.objective = inner_.objective;
    sol.constraint_violation = inner_.constraint_violation;
    sol.segments = k_work_;
    const double change = (mu_work_ - mu_prev_).lpNorm<Eigen::Infinity>();
    ocp_.track(mu_work_, k_work_);
    if (change < ocp_.options().outer_tolerance || k_work_ == sol.segments) break;
  }
  sol.mu = mu_work_;
  sol.solve_time = clock.seconds();
}

void OcpDriver::prepare(nlp::Solver& solver, const Eigen::VectorXd& mu_guess) {
  nlp::Stopwatch clock;
  prepared_ = false;
  const int nu = ocp_.num_inputs();
  if (mu_guess.size() != nu || !mu_guess.allFinite()) {
    preparation_status_ = nlp::SolveStatus::kInvalidProblem;
    inner_.message = "initial guess mu has size " + std::to_string(mu_guess.size()) +
                     " or is not finite (expected " + std::to_string(nu) + ")";
    preparation_time_ = clock.seconds();
    return;
  }
  nlp::CompositeProblem& problem = ocp_.problem();
  const auto& s = problem.structure();
  mu_work_ = mu_guess.cwiseMax(s.x_lower.head(nu)).cwiseMin(s.x_upper.head(nu));
  ocp_.track(mu_work_, k_work_);
  ocp_.freeze_segments(k_work_);
  ocp_.variables_from_mu(mu_work_, inner_.x);
  const bool duals = inner_.lambda.size() == s.num_constraints &&
                     inner_.z_lower.size() == s.num_variables && inner_.lambda.allFinite();
  solver.prepare(problem, inner_, duals ? nlp::StartPoint::kPrimalDual : nlp::StartPoint::kPrimal);
  preparation_status_ = inner_.status;
  prepared_ = nlp::usable(inner_.status);
  if (!prepared_) inner_.lambda.resize(0);
  preparation_time_ = clock.seconds();
}

void OcpDriver::feedback(nlp::Solver& solver, OcpSolution& sol) {
  nlp::Stopwatch clock;
  sol.message.clear();
  sol.objective = sol.constraint_violation = 0.0;
  sol.outer_iterations = 1;
  sol.inner_iterations = sol.retries = 0;
  sol.counters = {};
  sol.timers = {};
  sol.preparation_time = preparation_time_;
  sol.segments = k_work_;
  if (!prepared_) {
    sol.status =
        nlp::usable(preparation_status_) ? nlp::SolveStatus::kInvalidProblem : preparation_status_;
    sol.message = "real-time iteration: no preparation (" + inner_.message + ")";
    sol.mu = mu_work_;
    sol.solve_time = clock.seconds();
    return;
  }
  prepared_ = false;
  solver.feedback(ocp_.problem(), inner_);
  accumulate(inner_, sol);
  sol.status = inner_.status;
  sol.message = inner_.message;
  if (!nlp::usable(inner_.status) || !inner_.x.allFinite()) {
    sol.mu = mu_work_;
    inner_.lambda.resize(0);  // do not warm-start from a failed step
  } else {
    ocp_.mu_from_variables(inner_.x, sol.mu);
    sol.objective = inner_.objective;
    sol.constraint_violation = inner_.constraint_violation;
  }
  sol.solve_time = clock.seconds();
}

}  // namespace ppfc::control
