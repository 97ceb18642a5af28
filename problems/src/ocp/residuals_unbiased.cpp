// ppfc's forms of the axis and joint-velocity terms (docs/ocp.md, "Unbiased forms"),
// the progress joint velocity they read, and the default cost that selects the forms.
#include <Eigen/Cholesky>

#include <stdexcept>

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

void progress_joint_velocity(const kinematics::Chain& chain, kinematics::ChainData& kin,
                             const Path& path, AxisInterpolation interpolation,
                             const Eigen::VectorXd& q, std::span<const std::size_t> segments,
                             double v_d, Eigen::MatrixXd& qd_d) {
  kinematics::compute_jacobian(chain, kin, q);
  Eigen::Matrix<double, 6, 6> JJt = kin.jacobian.lazyProduct(kin.jacobian.transpose());
  JJt.diagonal().array() += kProgressDamping * kProgressDamping;
  const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(JJt);
  for (std::size_t i = 0; i < segments.size(); ++i) {
    // The twist of a tool moving at v_d along e_k with its axis turning as n_d does: per
    // step, so that the reference turns with the path where the prediction does.
    const LocalGeometry g = path.local_geometry(segments[i], kin.position, interpolation);
    Eigen::Matrix<double, 6, 1> twist;
    twist.head<3>() = v_d * g.e;
    twist.tail<3>() = v_d * g.n_d.cross(g.dn_d_dp * g.e);
    const Eigen::Matrix<double, 6, 1> y = ldlt.solve(twist);
    qd_d.col(static_cast<Eigen::Index>(i)).noalias() = kin.jacobian.transpose() * y;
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
