#pragma once
// Internals of gpsqp (not installed): the phases of the SQP iteration, each owning its
// workspace (sized by setup, allocation-free afterwards):
//   QpModel            the QP model at an iterate (Hessian model, linearised constraints)
//                      and making it strictly convex (qp_model.cpp, convexification.cpp)
//   EqualityReduction  null-space elimination of the linear equalities
//   QpStrategy         how a QP is solved (ActiveSetStrategy: Cauchy step + primal
//                      active set)
//   ElasticQp          the relaxed QP of inconsistent linearisations     (globalization.cpp)
//   Globalization      l1 merit, backtracking line search, second-order correction
//   HessianUpdate      Gauss-Newton SR1 secant correction, damped BFGS
//   ConvergenceTest    KKT tests, acceptable stop, local infeasibility
#include <chrono>

#include "gpsqp_internal.hpp"
#include "ppfc/nlp/problem.hpp"
#include "ppfc/solvers/gpsqp.hpp"

namespace ppfc::solvers::gpsqp {

// Thrown by the phases for a failure that ends the solve with a status.
struct Failure {
  SolveStatus status;
  const char* message;
};

// --- timers and evaluations --------------------------------------------------------------

// Exclusive wall time per phase: a nested scope pauses the enclosing phase, so the
// phases never count the same time twice. steady_clock only, allocation-free.
class PhaseTimers {
 public:
  using Phase = double nlp::SolveTimers::*;
  void reset() {
    timers_ = {};
    current_ = nullptr;
  }
  const nlp::SolveTimers& timers() const { return timers_; }

  class Scope {
   public:
    Scope(PhaseTimers& t, Phase phase) : timers_(t), outer_(t.current_) { t.switch_to(phase); }
    ~Scope() { timers_.switch_to(outer_); }
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

   private:
    PhaseTimers& timers_;
    Phase outer_;
  };

 private:
  void switch_to(Phase phase) {
    const auto now = std::chrono::steady_clock::now();
    if (current_ != nullptr)
      timers_.*current_ += std::chrono::duration<double>(now - since_).count();
    current_ = phase;
    since_ = now;
  }
  nlp::SolveTimers timers_;
  Phase current_ = nullptr;
  std::chrono::steady_clock::time_point since_;
};

// The problem's callbacks, counted and timed.
class Evaluator {
 public:
  Evaluator(nlp::Problem& problem, nlp::SolveCounters& counters, PhaseTimers& timers)
      : problem_(problem), counters_(counters), timers_(timers) {}
  double objective(const Vector& x);
  void constraints(const Vector& x, Vector& g);
  void gradient(const Vector& x, Vector& grad);
  void jacobian(const Vector& x, Vector& jac);
  // Dense Hessian straight into h when the problem offers it; false otherwise.
  bool hessian_dense(nlp::HessianMode mode, const Vector& x, const Vector& lambda, Matrix& h);
  void hessian_values(nlp::HessianMode mode, const Vector& x, const Vector& lambda, Vector& values);

 private:
  nlp::Problem& problem_;
  nlp::SolveCounters& counters_;
  PhaseTimers& timers_;
};

// --- iterates ----------------------------------------------------------------------------

// A point with its evaluations.
struct Iterate {
  Vector x, grad, g, jac;
  double f = 0.0;
  void resize(Index n, Index m, Index jacobian_nnz);
  void swap(Iterate& other);
};

struct Multipliers {
  Vector lambda, z_lower, z_upper;
  void resize(Index n, Index m);
  void set_zero();
  void swap(Multipliers& other);
};

// Constraint ids (QpData numbering) with their orientation, predicted active: the
// working set a QP starts from and the active set the convexification uses.
struct ActiveGuess {
  std::vector<Index> ids;
  std::vector<int> sigmas;
  Index size = 0;
  void reserve(Index capacity);  // allocates
  void clear() { size = 0; }
  void push(Index id, int sigma) {
    ids[uz(size)] = id;
    sigmas[uz(size)] = sigma;
    ++size;
  }
};

// A primal-dual warm start: the result's multipliers into `multipliers` and the active
// set their signs predict into `guess` (bounds first, then rows). Throws ProblemError
// when their sizes do not match n and m.
void read_warm_multipliers(const nlp::SolveResult& result, Index n, Index m,
                           Multipliers& multipliers, ActiveGuess& guess);

// --- the QP model ------------------------------------------------------------------------

// Frozen structure of the problem, and the QP model at an iterate:
// min 1/2 d'Hd + grad'd  s.t.  the linearised constraints and bounds (qp).
// Throws ProblemError when a bound pair is not ordered or a bound is +-inf the wrong way
// (the bounds may change between solves of one structure).
void check_bounds(const nlp::ProblemStructure& s);

class QpModel {
 public:
  // structured: the stage-wise path reads the Hessian values (CSC layout, no dense n x n).
  void setup(const nlp::ProblemStructure& s, nlp::HessianMode mode, bool quasi_newton,
             const GpsqpOptions& o, bool structured);  // allocates
  bool same_structure(const nlp::ProblemStructure& s, nlp::HessianMode mode, bool quasi_newton,
                      GpsqpOptions::LinearSolver requested) const;
  void invalidate() { ready_ = false; }

  Index num_variables() const { return n_; }
  Index num_constraints() const { return m_; }
  nlp::HessianMode mode() const { return mode_; }
  bool quasi_newton() const { return quasi_newton_; }
  bool all_linear() const { return all_linear_; }
  const std::vector<bool>& linear() const { return linear_; }
  const std::vector<Index>& jacobian_rows() const { return jac_row_; }
  const std::vector<Index>& jacobian_cols() const { return jac_col_; }
  const std::vector<Index>& hessian_rows() const { return hess_row_; }
  const std::vector<Index>& hessian_cols() const { return hess_col_; }

  // The problem's Hessian at (x, lambda): into the dense matrix when the problem offers
  // it and `dense_target`, else into hessian_values(). Then scatter_hessian() puts the
  // values into the factor's matrix (full space).
  void evaluate_hessian(Evaluator& eval, const Vector& x, const Vector& lambda, bool dense_target);
  void scatter_hessian();
  const Vector& hessian_values() const { return hessian_values_; }
  void hessian_multiply(const Vector& v, Vector& out) const;  // out = H v (problem Hessian)

  void load_jacobian(const Vector& jac);  // A's values of qp
  // The QP at x: c = grad, A = J, bounds shifted by x and g.
  void linearize(const nlp::ProblemStructure& s, const Iterate& at);
  // out = grad + J' lambda + upper - lower.
  void stationarity(const Vector& grad, const Vector& jac, const Vector& lambda,
                    const Vector& lower, const Vector& upper, Vector& out) const;

  // Augmented-Lagrangian convexification of an indefinite exact Hessian on the predicted
  // active set (equalities and `guess`, ids of qp): true when H + rho sum a a' factors
  // (qp.c is shifted to match). Exact Hessians only (convexification.cpp).
  bool convexify(const ActiveGuess& guess, nlp::SolveCounters& counters);

  SpdFactor factor;  // H, then its Cholesky factor
  QpData qp;

 private:
  void setup_sparse_pattern();
  void setup_rows();

  bool ready_ = false;
  Index n_ = 0, m_ = 0;
  nlp::HessianMode mode_ = nlp::HessianMode::kNone;
  bool quasi_newton_ = false;
  bool all_linear_ = false;
  GpsqpOptions::LinearSolver requested_ = GpsqpOptions::LinearSolver::kAuto;
  std::vector<Index> jac_row_, jac_col_, hess_row_, hess_col_;
  std::vector<bool> linear_;
  Vector hessian_values_;
  bool dense_done_ = false;          // the problem wrote the dense matrix itself
  std::vector<Index> hessian_slot_;  // problem Hessian entry -> dense index / CSC position
  std::vector<Index> jac_to_row_;    // Jacobian entry -> position in qp.a

  // Convexification workspace. Dense path: matrices; sparse path: values in the factor's
  // CSC order, with the positions of the diagonal and of each row's products a_a a_b.
  Matrix saved_h_, normals_outer_;
  Vector saved_h_values_, normals_outer_values_, normals_times_bounds_, normal_;
  std::vector<Index> diagonal_slot_, outer_ptr_, outer_slot_, outer_a_, outer_b_;
};

// Factors f + shift I with the smallest shift from max(min * scale, last / 4) upwards
// by factors of 10 (scale: max |H_jj|, at least 1); `refine` (indefinite exact Hessians)
// then narrows the last bracket to a factor of 1.33. Returns the shift. Throws Failure.
double regularize(SpdFactor& f, double last_shift, const GpsqpOptions& o, const char* failure,
                  nlp::SolveCounters& counters, bool refine = false);

// --- null-space elimination of the linear equalities --------------------------------------

// d = Z y + d_p with Z = P [-B^{-1} N; I] (variable reduction): the QP runs on y with
// the reduced Hessian Z'HZ; the bounds of the basic variables and the other rows become
// rows in y. Rebuilt (allocating) only when the equality rows or the Jacobian values
// change.
class EqualityReduction {
 public:
  // Decides whether this solve runs reduced (builds or reuses the basis).
  bool update(const nlp::ProblemStructure& s, QpModel& model, const Vector& jac,
              const GpsqpOptions& o);
  bool active() const { return active_; }
  // The last update built a new basis (the reduced QP's strategy needs a setup).
  bool rebuilt() const { return rebuilt_; }
  Index eliminated() const { return num_basic_; }
  Index reduced_dim() const { return num_reduced_; }
  // Ids: original (n + m) -> reduced (-1: an eliminated equality), and back.
  Index reduced_id(Index original) const { return reduced_of_[uz(original)]; }
  Index original_id(Index reduced) const { return original_of_[uz(reduced)]; }

  // M = Z'HZ into factor.dense() from the problem's Hessian values.
  void reduce_hessian(const QpModel& model);
  // The reduced QP from the full one (model.qp) and the gradient.
  void reduce_qp(const QpModel& model, const Vector& grad);
  // Full step d = Z step + d_p and the full QP's multipliers from the reduced QP's y.
  void expand(const QpModel& model, const Vector& grad, const Vector& y, Vector& d,
              Multipliers& qp_multipliers);
  // out = Z' v.
  void to_null_space(const Vector& v, Vector& out) const;

  SpdFactor factor;  // Z'HZ
  QpData qp;
  Vector step;  // y of the last reduced QP

 private:
  bool rebuild(const nlp::ProblemStructure& s, QpModel& model, const Vector& jac, Index me);
  void build_reduced_rows(const QpModel& model);

  bool active_ = false;  // this solve runs on the reduced QP
  bool rebuilt_ = false;
  bool built_ = false;   // equality_rows_of_ / built_jacobian_ describe the basis
  bool usable_ = false;  // the current basis is usable
  Index num_reduced_ = 0, num_basic_ = 0, num_kept_ = 0;
  std::vector<char> is_equality_;
  Vector built_jacobian_;
  std::vector<Index> equality_rows_, basic_, kept_rows_;  // equality_rows_[p] ~ basic_[p]
  std::vector<Index> reduced_of_, original_of_;
  std::vector<Index> z_ptr_, z_index_;  // Z by variable (CSR)
  Vector z_value_;
  Matrix basis_inverse_;  // B^{-1}
  Vector particular_, equality_residual_, basic_work_, basic_solution_, hd_, shifted_grad_;
};

// --- QP strategies ----------------------------------------------------------------------

// Where a QP starts: the predicted active set (ids of the QpData), whether it came from
// a previous QP or multipliers (warm), and whether a Cauchy step may be taken.
struct QpStart {
  const ActiveGuess& guess;
  bool warm = false;
  bool allow_cauchy = true;
};

// A method for the QP subproblems. Sized on one QpData structure; solves it from d = 0
// (or the projection of 0 onto the feasible set when 0 is infeasible).
class QpStrategy {
 public:
  virtual ~QpStrategy() = default;
  virtual void setup(const QpData& qp) = 0;  // allocates
  virtual void configure(const QpSettings& qp, const QpSettings& projection,
                         GpsqpOptions::CauchyStep cauchy) = 0;
  virtual QpStatus solve(QpData& qp, const QpStart& start, Vector& d,
                         nlp::SolveCounters& counters) = 0;
  // d = the Euclidean projection of 0 onto the feasible set of qp; false if empty.
  virtual bool project(const QpData& qp, Vector& d, nlp::SolveCounters& counters) = 0;
  // After solve: H d + c = sum_id y[id] a_id, and the final active set.
  virtual const Vector& multipliers() const = 0;
  virtual Index num_active() const = 0;
  virtual Index active_id(Index pos) const = 0;
  virtual int active_sigma(Index pos) const = 0;
  virtual Index num_blocks() const = 0;  // independent blocks of A it decomposes into
};

// The primal range-space active-set method, after an optional projected-gradient
// (Cauchy) step through the block-decomposed projection (qp_strategy.cpp).
class ActiveSetStrategy final : public QpStrategy {
 public:
  void setup(const QpData& qp) override;
  void configure(const QpSettings& qp, const QpSettings& projection,
                 GpsqpOptions::CauchyStep cauchy) override;
  QpStatus solve(QpData& qp, const QpStart& start, Vector& d,
                 nlp::SolveCounters& counters) override;
  bool project(const QpData& qp, Vector& d, nlp::SolveCounters& counters) override;
  const Vector& multipliers() const override { return solver_.y(); }
  Index num_active() const override { return working_set_.size(); }
  Index active_id(Index pos) const override { return working_set_.id(pos); }
  int active_sigma(Index pos) const override { return working_set_.sigma(pos); }
  Index num_blocks() const override { return projector_.num_blocks(); }

 private:
  bool cauchy_step(const QpData& qp, Vector& d, bool refreshed, nlp::SolveCounters& counters);
  void start_working_set(const QpData& qp, const Vector& d, const ActiveGuess& guess,
                         bool all_active);

  WorkingSet working_set_;
  QpSolver solver_;
  BlockProjector projector_;
  QpSettings settings_, projection_settings_;
  GpsqpOptions::CauchyStep cauchy_ = GpsqpOptions::CauchyStep::kAuto;
  Vector gradient_, cauchy_point_;
};

// The letter's QP method: gradient projection (Cauchy point on the projected-gradient
// arc, exact block projections) with subspace minimisation on the Cauchy point's face
// (Nocedal & Wright 16.7 and 18.6; gradient_projection.cpp). Starts cold: no guess.
class GradientProjectionStrategy final : public QpStrategy {
 public:
  void setup(const QpData& qp) override;
  void configure(const QpSettings& qp, const QpSettings& projection,
                 GpsqpOptions::CauchyStep cauchy) override;
  QpStatus solve(QpData& qp, const QpStart& start, Vector& d,
                 nlp::SolveCounters& counters) override;
  bool project(const QpData& qp, Vector& d, nlp::SolveCounters& counters) override;
  const Vector& multipliers() const override { return y_; }
  Index num_active() const override { return working_set_.size(); }
  Index active_id(Index pos) const override { return working_set_.id(pos); }
  int active_sigma(Index pos) const override { return working_set_.sigma(pos); }
  Index num_blocks() const override { return projector_.num_blocks(); }

 private:
  bool active(const QpData& qp, const Vector& d, Index id, int sigma) const;
  void face(const QpData& qp, const Vector& d);
  double max_step(const QpData& qp, const Vector& d, const Vector& p) const;
  bool cauchy_point(const QpData& qp, Vector& d, QpCounters& qc);

  WorkingSet working_set_;
  QpSolver solver_;  // the model's value only
  BlockProjector projector_;
  QpSettings settings_, projection_settings_;
  Vector gradient_, trial_, best_, point_, p_, nu_, y_;
};

// --- globalisation ------------------------------------------------------------------------

// The elastic QP of an inconsistent linearisation: variables [d; v; w] >= 0 slacks,
// rows J d + v - w, objective + rho sum (v + w) + eps/2 |(v, w)|^2 (globalization.cpp).
class ElasticQp {
 public:
  void setup(const QpModel& model, const GpsqpOptions& o);  // allocates
  QpStatus solve(const QpModel& model, const Vector& jac, double rho, const QpSettings& s,
                 const GpsqpOptions& o, Vector& d, nlp::SolveCounters& counters);
  const Vector& multipliers() const { return solver_.y(); }
  const WorkingSet& working_set() const { return working_set_; }
  Index dim() const { return qp_.dim(); }

 private:
  QpData qp_;
  std::vector<Index> jac_to_row_;
  WorkingSet working_set_;
  QpSolver solver_;
  Vector d_;
};

// The SQP iteration's QP, re-solved for a second-order correction.
class CorrectionQp {
 public:
  // Solves the QP of model.qp once more (its rows shifted), keeping the multipliers of
  // the main step; the new step is in the step vector.
  virtual QpStatus solve_correction() = 0;

 protected:
  ~CorrectionQp() = default;
};

struct LineSearchResult {
  bool accepted = false;
  double alpha = 1.0;
};

// l1 merit phi = f + sum w_i viol_i (one weight per row, or one uniform weight),
// backtracking line search with one second-order correction. On the feasible path (all
// constraints linear) the merit is f.
class Globalization {
 public:
  void setup(Index n, Index m);  // allocates
  void start(bool feasible_path, const GpsqpOptions& o);
  // sum of the constraint violations above the rounding level.
  static double violation_l1(const nlp::ProblemStructure& s, const Vector& g);
  // Row r's violation above the rounding level (0 below it).
  static double row_violation(const nlp::ProblemStructure& s, const Vector& g, Index r);
  // Backtracks from alpha = 1 along d from `at`; the accepted point is in `trial`
  // (objective and constraints evaluated). qp_lambda sets the penalty weights.
  LineSearchResult search(Evaluator& eval, const nlp::ProblemStructure& s, QpModel& model,
                          const Iterate& at, Iterate& trial, Vector& d, const Vector& qp_lambda,
                          bool elastic, CorrectionQp& correction, nlp::SolveCounters& counters,
                          const nlp::SolverOptions& log);
  double last_step_norm() const { return step_norm_; }

 private:
  void update_penalties(const Vector& qp_lambda);
  double weighted_violation(const nlp::ProblemStructure& s, const Vector& g) const;
  void evaluate_trial(Evaluator& eval, const nlp::ProblemStructure& s, const Iterate& at,
                      const Vector& d, double alpha, Iterate& trial);
  // Feasible path: Armijo on the Lagrangian f + lambda' g (slope dlag), the trial within
  // the feasibility tolerance (globalization.cpp).
  bool lagrangian_decrease(const nlp::ProblemStructure& s, const Iterate& at, const Iterate& trial,
                           const Vector& lambda, double dlag) const;
  bool second_order_correction(Evaluator& eval, const nlp::ProblemStructure& s, QpModel& model,
                               const Iterate& at, Iterate& trial, Vector& d, double phi0,
                               double dphi, CorrectionQp& correction, nlp::SolveCounters& counters);

  const GpsqpOptions* o_ = nullptr;
  bool feasible_path_ = false;
  Vector penalties_;  // w_i, one per row
  double step_norm_ = 0.0;
  Vector saved_row_lo_, saved_row_hi_, saved_step_;
};

// --- Hessian updates -----------------------------------------------------------------------

// Damped BFGS (quasi-Newton mode), or a symmetric rank-one secant correction S added to
// a Gauss-Newton matrix (dense or reduced), both from the steps of this solve.
class HessianUpdate {
 public:
  void setup(Index n, bool quasi_newton, bool secant, bool sparse);  // allocates
  void set_damping(double damping) { damping_ = damping; }           // Powell's threshold
  // At the start of a solve: BFGS restarts unless keep_bfgs; S restarts, sized dim.
  void restart_bfgs(bool keep_bfgs);
  void restart_secant(Index secant_dim);
  bool quasi_newton() const { return quasi_newton_; }
  bool secant() const { return secant_; }
  bool wants_pairs() const { return quasi_newton_ || secant_; }
  const Matrix& bfgs() const { return bfgs_; }

  // The last step s = x_new - x and gradient change y (of the Lagrangian), to be filled
  // by the caller, then record(alpha) updates BFGS or stores the pair for S.
  Vector& step() { return s_; }
  Vector& gradient_change() { return y_; }
  void record(double alpha);

  // Adds S to h (after an SR1 update from the stored pair when there is one); s and y
  // are the pair in h's space. No-op unless S has h's size.
  void apply_secant(Matrix& h, const Vector& s, const Vector& y);
  void apply_secant(Matrix& h) { apply_secant(h, s_, y_); }
  // The reduced pair: s_r = alpha y_last, y_r = Z' y.
  void apply_secant_reduced(Matrix& h, const EqualityReduction& reduction);
  // When H + S does not factor: removes S from h and forgets it; false if S was not added.
  bool drop_secant(Matrix& h);

 private:
  void bfgs_update();

  bool quasi_newton_ = false;
  bool secant_ = false;       // enabled for this structure
  bool has_pair_ = false;     // s_, y_ hold the last step and gradient change
  bool applied_ = false;      // S was added to the matrix being factored
  bool bfgs_scaled_ = false;  // B0 = (y'y / s'y) I has been set
  double last_alpha_ = 1.0;
  double damping_ = 0.2;
  Matrix bfgs_, correction_;
  Vector s_, y_, bs_, damped_y_, residual_, reduced_s_, reduced_y_;
};

// --- convergence ---------------------------------------------------------------------------

struct KktMeasures {
  double dual = 0.0;  // |grad L|_inf
  double complementarity = 0.0;
  double violation = 0.0;  // max bound / constraint violation
  double scale = 1.0;      // s_d of the dual and complementarity tests
};

// KKT tests with the QP multipliers, the acceptable stop after a run of acceptable
// iterates, and the detection of local infeasibility in elastic mode.
class ConvergenceTest {
 public:
  void setup(Index n);  // allocates
  void start();
  static double violation_inf(const nlp::ProblemStructure& s, const Vector& x, const Vector& g);
  KktMeasures measure(const nlp::ProblemStructure& s, const QpModel& model, const Iterate& at,
                      const Multipliers& mult);
  // |grad L|_inf at (at, mult).
  double dual_infeasibility(const QpModel& model, const Iterate& at, const Multipliers& mult);
  // The status to stop with, or false to continue. `stalled`: the step was negligible.
  bool decide(const nlp::ProblemStructure& s, const QpModel& model, const Iterate& at,
              const KktMeasures& kkt, bool elastic, bool stalled, const GpsqpOptions& o,
              double tolerance, SolveStatus& status, const char*& message);
  // The last point decide() saw met the acceptable tolerance.
  bool acceptable() const { return acceptable_count_ > 0; }

 private:
  bool violation_stationary(const nlp::ProblemStructure& s, const QpModel& model,
                            const Iterate& at);
  Vector stationarity_, violation_gradient_;
  int acceptable_count_ = 0;
  int infeasible_count_ = 0;  // consecutive elastic iterations without progress
  double best_violation_ = 0.0;
};

// At a converged, degenerate KKT point (an active constraint with a zero multiplier): a
// point along a direction of negative curvature of the Lagrangian on the tangent space of
// the strongly active constraints, brought back onto them, with a lower f and no new
// violation (saddle_escape.cpp). False when there is none. Exact Hessians; allocates.
bool escape_saddle(Evaluator& eval, const nlp::ProblemStructure& s, QpModel& model,
                   const Iterate& at, const Multipliers& mult, Vector& x_out);

}  // namespace ppfc::solvers::gpsqp
