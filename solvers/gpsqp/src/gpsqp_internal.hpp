#pragma once
// Internals of gpsqp (not installed): the SPD factor of the QP Hessian (dense Eigen or
// CHOLMOD), the range-space working-set kernel, the primal active-set and dual
// (Goldfarb-Idnani) QP methods and the block-decomposed Euclidean projection.
#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <cholmod.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "ppfc/nlp/solver.hpp"
#include "ppfc/nlp/sparsity.hpp"
#include "ppfc/nlp/types.hpp"

namespace ppfc::solvers::gpsqp {

using nlp::Index;
using nlp::Matrix;
using nlp::SolveStatus;
using nlp::Stopwatch;
using nlp::Vector;

inline constexpr double kInf = std::numeric_limits<double>::infinity();
// A bound or value that is a real number (neither +-inf nor NaN).
inline bool finite(double v) {
  return std::abs(v) < kInf;
}

inline std::size_t uz(Index i) {
  return static_cast<std::size_t>(i);
}

// Row-compressed sparse matrix (constraint normals are read row by row).
struct RowMatrix {
  Index rows = 0;
  Index cols = 0;
  std::vector<Index> ptr;  // rows + 1
  std::vector<Index> idx;
  Vector val;

  double dot(Index r, const double* x) const {
    double s = 0.0;
    for (Index k = ptr[uz(r)]; k < ptr[uz(r) + 1]; ++k) s += val[k] * x[idx[uz(k)]];
    return s;
  }
  void axpy(Index r, double a, double* y) const {
    for (Index k = ptr[uz(r)]; k < ptr[uz(r) + 1]; ++k) y[idx[uz(k)]] += a * val[k];
  }
  double row_norm2(Index r) const {
    double s = 0.0;
    for (Index k = ptr[uz(r)]; k < ptr[uz(r) + 1]; ++k) s += val[k] * val[k];
    return s;
  }
};

// H + shift I = (P^T L)(P^T L)^T, dense (Eigen LLT) or sparse (CHOLMOD, simplicial).
class SpdFactor {
 public:
  SpdFactor() = default;
  ~SpdFactor();
  SpdFactor(const SpdFactor&) = delete;
  SpdFactor& operator=(const SpdFactor&) = delete;

  void setup_dense(Index n);
  // Lower-triangular CSC pattern that contains every diagonal entry.
  void setup_sparse(Index n, std::vector<Index> col_ptr, std::vector<Index> row);
  bool is_sparse() const { return sparse_; }
  Index n() const { return n_; }

  Matrix& dense() { return h_; }           // full symmetric (both triangles)
  Vector& sparse_values() { return hv_; }  // CSC order of the sparse pattern
  const std::vector<Index>& sparse_col_ptr() const { return cp_; }
  const std::vector<Index>& sparse_rows() const { return ri_; }
  double max_abs_diagonal() const;
  long reused() const { return reused_; }
  long factorizations() const { return factorizations_; }  // numeric, since construction

  // Factors H + shift I; false if it is not (numerically) positive definite. When H and
  // the shift equal those of the last successful factorisation, the factor is reused.
  bool factor(double shift);
  // The shift's metric: H + shift W with W = I, or W = diag(1 / max(1, x_j^2)) (relative):
  // a shift that damps every variable alike relative to its magnitude, for problems whose
  // variables span orders of magnitude (HS114: 1e-5 to 1.6e4). A changed W invalidates
  // the factor.
  void set_shift_metric(const Vector& x, bool relative);
  double shift() const { return shift_; }
  void lsolve(double* v) const;                     // v <- L^{-1} P v
  void ltsolve(double* v) const;                    // v <- P^T L^{-T} v
  void multiply(const double* x, double* y) const;  // y = (H + shift W) x

 private:
  bool sparse_ = false;
  Index n_ = 0;
  double shift_ = 0.0;
  Matrix h_, hs_, h_factored_;  // hs_: H + shift I, then its Cholesky factor (lower)
  std::vector<Index> cp_, ri_, diag_;
  Vector hv_, hs_values_, hv_factored_;
  Vector shift_w_;  // W
  // The CSC matrix H + shift I (values in hs_values_) as CHOLMOD sees it.
  cholmod_sparse shifted_view();
  long reused_ = 0;
  long factorizations_ = 0;
  mutable Vector tmp_;
  cholmod_common cc_{};
  bool cc_started_ = false;
  cholmod_factor* factor_ = nullptr;
  bool factor_ok_ = false;
};

// The QP metric: a factor for the first `base` variables (or the identity when
// factor == nullptr), then `tail` variables with the diagonal weight tail_diag.
struct Metric {
  const SpdFactor* factor = nullptr;
  Index base = 0;
  Index tail = 0;
  double tail_diag = 1.0;
  Index dim() const { return base + tail; }
  void lsolve(double* v) const;
  void ltsolve(double* v) const;
  void multiply(const double* x, double* y) const;
};

// min 1/2 d'Hd + c'd  s.t.  row_lo <= A d <= row_hi,  var_lo <= d <= var_hi.
// Constraint ids: 0..dim-1 are the bounds of d, dim..dim+rows-1 the rows of A.
struct QpData {
  Metric metric;
  RowMatrix a;
  Vector c, row_lo, row_hi, var_lo, var_hi;

  Index dim() const { return metric.dim(); }
  Index rows() const { return a.rows; }
  Index num_ids() const { return dim() + rows(); }
  double lo(Index id) const { return id < dim() ? var_lo[id] : row_lo[id - dim()]; }
  double hi(Index id) const { return id < dim() ? var_hi[id] : row_hi[id - dim()]; }
  // Allocates the vectors for dim and rows (a's pattern is set by the caller).
  void resize(Index dim, Index rows);
};

struct QpSettings {
  int max_iterations = 1000;
  int bland_after = 3;
  double feasibility_tolerance = 1e-9;
  double dependency_tolerance = 1e-10;
  double multiplier_tolerance = 1e-12;
  const Stopwatch* clock = nullptr;
  double deadline = 0.0;  // seconds on clock; <= 0: none
};

struct QpCounters {
  long iterations = 0;
  long changes = 0;
};

enum class QpStatus { kOptimal, kInfeasible, kIterationLimit, kTimeBudget, kNumerical };

// The working set of the range-space method: oriented normals n_i = sigma_i a_i,
// V = L^{-1} P N = Q R (Q orthonormal, R upper triangular), kept up to date by
// Gram-Schmidt on add and Givens rotations on drop.
class WorkingSet {
 public:
  void setup(Index dim, Index num_ids);  // allocates (capacity grows later if needed)
  void clear();
  Index size() const { return k_; }
  Index id(Index pos) const { return ids_[uz(pos)]; }
  int sigma(Index pos) const { return sig_[uz(pos)]; }
  // State of an id: 0 not in the set, else its orientation.
  int state(Index id) const { return state_[uz(id)]; }
  // Adds sigma * a_id; false (and no change) if it depends on the set numerically.
  bool add(const QpData& qp, Index id, int sigma, double dependency_tolerance);
  void drop(Index pos);
  // H p + g = N nu,  N^T p = 0  (p, g of size dim; nu of size size()).
  void solve(const QpData& qp, const double* g, double* p, double* nu);
  // The same from w = L^{-1} P g; also returns y = L^T P^T p = -(I - QQ')w, so that a
  // step d += alpha p updates w += alpha y without a triangular solve.
  void solve_w(const QpData& qp, const double* w, double* p, double* nu, double* y);
  // |L^{-1} g|^2 of the last solve.
  double last_w_norm2() const { return w_.squaredNorm(); }
  // d += the smallest step in the metric that makes every working constraint exact:
  // N'(d + delta) = sigma b (delta = L^{-T} Q R^{-T} r). Rounding of a projection.
  void make_exact(const QpData& qp, double* d);
  // The largest |bound - value| of the working constraints at d, relative to max(1, |bound|).
  double max_residual(const QpData& qp, const double* d) const;
  // bound - value of working constraint `pos` at d (the bound it is held at in *bound).
  double bound_gap(const QpData& qp, const double* d, Index pos, double* bound) const;
  // Oriented normal sigma * a_id, dense, into out (size dim).
  static void normal(const QpData& qp, Index id, int sigma, double* out);

 private:
  void grow();
  Index dim_ = 0;
  Index k_ = 0;
  Index cap_ = 0;
  Matrix q_, r_;
  Vector v_, w_, t_;
  std::vector<Index> ids_;
  std::vector<int> sig_;
  std::vector<int> state_;
};

// Primal active-set and dual (Goldfarb-Idnani) methods on one QpData.
class QpSolver {
 public:
  void setup(Index dim, Index rows);  // allocates
  // From a feasible d and an independent working set (equalities included).
  QpStatus primal(const QpData& qp, Vector& d, WorkingSet& ws, const QpSettings& s,
                  QpCounters& counters);
  // From scratch (no feasible point needed); d and ws are outputs.
  QpStatus dual(const QpData& qp, Vector& d, WorkingSet& ws, const QpSettings& s,
                QpCounters& counters);
  // Multipliers after a solve: H d + c = sum_id y[id] a_id (size dim + rows).
  const Vector& y() const { return y_; }
  void fill_multipliers(const WorkingSet& ws);
  double value(const QpData& qp, const Vector& d);  // 1/2 d'Hd + c'd
  Vector& scratch() { return g_; }

 private:
  double tol(const QpData& qp, Index id, double bound) const;
  void clear_dependent();
  Vector g_, p_, nu_, ad_, ap_, y_, n_, hd_, w_, yw_;
  // primal(): constraints that blocked a step but depend on the working set (their slope
  // along p is rounding), skipped by the ratio test until the next drop.
  std::vector<char> dependent_;
  std::vector<Index> dependent_ids_;
  double ftol_ = 1e-9;
};

// Exact Euclidean projection onto {row_lo <= A d <= row_hi, var_lo <= d <= var_hi},
// decomposed over the connected components of A's pattern (one small dual QP with
// H = I per block; variables in no row are clipped).
class BlockProjector {
 public:
  void setup(const RowMatrix& pattern, Index dim);  // allocates
  Index num_blocks() const { return static_cast<Index>(blocks_.size()); }
  // Copies A's values and the bounds of qp into the blocks.
  void refresh(const QpData& qp);
  // out = P(y0); false when some block is infeasible.
  bool project(const Vector& y0, Vector& out, const QpSettings& s, QpCounters& counters);
  // d = P(0) after refresh(qp): the feasible start of a QP strategy. Counts one
  // projection and its iterations in `counters`; false when some block is infeasible.
  bool project_origin(const QpData& qp, Vector& d, const QpSettings& s,
                      nlp::SolveCounters& counters);

 private:
  struct Block {
    std::vector<Index> vars, rows;
    QpData qp;
    WorkingSet ws;
    QpSolver solver;
    Vector d;
  };
  std::vector<Block> blocks_;
  std::vector<Index> free_vars_;
  Vector var_lo_, var_hi_, zero_;
};

}  // namespace ppfc::solvers::gpsqp
