#include "ppfc/problems/residuals.hpp"

#include <memory>

namespace ppfc::problems {

StageData::StageData(const kinematics::Chain& chain) : kin(chain) {
  const int n = chain.num_joints();
  q.setZero(n);
  qd.setZero(n);
  u.setZero(n);
  u_prev.setZero(n);
}

// --- lateral error (eqs. 10-12): r = w_k . (p - p_d,k), dr/dq = w_k^T J_p -------------

void LateralErrorResidual::calc(const StageContext&, const StageData& d,
                                Eigen::Ref<Eigen::VectorXd> r) const {
  r[0] = d.geometry.lateral_error;
}

void LateralErrorResidual::calc_diff(const StageContext&, const StageData& d,
                                     StagePartials& J) const {
  J.dq.row(0).noalias() = d.geometry.w.transpose() * d.kin.jacobian.topRows<3>();
}

// --- axis alignment (eq. 12): r = 1 - n . n_d(p) ------------------------------------------
// dr/dq = -(n_d^T dn/dq + n^T dn_d/dp J_p): n_d moves with the progress along segment k.

void AxisAlignmentResidual::calc(const StageContext&, const StageData& d,
                                 Eigen::Ref<Eigen::VectorXd> r) const {
  r[0] = 1.0 - d.kin.axis.dot(d.geometry.n_d);
}

void AxisAlignmentResidual::calc_diff(const StageContext&, const StageData& d,
                                      StagePartials& J) const {
  const Eigen::RowVector3d through_path = d.kin.axis.transpose() * d.geometry.dn_d_dp;
  J.dq.row(0).noalias() = -d.geometry.n_d.transpose() * d.kin.dn_dq;
  J.dq.row(0).noalias() -= through_path * d.kin.jacobian.topRows<3>();
}

// --- tangential speed (eq. 13): r = e_k . J_p q' - v_d ---------------------------------------
// dr/dq = e_k^T d(J_p q')/dq (second-order kinematics), dr/dq' = e_k^T J_p.

void TangentialSpeedResidual::calc(const StageContext& ctx, const StageData& d,
                                   Eigen::Ref<Eigen::VectorXd> r) const {
  r[0] = d.geometry.e.dot(d.kin.linear_velocity) - ctx.v_d;
}

void TangentialSpeedResidual::calc_diff(const StageContext&, const StageData& d,
                                        StagePartials& J) const {
  J.dq.row(0).noalias() = d.geometry.e.transpose() * d.kin.djp_qd_dq;
  J.dqd.row(0).noalias() = d.geometry.e.transpose() * d.kin.jacobian.topRows<3>();
}

// --- smoothing terms (eq. 4) --------------------------------------------------------------------

void InputResidual::calc(const StageContext&, const StageData& d,
                         Eigen::Ref<Eigen::VectorXd> r) const {
  r = d.u;
}

void InputResidual::calc_diff(const StageContext&, const StageData&, StagePartials& J) const {
  J.du.setIdentity();
}

void InputRateResidual::calc(const StageContext&, const StageData& d,
                             Eigen::Ref<Eigen::VectorXd> r) const {
  r = d.u - d.u_prev;
}

void InputRateResidual::calc_diff(const StageContext&, const StageData&, StagePartials& J) const {
  J.du.setIdentity();
  J.du_prev = -Eigen::MatrixXd::Identity(J.du.rows(), J.du.cols());
}

void JointVelocityResidual::calc(const StageContext&, const StageData& d,
                                 Eigen::Ref<Eigen::VectorXd> r) const {
  r = d.qd;
}

void JointVelocityResidual::calc_diff(const StageContext&, const StageData&,
                                      StagePartials& J) const {
  J.dqd.setIdentity();
}

std::vector<WeightedResidual> paper_cost_terms(const OcpWeights& w) {
  return {
      {std::make_shared<LateralErrorResidual>(), w.lateral_error},
      {std::make_shared<AxisAlignmentResidual>(), w.axis_alignment},
      {std::make_shared<TangentialSpeedResidual>(), w.tangential_speed},
      {std::make_shared<InputResidual>(), w.input},
      {std::make_shared<InputRateResidual>(), w.input_rate},
      {std::make_shared<JointVelocityResidual>(), w.joint_velocity},
  };
}

}  // namespace ppfc::problems
