#pragma once
// gpsqp's structured path (docs/gpsqp.md section 15): for a problem that declares its
// stages (nlp/stages.hpp), the QP's KKT system is block tridiagonal in the stages, with
// the block of stage k holding its variables and the multipliers of its working rows
// (the always-active equalities such as the dynamics, then the active bounds and rows).
// StagewiseKkt factors it by block elimination from the last stage to the first (the
// Riccati recursion in KKT form): O(N) time and memory. Global variables (read by every
// stage, e.g. the OCP's position slacks) form a dense border, eliminated by a Schur
// complement (O(N |global|)). StagewiseStrategy runs the primal active-set method on it;
// a working-set change at stage j re-factors stages j..0 (and the border) only.
#include <vector>

#include "sqp_phases.hpp"

namespace ppfc::solvers::gpsqp {

// Whether gpsqp takes the structured path for this problem and these options.
bool use_structured(const nlp::StageStructure* stages, const nlp::ProblemStructure& s,
                    nlp::HessianMode mode, bool quasi_newton, const GpsqpOptions& o);

class StagewiseKkt {
 public:
  // Allocates for every possible working set (all bounds and rows active).
  void setup(const nlp::StageStructure& st, const nlp::ProblemStructure& s,
             const std::vector<Index>& hess_row, const std::vector<Index>& hess_col);
  Index num_stages() const { return static_cast<Index>(stages_.size()); }
  // Stage of a constraint id (bound j < n, row n + r); -1: a bound of a global variable.
  Index stage_of_id(Index id) const;
  bool is_equality_row(Index r) const { return equality_[uz(r)] != 0; }

  // The stage Hessian blocks from the problem's lower-triangle values; all dirty.
  void load_hessian(const Vector& values);
  // Working set of stage k (beyond its equality rows).
  void add(Index id);
  void remove(Index id);
  void clear_working_set();
  const std::vector<Index>& working(Index k) const { return stages_[uz(k)].active; }

  // Factors the stages whose block changed (and all before them). A block singular with
  // working inequalities is factored regularised (stagewise_kkt.cpp); false when it stays
  // singular (dependent equalities, or a Hessian singular on the null space).
  bool factor(const QpData& qp);
  // The EQP on the working set: H x + c = A_W' y, A_W x = b_W (b: the active bound of
  // each working constraint, the equalities' value); x and y (size dim + rows, zero off W).
  // With a regularised stage (factor()), iterative refinement on the exact system; false
  // when it does not converge (the working set is dependent globally, not only in a stage).
  bool solve(const QpData& qp, const std::vector<int>& sigma, Vector& x, Vector& y);
  // Stages factored with the -delta I regularisation (statistics, tests).
  long regularised_factorizations() const { return regularised_; }
  long factorizations() const { return factorizations_; }

 private:
  struct Stage {
    std::vector<Index> vars;     // global variable indices
    std::vector<Index> eq_rows;  // always-active equality rows
    std::vector<Index> active;   // working bounds and inequality rows (ids)
    Matrix h, hx;                // H_kk (nv x nv), H_{k,k-1} (nv x nv_prev)
    Matrix d;                    // block D_k (b x b, in the top-left b x b), LU in place
    Matrix e;                    // E_k: block rows x p_{k-1} (nv_prev columns)
    Matrix hg, g, yg;            // H_{k,global} (nv x ng); G_k (block rows x ng); T^{-1} G
    Matrix x;                    // D_k^{-1} E_k
    std::vector<Index> perm;     // LU row pivots
    Vector r, z;                 // right-hand side, D_k^{-1} r~_k, then y_k
    double delta = 0.0;          // -delta on its working inequality slots (0: exact block)
    Index size() const { return static_cast<Index>(vars.size() + eq_rows.size() + active.size()); }
    Index nv() const { return static_cast<Index>(vars.size()); }
  };
  // Constraint id of multiplier slot i of stage k.
  Index slot_id(const Stage& st, Index i) const;
  void assemble(Index k, const QpData& qp);
  bool factor_stage(Index k, const QpData& qp);
  // One block sweep: rx (stationarity, by variable), rw (by constraint id) -> x, y.
  void sweep(const Vector& rx, const Vector& rw, Vector& x, Vector& y);
  // rx = -c - H x + A_W' y, rw = b_W - A_W x (the exact system's residual); its max norm.
  double residual(const QpData& qp, const std::vector<int>& sigma, const Vector& x,
                  const Vector& y);
  template <class F>
  void for_each_working(F&& f) const;  // f(id) over every working id (equalities too)
  void normal_into(const QpData& qp, Index id, Index k, Index slot);
  bool lu(Stage& st);
  void lu_solve(const Stage& st, double* v) const;
  void lu_solve(const Stage& st, Eigen::Ref<Matrix> v) const;  // every column
  Stage& stage_or_global(Index k) { return k < 0 ? global_ : stages_[uz(k)]; }
  void touch(Index k) {  // stage k's working set changed: try its exact block again
    stage_or_global(k).delta = 0.0;
    mark(k);
  }
  void factor_border(bool stages_changed);  // Y = T^{-1} G, the global Schur complement
  void mark(Index k) {
    if (k < 0) global_dirty_ = true;
    dirty_ = std::max(dirty_, k);
  }

  std::vector<Stage> stages_;
  Stage global_;  // the global variables and their working bounds (no rows)
  bool border_ = false, global_dirty_ = false;
  Index n_ = 0;
  std::vector<Index> var_stage_, var_local_, row_stage_;
  std::vector<char> equality_;
  // Hessian value k -> (stage, block: 0 diagonal, 1 cross, 2 stage x global, 3 global,
  // local row, local col).
  std::vector<Index> h_stage_, h_block_, h_r_, h_c_;
  Index dirty_ = -1;  // stages 0..dirty_ need a new factor
  long factorizations_ = 0, regularised_ = 0;
  std::vector<Index> hess_row_, hess_col_;  // lower triangle, global indices
  const Vector* hess_values_ = nullptr;     // those loaded by load_hessian
  Vector rx_, rw_, dx_, dy_;                // refinement workspace
};

class StagewiseStrategy final : public QpStrategy {
 public:
  void setup_stages(const nlp::StageStructure& st, const nlp::ProblemStructure& s,
                    const QpModel& model);  // allocates
  void setup(const QpData& qp) override;
  void configure(const QpSettings& qp, const QpSettings& projection,
                 GpsqpOptions::CauchyStep cauchy) override;
  QpStatus solve(QpData& qp, const QpStart& start, Vector& d,
                 nlp::SolveCounters& counters) override;
  bool project(const QpData& qp, Vector& d, nlp::SolveCounters& counters) override;
  const Vector& multipliers() const override { return y_; }
  Index num_active() const override { return static_cast<Index>(active_.size()); }
  Index active_id(Index pos) const override { return active_[uz(pos)]; }
  int active_sigma(Index pos) const override { return sigma_[uz(active_[uz(pos)])]; }
  Index num_blocks() const override { return projector_.num_blocks(); }
  long factorizations() const { return kkt_.factorizations(); }

 private:
  bool start_working_set(const QpData& qp, const Vector& d, const ActiveGuess& guess);
  QpStatus iterate(const QpData& qp, Vector& d, QpCounters& qc);
  double tol(double bound) const {
    return settings_.feasibility_tolerance * std::max(1.0, std::abs(bound));
  }
  double activity(const QpData& qp, Index id, const double* v) const;

  const QpModel* model_ = nullptr;
  StagewiseKkt kkt_;
  BlockProjector projector_;
  QpSettings settings_, projection_settings_;
  std::vector<int> sigma_;     // per id: 0 not working, +-1 its bound, 2 equality row
  std::vector<Index> active_;  // working inequality ids, in order of entry
  Vector y_, x_, p_;
};

}  // namespace ppfc::solvers::gpsqp
