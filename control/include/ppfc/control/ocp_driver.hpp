#pragma once
// Algorithm 2 of the letter (method.md section 5): the frozen-segment outer loop around
// an inner NLP solve. The cost of step i uses the segment k_i found by Algorithm 1
// along the prediction; k_i is frozen during an inner solve (so the NLP is smooth), and
// the loop re-tracks along the new prediction until the segments (or mu) stop changing.
// It lives in control/ because it couples a problem (problems/) with a solver (any
// backend of the nlp contract); problems/ itself never sees a solver.
#include <Eigen/Core>

#include <cstddef>
#include <string>
#include <vector>

#include "ppfc/nlp/solver.hpp"
#include "ppfc/problems/ocp.hpp"

namespace ppfc::control {

// What one Algorithm-2 solve returns.
struct OcpSolution {
  nlp::SolveStatus status = nlp::SolveStatus::kInvalidProblem;
  std::string message;
  Eigen::VectorXd mu;                 // the inputs u_1..u_hp (step-major)
  std::vector<std::size_t> segments;  // k_1..k_hp the final solve was made with
  double objective = 0.0;
  int outer_iterations = 0;
  int inner_iterations = 0;       // summed over the outer iterations
  int retries = 0;                // inner solves repeated without multipliers
  double solve_time = 0.0;        // seconds, all outer iterations (RTI: the feedback only)
  double preparation_time = 0.0;  // seconds, RTI: the preparation this feedback used
  double constraint_violation = 0.0;
  // [s] when >= 0, what ControllerOptions::solve_deadline is checked against instead of
  // solve_time: a simulation's solution hook charges injected overruns only, so that a
  // run does not depend on the machine's load. The controller resets it to -1 each solve.
  double deadline_time = -1.0;
  nlp::SolveCounters counters;  // summed over the inner solves
  nlp::SolveTimers timers;      // summed over the inner solves
};

class OcpDriver {
 public:
  // Keeps a reference to `ocp`: the driver is its outer loop for as long as it lives.
  explicit OcpDriver(problems::PpfcOcp& ocp);

  problems::PpfcOcp& ocp() { return ocp_; }

  // Algorithm 2: freeze K along the prediction of mu_guess, solve, re-track, repeat.
  // mu_guess is projected onto the acceleration bounds first. Allocation-free after the
  // first call for a given structure (the inner result is re-used as the warm start).
  OcpSolution solve(nlp::Solver& solver, const Eigen::VectorXd& mu_guess);
  // The same, writing into `sol` (no allocation once `sol` is sized).
  void solve(nlp::Solver& solver, const Eigen::VectorXd& mu_guess, OcpSolution& sol);

  // Real-time iteration (controller.mode rti; docs/simulation.md): one SQP iteration per
  // period, split at the measurement. prepare() runs before it, at the state the OCP has
  // (the predicted one): Algorithm 1 along the prediction of mu_guess freezes K, and the
  // solver linearises and factors at mu_guess. feedback(), after ocp().set_state() with the
  // measurement, solves one QP with the new state and writes the step into `sol` (K is
  // not re-tracked: the next preparation does). Both need a solver that offers real-time
  // iterations; feedback allocates nothing once `sol` is sized.
  void prepare(nlp::Solver& solver, const Eigen::VectorXd& mu_guess);
  bool prepared() const { return prepared_; }
  void feedback(nlp::Solver& solver, OcpSolution& sol);

  // The warm start kept between solves (the final inner solve's primal-dual result).
  // Clearing its multipliers makes the next solve start from the primal guess only.
  nlp::SolveResult& warm_start() { return inner_; }

 private:
  problems::PpfcOcp& ocp_;
  nlp::SolveResult inner_;
  Eigen::VectorXd mu_work_, mu_prev_;
  std::vector<std::size_t> k_work_;
  bool prepared_ = false;
  double preparation_time_ = 0.0;
  nlp::SolveStatus preparation_status_ = nlp::SolveStatus::kInvalidProblem;
};

}  // namespace ppfc::control
