#pragma once
// gpsqp's real-time iterations (docs/gpsqp.md section 14): one SQP iteration per control
// period, split at the measurement into a preparation (derivatives, Hessian model and its
// factor at the shifted guess) and a feedback (gradient and constraint values at the same
// point with the new parameters, one QP on the prepared factor, the full step). It owns
// its phases' workspaces, sized on the first preparation of a structure; the feedback
// allocates nothing.
#include "sqp_phases.hpp"

namespace ppfc::solvers::gpsqp {

class RealTimeIteration {
 public:
  void prepare(nlp::Problem& problem, const SolverOptions& so, const GpsqpOptions& o,
               SolveResult& result, StartPoint start);
  void feedback(nlp::Problem& problem, SolveResult& result);

 private:
  void setup(const nlp::ProblemStructure& s, nlp::HessianMode mode, const GpsqpOptions& o);
  void configure(const GpsqpOptions& o);
  void start_point(const nlp::ProblemStructure& s, const SolveResult& result, StartPoint start,
                   const GpsqpOptions& o);
  void build_and_factor(Evaluator& eval, const nlp::ProblemStructure& s, const GpsqpOptions& o);
  void write_result(const nlp::ProblemStructure& s, SolveResult& result);
  void finish(SolveResult& result, SolveStatus status, const char* message);

  QpModel model;
  ActiveSetStrategy strategy;
  Iterate point;               // the linearisation point (x, and the prepared jac)
  Multipliers multipliers;     // at the point (the Hessian's)
  Multipliers qp_multipliers;  // of the feedback QP
  ActiveGuess guess;
  Vector step, hessian_step;
  QpSettings qp_settings, projection_settings;
  nlp::SolveCounters counters;
  PhaseTimers timers;
  Stopwatch clock;
  double last_shift = 0.0;
  bool prepared = false;
  bool warm = false;  // the preparation had multipliers (a predicted active set)
};

}  // namespace ppfc::solvers::gpsqp
