#pragma once
// Evaluation of a Chain (Pinocchio-style model/data split): ChainData is a workspace
// created once from a Chain; the compute_* functions fill it and allocate nothing.
//
// Conventions (all in the base link frame):
//   position p, rotation R (tool frame -> base), tool axis n = R.col(2);
//   jacobian J = [J_p; J_w] (6 x n), p' = J_p q', w = J_w q', at the tool point;
//   dn_dq (3 x n): column j = J_w,j x n;
//   djp_qd_dq (3 x n) = d(J_p(q) q')/dq for the given q' (q' held constant);
//   djw_qd_dq (3 x n) = d(J_w(q) q')/dq.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "ppfc/kinematics/chain.hpp"

namespace ppfc::kinematics {

// What a ChainData currently holds; each level includes the ones below it.
enum class Level { kNone = 0, kPose = 1, kJacobian = 2, kSecondOrder = 3 };

struct ChainData {
  explicit ChainData(const Chain& chain);

  int num_joints = 0;
  Level level = Level::kNone;

  // Joint axes z_j and joint origins o_j (points on the axes), base frame.
  Eigen::Matrix3Xd joint_axes;
  Eigen::Matrix3Xd joint_origins;

  // Tool pose.
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();

  // Level::kJacobian.
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian;
  Eigen::Matrix3Xd dn_dq;

  // Level::kSecondOrder, for the q' passed to compute_second_order.
  Eigen::Vector3d linear_velocity = Eigen::Vector3d::Zero();   // J_p q'
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  // J_w q'
  Eigen::Matrix3Xd djp_qd_dq;
  Eigen::Matrix3Xd djw_qd_dq;

  Eigen::Isometry3d tool_pose() const;
};

using VectorRef = Eigen::Ref<const Eigen::VectorXd>;

// Tool pose (position, rotation, axis) and the joint axes / origins.
void compute_pose(const Chain& chain, ChainData& data, const VectorRef& q);
// compute_pose + geometric Jacobian + dn/dq.
void compute_jacobian(const Chain& chain, ChainData& data, const VectorRef& q);
// compute_jacobian + J_p q', J_w q', d(J_p q')/dq, d(J_w q')/dq.
void compute_second_order(const Chain& chain, ChainData& data, const VectorRef& q,
                          const VectorRef& qd);

// Convenience (allocates): tool pose at q.
Eigen::Isometry3d tool_pose(const Chain& chain, const Eigen::VectorXd& q);

}  // namespace ppfc::kinematics
