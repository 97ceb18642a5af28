// ppfc's forms of the axis and joint-velocity terms (docs/ocp.md, "Unbiased forms"),
// the progress joint velocity they read, and the default cost that selects the forms.
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "ppfc/problems/residuals.hpp"

namespace ppfc::problems {

namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d m;
  m << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return m;
}

// Damping of the progress joint velocity's least squares [m, rad]: small against the
// Panda's singular values on the process paths (~0.1), so q'_d realises the twist.
constexpr double kProgressDamping = 1e-4;
// Below this smallest singular value of the free joints' Jacobian the damping grows to
// it (at a singularity): 0.05 against the Panda's ~0.2 on the process paths.
constexpr double kSingularBand = 0.05;

}  // namespace

const char* to_string(AxisTerm t) {
  return t == AxisTerm::kAlignment ? "axis_alignment" : "axis_cross";
}

AxisTerm axis_term_from_string(const std::string& name) {
  if (name == "axis_alignment") return AxisTerm::kAlignment;
  if (name == "axis_cross") return AxisTerm::kCross;
  throw std::invalid_argument("unknown axis term '" + name +
                              "' (known: axis_alignment, axis_cross)");
}

const char* to_string(VelocityTerm t) {
  return t == VelocityTerm::kJointVelocity ? "joint_velocity" : "joint_velocity_deviation";
}

VelocityTerm velocity_term_from_string(const std::string& name) {
  if (name == "joint_velocity") return VelocityTerm::kJointVelocity;
  if (name == "joint_velocity_deviation") return VelocityTerm::kDeviation;
  throw std::invalid_argument("unknown velocity term '" + name +
                              "' (known: joint_velocity, joint_velocity_deviation)");
}

// --- axis_cross: r = n x n_d(p) ---------------------------------------------------------
// |r| = sin(angle): the cost k_n |r|^2 is quadratic in the angle, so its pull does not
// vanish near alignment as (1 - n . n_d)^2 (quartic) does.
// dr/dq = dn/dq x n_d + n x (dn_d/dp J_p) = -[n_d]x dn/dq + [n]x dn_d/dp J_p.

void AxisCrossResidual::calc(const StageContext&, const StageData& d,
                             Eigen::Ref<Eigen::VectorXd> r) const {
  r = d.kin.axis.cross(d.geometry.n_d);
}

void AxisCrossResidual::calc_diff(const StageContext&, const StageData& d, StagePartials& J) const {
  const Eigen::Matrix3d through_path = skew(d.kin.axis) * d.geometry.dn_d_dp;
  J.dq.noalias() = -skew(d.geometry.n_d) * d.kin.dn_dq;
  J.dq.noalias() += through_path * d.kin.jacobian.topRows<3>();
}

// --- joint_velocity_deviation: r = q'_i - q'_d ---------------------------------------------
// The letter's q' pulls every joint velocity to zero, the progress too: at k_q = 0.1 the
// tool runs 4.5 % slow. q'_d is constant during a solve, so r is affine in q'_i.

void JointVelocityDeviationResidual::calc(const StageContext& ctx, const StageData& d,
                                          Eigen::Ref<Eigen::VectorXd> r) const {
  r = d.qd - ctx.qd_d.col(d.step - 1);
}

void JointVelocityDeviationResidual::calc_diff(const StageContext&, const StageData&,
                                               StagePartials& J) const {
  J.dqd.setIdentity();
}

ProgressJointVelocity::ProgressJointVelocity(const kinematics::Chain& chain, Eigen::VectorXd lower,
                                             Eigen::VectorXd upper, double horizon)
    : kin_(chain),
      lower_(std::move(lower)),
      upper_(std::move(upper)),
      vmax_(chain.velocity_limits()),
      horizon_(horizon) {
  const Eigen::Index n = chain.num_joints();
  if (lower_.size() != n || upper_.size() != n || vmax_.size() != n) {
    throw std::invalid_argument("ProgressJointVelocity: limits sized unlike the chain");
  }
  if (!(horizon_ > 0.0)) throw std::invalid_argument("ProgressJointVelocity: horizon <= 0");
  for (Eigen::Index a = 0; a < n; ++a) {
    if (!(vmax_[a] > 0.0)) vmax_[a] = std::numeric_limits<double>::infinity();  // unknown
  }
  lo_.resize(n);
  up_.resize(n);
  w_.resize(n);
  fixed_.resize(n);
  task_.resize(5, n);
  jw_.resize(5, n);
  w_.setOnes();
}

void ProgressJointVelocity::factor() {
  jw_.noalias() = task_ * w_.asDiagonal();
  Matrix5 JJt = jw_.lazyProduct(task_.transpose());
  // Variable damping (Chiaverini 1994): where the joints left free are near singular,
  // the plain least squares asks them for rad/s to give mm/s; q'_d then leaves the
  // direction it cannot realise.
  eigen_.compute(JJt, Eigen::EigenvaluesOnly);
  const double s2 = std::max(0.0, eigen_.eigenvalues()[0]);
  double damping2 = kProgressDamping * kProgressDamping;
  if (s2 < kSingularBand * kSingularBand) {
    damping2 += (1.0 - s2 / (kSingularBand * kSingularBand)) * kSingularBand * kSingularBand;
  }
  JJt.diagonal().array() += damping2;
  ldlt_.compute(JJt);
}

void ProgressJointVelocity::compute(const kinematics::Chain& chain, const Path& path,
                                    AxisInterpolation interpolation, const Eigen::VectorXd& q,
                                    std::span<const std::size_t> segments, double v_d,
                                    Eigen::MatrixXd& qd_d) {
  kinematics::compute_jacobian(chain, kin_, q);
  const Eigen::Index n = q.size();
  // The task has five DoF: the tool's velocity and the rotation of its axis. The spin
  // about the axis is free (no term reads it), so a pinned wrist joint leaves the arm
  // still redundant instead of singular.
  const Eigen::Vector3d b1 = kin_.axis.unitOrthogonal(), b2 = kin_.axis.cross(b1);
  task_.topRows<3>() = kin_.jacobian.topRows<3>();
  task_.row(3).noalias() = b1.transpose() * kin_.jacobian.bottomRows<3>();
  task_.row(4).noalias() = b2.transpose() * kin_.jacobian.bottomRows<3>();
  // The constant velocity each joint can keep over the horizon inside its range: what
  // q'_d may ask of it (never towards a limit already passed).
  for (Eigen::Index a = 0; a < n; ++a) {
    up_[a] = std::min(vmax_[a], std::max(0.0, (upper_[a] - q[a]) / horizon_));
    lo_[a] = std::max(-vmax_[a], std::min(0.0, (lower_[a] - q[a]) / horizon_));
  }
  saturations_ = 0;
  bool all_free = false;  // ldlt_ holds the factor with every joint free
  for (std::size_t i = 0; i < segments.size(); ++i) {
    // The twist of a tool moving at v_d along e_k with its axis turning as n_d does: per
    // step, so that the reference turns with the path where the prediction does.
    const LocalGeometry g = path.local_geometry(segments[i], kin_.position, interpolation);
    const Eigen::Vector3d turn = v_d * g.n_d.cross(g.dn_d_dp * g.e);
    Eigen::Matrix<double, 5, 1> twist;
    twist << v_d * g.e, b1.dot(turn), b2.dot(turn);
    auto col = qd_d.col(static_cast<Eigen::Index>(i));
    fixed_.setZero();
    if (!all_free) {
      w_.setOnes();
      factor();
      all_free = true;
    }
    // Each pass saturates the free joint that overshoots its room the most (relative to
    // its velocity): at most n passes.
    for (Eigen::Index pass = 0; pass <= n; ++pass) {
      Eigen::Matrix<double, 5, 1> rhs = twist;
      rhs.noalias() -= task_ * fixed_;
      const Eigen::Matrix<double, 5, 1> y = ldlt_.solve(rhs);
      col.noalias() = jw_.transpose() * y;
      col += fixed_;
      Eigen::Index worst = -1;
      double worst_excess = 0.0;
      for (Eigen::Index a = 0; a < n; ++a) {
        if (w_[a] == 0.0) continue;
        const double over = std::max(col[a] - up_[a], lo_[a] - col[a]);
        if (over > 0.0 && over / std::abs(col[a]) > worst_excess) {
          worst = a;
          worst_excess = over / std::abs(col[a]);
        }
      }
      if (worst < 0) break;
      w_[worst] = 0.0;
      fixed_[worst] = std::clamp(col[worst], lo_[worst], up_[worst]);
      ++saturations_;
      all_free = false;
      factor();
    }
  }
}

std::vector<WeightedResidual> default_cost_terms(const OcpOptions& o) {
  std::vector<WeightedResidual> terms = paper_cost_terms(o.weights);
  for (WeightedResidual& t : terms) {
    const std::string name = t.residual->name();
    if (name == "axis_alignment" && o.axis_term == AxisTerm::kCross) {
      t = {std::make_shared<AxisCrossResidual>(), o.weights.axis_cross};
    } else if (name == "joint_velocity" && o.velocity_term == VelocityTerm::kDeviation) {
      t = {std::make_shared<JointVelocityDeviationResidual>(), o.weights.joint_velocity_deviation};
    }
  }
  return terms;
}

}  // namespace ppfc::problems
