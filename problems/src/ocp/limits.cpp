#include "limits.hpp"

#include <algorithm>
#include <cmath>

namespace ppfc::problems::detail {

using nlp::ConstVectorRef;
using nlp::Index;
using nlp::SparsityPattern;
using nlp::VectorRef;

void position_range(const PpfcOcp& ocp, int a, double& lo, double& up) {
  const auto& c = ocp.chain();
  const double margin = ocp.options().limit_margin;
  const double range = c.position_upper()[a] - c.position_lower()[a];
  const double keep = std::isfinite(range) ? margin * range : 0.0;
  lo = c.position_lower()[a] + keep;
  up = c.position_upper()[a] - keep;
}

namespace {

// Condensed: joint-major, so each joint's rows touch only its own inputs and slacks
// (block diagonal): hp position rows, hp velocity rows, then the braking row.
class CondensedJointLimits final : public nlp::ConstraintSet {
 public:
  explicit CondensedJointLimits(const PpfcOcp& ocp)
      : ConstraintSet("joint_limits", ocp.num_joints() * rows_per_joint(ocp),
                      has_position_slacks(ocp) ? std::vector<std::string>{"mu", "sigma"}
                                               : std::vector<std::string>{"mu"}),
        ocp_(ocp),
        hp_(ocp.horizon()),
        n_(ocp.num_joints()),
        braking_(has_braking_rows(ocp)),
        slacks_(has_position_slacks(ocp)),
        rho_(ocp.options().position_slack_penalty) {}
  bool is_linear() const override { return true; }

  static int rows_per_joint(const PpfcOcp& ocp) {
    return 2 * ocp.horizon() + (has_braking_rows(ocp) ? 1 : 0);
  }
  Index row_q(int a, int i) const { return a * rows_per_joint(ocp_) + (i - 1); }
  Index row_qd(int a, int i) const { return a * rows_per_joint(ocp_) + hp_ + (i - 1); }
  Index row_brake(int a) const { return a * rows_per_joint(ocp_) + 2 * hp_; }
  Index sigma_plus(int a) const { return n_ * hp_ + a; }
  Index sigma_minus(int a) const { return n_ * hp_ + n_ + a; }

  void bounds(VectorRef lower, VectorRef upper) const override {
    const auto& c = ocp_.chain();
    const auto& s = ocp_.state();
    const double dt = ocp_.options().dt;
    const double vmax_scale = 1.0 - ocp_.options().limit_margin;
    for (int a = 0; a < n_; ++a) {
      double qlo = 0.0, qup = 0.0;
      position_range(ocp_, a, qlo, qup);
      const double vmax = c.velocity_limits()[a] * vmax_scale;
      for (int i = 1; i <= hp_; ++i) {
        // Free response (mu = 0) moved to the bounds.
        const double q_free = s.q[a] + i * dt * s.qd[a];
        lower[row_q(a, i)] = qlo - q_free;
        upper[row_q(a, i)] = qup - q_free;
        lower[row_qd(a, i)] = -vmax - s.qd[a];
        upper[row_qd(a, i)] = vmax - s.qd[a];
      }
      if (braking_) {
        const double free = s.q[a] + hp_ * dt * s.qd[a] + braking_coefficient(ocp_, a) * s.qd[a];
        lower[row_brake(a)] = qlo - free;
        upper[row_brake(a)] = qup - free;
      }
    }
  }

  void evaluate(const ConstVectorRef& x, VectorRef g) override {
    const double dt = ocp_.options().dt;
    for (int a = 0; a < n_; ++a) {
      // Forced response of joint a: q_i = q_{i-1} + dt q'_{i-1} + dt^2/2 u_i, q'_i = dt sum u.
      double qsum = 0.0, vsum = 0.0;
      const double shift = slacks_ ? (x[sigma_minus(a)] - x[sigma_plus(a)]) / rho_ : 0.0;
      for (int i = 1; i <= hp_; ++i) {
        const double u = x[(i - 1) * n_ + a];
        qsum += dt * vsum + 0.5 * dt * dt * u;
        vsum += dt * u;
        g[row_q(a, i)] = qsum + shift;
        g[row_qd(a, i)] = vsum;
      }
      if (braking_) g[row_brake(a)] = qsum + braking_coefficient(ocp_, a) * vsum + shift;
    }
  }

  SparsityPattern jacobian_sparsity() const override {
    SparsityPattern p;
    p.rows = rows();
    p.cols = local_size();
    for (int a = 0; a < n_; ++a) {
      for (int i = 1; i <= hp_; ++i) {
        for (int j = 1; j <= i; ++j) p.add(row_q(a, i), (j - 1) * n_ + a);
        if (slacks_) {
          p.add(row_q(a, i), sigma_plus(a));
          p.add(row_q(a, i), sigma_minus(a));
        }
        for (int j = 1; j <= i; ++j) p.add(row_qd(a, i), (j - 1) * n_ + a);
      }
      if (braking_) {
        for (int j = 1; j <= hp_; ++j) p.add(row_brake(a), (j - 1) * n_ + a);
        if (slacks_) {
          p.add(row_brake(a), sigma_plus(a));
          p.add(row_brake(a), sigma_minus(a));
        }
      }
    }
    return p;
  }

  void jacobian_values(const ConstVectorRef&, VectorRef values) override {
    const auto& pr = ocp_.prediction();
    Index k = 0;
    for (int a = 0; a < n_; ++a) {
      for (int i = 1; i <= hp_; ++i) {
        for (int j = 1; j <= i; ++j) values[k++] = pr.dq_du(i, j);
        if (slacks_) {
          values[k++] = -1.0 / rho_;
          values[k++] = 1.0 / rho_;
        }
        for (int j = 1; j <= i; ++j) values[k++] = pr.dqd_du(i, j);
      }
      if (braking_) {
        const double c = braking_coefficient(ocp_, a);
        for (int j = 1; j <= hp_; ++j) values[k++] = pr.dq_du(hp_, j) + c * pr.dqd_du(hp_, j);
        if (slacks_) {
          values[k++] = -1.0 / rho_;
          values[k++] = 1.0 / rho_;
        }
      }
    }
  }

 private:
  const PpfcOcp& ocp_;
  int hp_, n_;
  bool braking_, slacks_;
  double rho_;  // sigma is in units of 1/rho rad (see SlackPenalty)
};

// Sparse: rows on the states s = [q_1; q'_1; ...] (and sigma): with slacks the hp
// position rows of each joint (the bounds of s are then open), then its braking row.
class SparsePositionLimits final : public nlp::ConstraintSet {
 public:
  explicit SparsePositionLimits(const PpfcOcp& ocp)
      : ConstraintSet("position_limits", ocp.num_joints() * rows_per_joint(ocp),
                      has_position_slacks(ocp) ? std::vector<std::string>{"s", "sigma"}
                                               : std::vector<std::string>{"s"}),
        ocp_(ocp),
        hp_(ocp.horizon()),
        n_(ocp.num_joints()),
        braking_(has_braking_rows(ocp)),
        slacks_(has_position_slacks(ocp)),
        rho_(ocp.options().position_slack_penalty) {}
  bool is_linear() const override { return true; }

  static int rows_per_joint(const PpfcOcp& ocp) {
    return (has_position_slacks(ocp) ? ocp.horizon() : 0) + (has_braking_rows(ocp) ? 1 : 0);
  }
  Index row(int a, int k) const { return a * rows_per_joint(ocp_) + k; }
  Index q_col(int a, int i) const { return 2 * n_ * (i - 1) + a; }
  Index qd_col(int a, int i) const { return 2 * n_ * (i - 1) + n_ + a; }
  Index sigma_plus(int a) const { return 2 * n_ * hp_ + a; }
  Index sigma_minus(int a) const { return 2 * n_ * hp_ + n_ + a; }
  int grid_rows() const { return slacks_ ? hp_ : 0; }

  void bounds(VectorRef lower, VectorRef upper) const override {
    for (int a = 0; a < n_; ++a) {
      double qlo = 0.0, qup = 0.0;
      position_range(ocp_, a, qlo, qup);
      for (int k = 0; k < rows_per_joint(ocp_); ++k) {
        lower[row(a, k)] = qlo;
        upper[row(a, k)] = qup;
      }
    }
  }

  void evaluate(const ConstVectorRef& x, VectorRef g) override {
    for (int a = 0; a < n_; ++a) {
      const double shift = slacks_ ? (x[sigma_minus(a)] - x[sigma_plus(a)]) / rho_ : 0.0;
      for (int i = 1; i <= grid_rows(); ++i) g[row(a, i - 1)] = x[q_col(a, i)] + shift;
      if (braking_) {
        g[row(a, grid_rows())] =
            x[q_col(a, hp_)] + braking_coefficient(ocp_, a) * x[qd_col(a, hp_)] + shift;
      }
    }
  }

  SparsityPattern jacobian_sparsity() const override {
    SparsityPattern p;
    p.rows = rows();
    p.cols = local_size();
    for (int a = 0; a < n_; ++a) {
      for (int k = 0; k < rows_per_joint(ocp_); ++k) {
        const bool brake = k == grid_rows();
        p.add(row(a, k), q_col(a, brake ? hp_ : k + 1));
        if (brake) p.add(row(a, k), qd_col(a, hp_));
        if (slacks_) {
          p.add(row(a, k), sigma_plus(a));
          p.add(row(a, k), sigma_minus(a));
        }
      }
    }
    return p;
  }

  void jacobian_values(const ConstVectorRef&, VectorRef values) override {
    Index v = 0;
    for (int a = 0; a < n_; ++a) {
      for (int k = 0; k < rows_per_joint(ocp_); ++k) {
        values[v++] = 1.0;
        if (k == grid_rows()) values[v++] = braking_coefficient(ocp_, a);
        if (slacks_) {
          values[v++] = -1.0 / rho_;
          values[v++] = 1.0 / rho_;
        }
      }
    }
  }

 private:
  const PpfcOcp& ocp_;
  int hp_, n_;
  bool braking_, slacks_;
  double rho_;  // sigma is in units of 1/rho rad (see SlackPenalty)
};

// The penalty rho |violation| + ... in scaled slacks sigma = rho violation (the rows
// read g - (sigma+ - sigma-) / rho): sum sigma + sum sigma^2 / 2. The linear part makes
// the penalty exact (no slack while rho exceeds the limits' multipliers); the quadratic
// one keeps the QP's Hessian positive definite in sigma. In unscaled slacks the
// gradient would be rho = 1e6 on variables at their bound, which loosens every
// multiplier-scaled convergence test, and a curvature of rho's size breaks gpsqp's
// range-space QP kernel (too ill-conditioned a Hessian metric).
class SlackPenalty final : public nlp::CostTerm {
 public:
  SlackPenalty() : CostTerm("position_limit_slack", {"sigma"}) {}
  double value(const ConstVectorRef& x) override { return x.sum() + 0.5 * x.squaredNorm(); }
  void gradient(const ConstVectorRef& x, VectorRef grad) override {
    grad = (1.0 + x.array()).matrix();
  }
  bool has_hessian() const override { return true; }
  SparsityPattern hessian_sparsity() const override {
    SparsityPattern p;
    p.rows = p.cols = local_size();
    for (Index i = 0; i < local_size(); ++i) p.add(i, i);
    return p;
  }
  void hessian_values(const ConstVectorRef&, double factor, VectorRef values) override {
    values.setConstant(factor);
  }
};

}  // namespace

double braking_coefficient(const PpfcOcp& ocp, int a) {
  const auto& c = ocp.chain();
  const double amax = c.acceleration_limits()[a];
  const double vmax = c.velocity_limits()[a] * (1.0 - ocp.options().limit_margin);
  if (!std::isfinite(amax) || !std::isfinite(vmax)) return 0.0;
  return vmax / (2.0 * amax) + 0.5 * ocp.options().dt;
}

bool has_braking_rows(const PpfcOcp& ocp) {
  const auto& o = ocp.options();
  return o.braking_constraint && o.acceleration_bounds &&
         ocp.chain().acceleration_limits().allFinite() && ocp.chain().velocity_limits().allFinite();
}

bool has_position_slacks(const PpfcOcp& ocp) {
  return ocp.options().position_slack_penalty > 0.0;
}

std::shared_ptr<nlp::ConstraintSet> make_condensed_limits(const PpfcOcp& ocp) {
  return std::make_shared<CondensedJointLimits>(ocp);
}

std::shared_ptr<nlp::ConstraintSet> make_sparse_position_limits(const PpfcOcp& ocp) {
  if (SparsePositionLimits::rows_per_joint(ocp) == 0) return nullptr;
  return std::make_shared<SparsePositionLimits>(ocp);
}

std::shared_ptr<nlp::CostTerm> make_slack_penalty() {
  return std::make_shared<SlackPenalty>();
}

void initial_slacks(const PpfcOcp& ocp, const Eigen::MatrixXd& Q, const Eigen::MatrixXd& Qd,
                    Eigen::Ref<Eigen::VectorXd> sigma) {
  const int n = ocp.num_joints(), hp = ocp.horizon();
  const bool braking = has_braking_rows(ocp);
  for (int a = 0; a < n; ++a) {
    double qlo = 0.0, qup = 0.0;
    position_range(ocp, a, qlo, qup);
    double hi = Q.row(a).maxCoeff(), lo = Q.row(a).minCoeff();
    if (braking) {
      const double b = Q(a, hp - 1) + braking_coefficient(ocp, a) * Qd(a, hp - 1);
      hi = std::max(hi, b);
      lo = std::min(lo, b);
    }
    const double rho = ocp.options().position_slack_penalty;
    sigma[a] = rho * std::max(0.0, hi - qup);
    sigma[n + a] = rho * std::max(0.0, qlo - lo);
  }
}

}  // namespace ppfc::problems::detail
