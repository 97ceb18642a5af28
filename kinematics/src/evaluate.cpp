// Forward kinematics, geometric Jacobian and second-order terms of a Chain, into a
// preallocated ChainData (no allocation on the success path).
//
// Second order (derivation in kinematics/README.md): with J_p,j and J_w,j the columns
// of the Jacobian (J_w,j = z_j for revolute joints, 0 for prismatic ones),
//   dJ_p,j/dq_l = J_w,l x J_p,j   for l < j,     J_w,j x J_p,l   for l >= j,
//   dJ_w,j/dq_l = J_w,l x J_w,j   for l < j,     0               for l >= j,
// so, column l of d(J q')/dq is
//   d(J_p q')/dq_l = J_w,l x (sum_{j>l} q'_j J_p,j) + (sum_{j<=l} q'_j J_w,j) x J_p,l,
//   d(J_w q')/dq_l = J_w,l x (sum_{j>l} q'_j J_w,j),
// O(n) with running sums.
#include "ppfc/kinematics/evaluate.hpp"

#include <cmath>
#include <string>

#include "ppfc/kinematics/error.hpp"

namespace ppfc::kinematics {
namespace {

[[noreturn]] void throw_size(const char* what, Eigen::Index expected, Eigen::Index got) {
  throw KinematicsError(std::string("expected ") + std::to_string(expected) + " " + what +
                        ", got " + std::to_string(got));
}

void check_vector(const Chain& chain, const VectorRef& v, const char* what) {
  if (v.size() != chain.num_joints()) throw_size(what, chain.num_joints(), v.size());
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) {
      throw KinematicsError(std::string(what) + "[" + std::to_string(i) + "] (joint '" +
                            chain.joints()[static_cast<std::size_t>(i)].name +
                            "') is not finite: " + std::to_string(v[i]));
    }
  }
}

void check_data(const Chain& chain, const ChainData& data) {
  if (data.num_joints != chain.num_joints() || data.jacobian.cols() != chain.num_joints()) {
    throw KinematicsError("ChainData was made for " + std::to_string(data.num_joints) +
                          " joints, the chain has " + std::to_string(chain.num_joints()));
  }
}

void pose_unchecked(const Chain& chain, ChainData& data, const VectorRef& q) {
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  const auto& canonical = chain.canonical();
  const Eigen::Index n = chain.num_joints();
  for (Eigen::Index j = 0; j < n; ++j) {
    const Chain::Canonical& c = canonical[static_cast<std::size_t>(j)];
    t.noalias() += r * c.translation;
    if (!c.identity_rotation) {
      const Eigen::Matrix3d tmp = r * c.rotation;
      r = tmp;
    }
    data.joint_axes.col(j) = r.col(2);
    data.joint_origins.col(j) = t;
    if (c.prismatic) {
      t.noalias() += q[j] * r.col(2);
    } else {
      const double cq = std::cos(q[j]);
      const double sq = std::sin(q[j]);
      const Eigen::Vector3d x = r.col(0);
      r.col(0) = cq * x + sq * r.col(1);
      r.col(1) = cq * r.col(1) - sq * x;
    }
  }
  data.position = t + r * chain.end_translation();
  data.rotation.noalias() = r * chain.end_rotation();
  data.axis = data.rotation.col(2);
  data.level = Level::kPose;
}

void jacobian_unchecked(const Chain& chain, ChainData& data, const VectorRef& q) {
  pose_unchecked(chain, data, q);
  const auto& canonical = chain.canonical();
  const Eigen::Index n = chain.num_joints();
  for (Eigen::Index j = 0; j < n; ++j) {
    const Eigen::Vector3d z = data.joint_axes.col(j);
    if (canonical[static_cast<std::size_t>(j)].prismatic) {
      data.jacobian.col(j).head<3>() = z;
      data.jacobian.col(j).tail<3>().setZero();
      data.dn_dq.col(j).setZero();
    } else {
      data.jacobian.col(j).head<3>() = z.cross(data.position - data.joint_origins.col(j));
      data.jacobian.col(j).tail<3>() = z;
      data.dn_dq.col(j) = z.cross(data.axis);
    }
  }
  data.level = Level::kJacobian;
}

}  // namespace

ChainData::ChainData(const Chain& chain)
    : num_joints(chain.num_joints()),
      joint_axes(3, chain.num_joints()),
      joint_origins(3, chain.num_joints()),
      jacobian(6, chain.num_joints()),
      dn_dq(3, chain.num_joints()),
      djp_qd_dq(3, chain.num_joints()),
      djw_qd_dq(3, chain.num_joints()) {
  joint_axes.setZero();
  joint_origins.setZero();
  jacobian.setZero();
  dn_dq.setZero();
  djp_qd_dq.setZero();
  djw_qd_dq.setZero();
}

Eigen::Isometry3d ChainData::tool_pose() const {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = rotation;
  pose.translation() = position;
  return pose;
}

void compute_pose(const Chain& chain, ChainData& data, const VectorRef& q) {
  check_data(chain, data);
  check_vector(chain, q, "joint positions q");
  pose_unchecked(chain, data, q);
}

void compute_jacobian(const Chain& chain, ChainData& data, const VectorRef& q) {
  check_data(chain, data);
  check_vector(chain, q, "joint positions q");
  jacobian_unchecked(chain, data, q);
}

void compute_second_order(const Chain& chain, ChainData& data, const VectorRef& q,
                          const VectorRef& qd) {
  check_data(chain, data);
  check_vector(chain, q, "joint positions q");
  check_vector(chain, qd, "joint velocities qd");
  jacobian_unchecked(chain, data, q);
  const Eigen::Index n = chain.num_joints();
  const auto jp = data.jacobian.topRows<3>();
  const auto jw = data.jacobian.bottomRows<3>();
  data.linear_velocity.noalias() = jp * qd;
  data.angular_velocity.noalias() = jw * qd;
  // Forward pass: prefix sums W(l) = sum_{j<=l} q'_j J_w,j.
  Eigen::Vector3d prefix_w = Eigen::Vector3d::Zero();
  for (Eigen::Index l = 0; l < n; ++l) {
    prefix_w.noalias() += qd[l] * jw.col(l);
    data.djp_qd_dq.col(l) = prefix_w.cross(jp.col(l));
  }
  // Backward pass: suffix sums S(l) = sum_{j>l} q'_j J_j.
  Eigen::Vector3d suffix_p = Eigen::Vector3d::Zero();
  Eigen::Vector3d suffix_w = Eigen::Vector3d::Zero();
  for (Eigen::Index l = n - 1; l >= 0; --l) {
    const Eigen::Vector3d w_l = jw.col(l);
    data.djp_qd_dq.col(l) += w_l.cross(suffix_p);
    data.djw_qd_dq.col(l) = w_l.cross(suffix_w);
    suffix_p.noalias() += qd[l] * jp.col(l);
    suffix_w.noalias() += qd[l] * jw.col(l);
  }
  data.level = Level::kSecondOrder;
}

Eigen::Isometry3d tool_pose(const Chain& chain, const Eigen::VectorXd& q) {
  ChainData data(chain);
  compute_pose(chain, data, q);
  return data.tool_pose();
}

}  // namespace ppfc::kinematics
