#pragma once
// gpsqp's solver state and phases (GpsqpSolver::Impl), shared by the backend's files:
// gpsqp.cpp (setup, the phases of one iteration, the solve) and sqp_iterate.cpp (the
// SQP loop). Not installed.
#include "ppfc/solvers/gpsqp.hpp"
#include "stagewise.hpp"

namespace ppfc::solvers {

using namespace gpsqp;  // NOLINT: internal names of this backend, in its own files only

struct GpsqpSolver::Impl final : CorrectionQp {
  using Timer = PhaseTimers::Scope;
  // --- phases ----------------------------------------------------------------------------
  QpModel model;
  EqualityReduction reduction;
  ActiveSetStrategy full_strategy, reduced_strategy;
  GradientProjectionStrategy full_gp, reduced_gp;  // qp_method gradient_projection
  QpStrategy& full_qp() { return gp() ? static_cast<QpStrategy&>(full_gp) : full_strategy; }
  QpStrategy& reduced_qp() {
    return gp() ? static_cast<QpStrategy&>(reduced_gp) : reduced_strategy;
  }
  bool gp() const { return o->qp_method == GpsqpOptions::QpMethod::kGradientProjection; }
  StagewiseStrategy stagewise;  // the structured path (stagewise.hpp) replaces full_strategy
  ElasticQp elastic_qp;
  Globalization globalization;
  HessianUpdate hessian_update;
  ConvergenceTest convergence;

  // --- iteration state ---------------------------------------------------------------------
  Iterate current, trial;
  Multipliers multipliers;     // at the current iterate (the result's)
  Multipliers qp_multipliers;  // of the last QP
  ActiveGuess guess;           // predicted active set, ids of the full QP (n + m)
  ActiveGuess reduced_guess;   // the same in the reduced QP's ids
  Vector step, zero, stationarity_work;
  double last_shift = 0.0;
  bool reducing = false;          // this solve runs the QPs on the reduced space
  bool indefinite_model = false;  // the last H needed a shift or convexification
  bool structured = false;

  // --- per solve ---------------------------------------------------------------------------
  nlp::SolveCounters counters;
  PhaseTimers timers;
  Stopwatch clock;
  QpSettings qp_settings;          // the QP steps
  QpSettings projection_settings;  // projections (never capped by max_qp_iterations)
  const GpsqpOptions* o = nullptr;
  const SolverOptions* so = nullptr;
  Evaluator* eval = nullptr;
  long factorizations_before = 0;

  void setup(const nlp::ProblemStructure& s, const nlp::StageStructure* stages,
             nlp::HessianMode mode, bool quasi_newton);
  void configure(Index n, Index m);
  void start_point(const nlp::ProblemStructure& s, const SolveResult& result, StartPoint start);
  void evaluate_all(const Iterate& at_x, Iterate& out);
  bool project_start(const nlp::ProblemStructure& s);
  void start_reduction(const nlp::ProblemStructure& s);
  void build_model(const nlp::ProblemStructure& s);
  // Returns true when the model was convexified (exact Hessians).
  bool factor_model(bool allow_convexification);
  QpStatus solve_qp(bool allow_cauchy);
  LineSearchResult line_search(const nlp::ProblemStructure& s, bool elastic);
  QpStatus solve_elastic(double rho);
  QpStatus solve_correction() override;
  void take_full_multipliers(const Vector& y, Index dim);
  void remember_active_set(const QpStrategy& strategy);
  void remember_working_set(const WorkingSet& w, Index dim);
  void accept(double alpha, bool feasible_path);
  void iterate(const nlp::ProblemStructure& s, SolveResult& result, SolveStatus& status,
               const char*& message, double& kkt);
  long total_factorizations() const {
    return model.factor.factorizations() + reduction.factor.factorizations() +
           stagewise.factorizations();
  }
};

}  // namespace ppfc::solvers
