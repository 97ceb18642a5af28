#pragma once
// Stage residuals: the plug-in unit of the PPFC cost (Crocoddyl's residual -> cost
// layering). A residual is a small class that, at one prediction step i, reads what it
// declares (joint positions q_i, velocities q'_i, inputs u_i and u_{i-1}, the tool pose
// and Jacobians, the path geometry at the frozen segment k_i) and returns its value
// (calc) and its partial derivatives with respect to q_i, q'_i, u_i and u_{i-1}
// (calc_diff). The OCP turns it into a weighted least-squares term
//     weight * sum_i |r_i|^2
// and maps the partials through the prediction (condensed or sparse formulation), so
// the problem offers gradient and Gauss-Newton Hessian without the residual knowing
// which formulation is used.
#include <Eigen/Core>

#include <memory>
#include <string>

#include "ppfc/kinematics/evaluate.hpp"
#include "ppfc/problems/path.hpp"

namespace ppfc::problems {

// What a residual reads (bit flags).
enum StageInput : unsigned {
  kReadsQ = 1u << 0,                 // q_i (directly or through the tool pose)
  kReadsQd = 1u << 1,                // q'_i
  kReadsU = 1u << 2,                 // u_i
  kReadsUPrev = 1u << 3,             // u_{i-1} (u_0: the input applied in the previous period)
  kReadsProgressVelocity = 1u << 4,  // StageContext::qd_d (the OCP then computes it)
};

// Everything known at prediction step i (1-based) of the current evaluation.
struct StageData {
  int step = 0;
  Eigen::VectorXd q, qd, u, u_prev;
  kinematics::ChainData kin;  // at q_i (and q'_i for the second-order terms)
  std::size_t k = 0;          // frozen segment index k_i
  LocalGeometry geometry;     // path geometry at p(q_i) on segment k_i

  explicit StageData(const kinematics::Chain& chain);
};

// Quantities common to all steps.
struct StageContext {
  const Path* path = nullptr;
  double dt = 0.0;
  double v_d = 0.0;
  int hp = 0;
  // Column i-1: the joint velocity that realises v_d along segment k_i at the measured
  // state (progress_joint_velocity), n x hp; only if a term reads kReadsProgressVelocity.
  Eigen::MatrixXd qd_d;
};

// Partial derivatives of a stage residual (dimension x n each). Only the blocks the
// residual reads are used; the others are ignored.
struct StagePartials {
  Eigen::MatrixXd dq, dqd, du, du_prev;
  void resize(int dimension, int n) {
    dq.setZero(dimension, n);
    dqd.setZero(dimension, n);
    du.setZero(dimension, n);
    du_prev.setZero(dimension, n);
  }
};

class StageResidual {
 public:
  virtual ~StageResidual() = default;
  // The name of the cost term ("lateral_error", ...).
  virtual std::string name() const = 0;
  // Residuals per stage for an arm of n joints.
  virtual int dimension(int n) const = 0;
  virtual unsigned reads() const = 0;
  // The kinematic quantities calc/calc_diff need at q_i.
  virtual kinematics::Level kinematics_level() const { return kinematics::Level::kNone; }
  // True if the residual is affine in (q_i, q'_i, u_i, u_{i-1}): its Gauss-Newton Hessian
  // is then exact.
  virtual bool is_affine() const { return false; }
  // True if every partial block is diagonal (dimension(n) == n, residual entry a depends
  // on joint a only): the OCP then declares only the diagonal entries, which keeps the
  // Jacobian and Gauss-Newton assembly sparse.
  virtual bool diagonal_partials() const { return false; }
  // Residual r (size dimension(n)).
  virtual void calc(const StageContext& ctx, const StageData& d,
                    Eigen::Ref<Eigen::VectorXd> r) const = 0;
  // Partials at the same point (called right after calc at that point).
  virtual void calc_diff(const StageContext& ctx, const StageData& d, StagePartials& J) const = 0;
};

// A residual with its weight: one cost term of the OCP.
struct WeightedResidual {
  std::shared_ptr<const StageResidual> residual;
  double weight = 1.0;
};

}  // namespace ppfc::problems
