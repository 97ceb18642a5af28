#pragma once
// The Ipopt backend: a thin adapter from nlp::Problem to Ipopt's TNLP. Ipopt's headers
// stay out of this interface (pimpl), so users of ppfc::solvers need none of them.
//
// Built for receding-horizon use: the IpoptApplication is created and initialised once;
// re-solving the same problem object uses ReOptimizeTNLP. Only the lower triangle of the
// Hessian is passed. Defaults that Ipopt would change silently with the Hessian choice
// (mu_strategy under limited memory) are set explicitly, so comparisons are fair.
#include <memory>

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

struct IpoptExtraOptions {
  std::string mu_strategy = "monotone";  // set explicitly for both Hessian choices
  int limited_memory_max_history = 6;
  // Used when starting from StartPoint::kPrimalDual (warm_start_init_point = yes).
  double warm_start_push = 1e-6;  // warm_start_{bound,slack_bound,mult_bound}_push/_frac
  double warm_start_mu_init = 1e-6;
  double acceptable_tol = 1e-6;
  // MUMPS, tuned for small, repeatedly solved KKT systems (an MPC's: ~300 rows, one
  // analysis, ~2 factorisations and ~2-4 back-solves per period; measured in
  // docs/simulation.md "Speed on the MuJoCo plant"). Ipopt's default of 1000 % extra
  // workspace is allocated, touched and returned to the kernel at every factorisation;
  // 20 % suffices, and Ipopt doubles it by itself if MUMPS reports too little memory.
  int mumps_mem_percent = 20;
  // No maximum-transversal permutation/scaling in the analysis (what Ipopt's MUMPS
  // interface once hard-coded): more than half of every analysis here.
  int mumps_permuting_scaling = 0;
  // Iterative refinement only when the residual asks for it (residual_ratio_max), not a
  // forced step per iteration: one back-solve less per iteration.
  int min_refinement_steps = 0;
};

class IpoptSolver final : public Solver {
 public:
  explicit IpoptSolver(const SolverOptions& options = {}, const IpoptExtraOptions& extra = {});
  ~IpoptSolver() override;
  std::string_view name() const override { return "ipopt"; }
  const SolverOptions& options() const override { return options_; }
  void solve(nlp::Problem& problem, SolveResult& result, StartPoint start) override;
  using Solver::solve;
  std::string option_problems() const override;

 private:
  struct Impl;
  SolverOptions options_;
  IpoptExtraOptions extra_;
  std::unique_ptr<Impl> impl_;
};

std::unique_ptr<Solver> make_ipopt_solver(const SolverOptions& options = {});

}  // namespace ppfc::solvers
