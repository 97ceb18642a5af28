// The PPFC path terms through the modelling layer: tool kinematics as an external node,
// residuals as expressions (expr_path_terms.hpp).
#include "ppfc/problems/expr_path_terms.hpp"

#include <algorithm>

namespace ppfc::problems {

// --- the external node: F(q, q') = (p, n, J_p q') ----------------------------------------

ToolKinematicsFunction::ToolKinematicsFunction(const kinematics::Chain& chain, bool velocity)
    : chain_(&chain),
      n_(chain.num_joints()),
      velocity_(velocity),
      kin_(chain),
      q_(Eigen::VectorXd::Zero(n_)),
      qd_(Eigen::VectorXd::Zero(n_)) {}

void ToolKinematicsFunction::update(const double* u) {
  const Eigen::Map<const Eigen::VectorXd> q(u, n_), qd(u + n_, n_);
  if (valid_ && q == q_ && qd == qd_) return;
  q_ = q;
  qd_ = qd;
  if (velocity_) {
    kinematics::compute_second_order(*chain_, kin_, q_, qd_);
  } else {
    kinematics::compute_jacobian(*chain_, kin_, q_);
  }
  valid_ = true;
}

void ToolKinematicsFunction::eval(const double* u, double* y) {
  update(u);
  Eigen::Map<Eigen::Matrix<double, 6, 1>>(y) << kin_.position, kin_.axis;
  if (velocity_) Eigen::Map<Eigen::Vector3d>(y + 6) = kin_.linear_velocity;
}

void ToolKinematicsFunction::jacobian(const double* u, double* J) {
  update(u);
  // Row-major outputs x 2n: Eigen's column-major map of the transpose.
  Eigen::Map<Eigen::MatrixXd> Jt(J, 2 * n_, num_outputs());
  Jt.setZero();
  const auto Jp = kin_.jacobian.topRows<3>();
  Jt.block(0, 0, n_, 3) = Jp.transpose();
  Jt.block(0, 3, n_, 3) = kin_.dn_dq.transpose();
  if (!velocity_) return;
  Jt.block(0, 6, n_, 3) = kin_.djp_qd_dq.transpose();
  Jt.block(n_, 6, n_, 3) = Jp.transpose();
}

// --- the residuals ----------------------------------------------------------------------------

namespace {

using nlp::Expr;
using Vec3 = Eigen::Matrix<Expr, 3, 1>;

Vec3 parameter3(int first) {
  return Vec3(Expr::parameter(first), Expr::parameter(first + 1), Expr::parameter(first + 2));
}

}  // namespace

ExprPathTerms::ExprPathTerms(const kinematics::Chain& chain)
    : n_(chain.num_joints()), p_(kNumParameters, 0.0), x_(static_cast<std::size_t>(2 * n_), 0.0) {
  nlp::ExprVector x(2 * n_);
  for (int j = 0; j < 2 * n_; ++j) x[j] = Expr::variable(j);
  const nlp::ExprVector y = nlp::call(std::make_shared<ToolKinematicsFunction>(chain), x);
  const Vec3 p = y.segment<3>(0), n = y.segment<3>(3), v = y.segment<3>(6);
  const Vec3 p_d = parameter3(0), e = parameter3(3), w = parameter3(6), n0 = parameter3(9),
             r_x_n0 = parameter3(12), r = parameter3(15);
  const Expr r_dot_n0 = Expr::parameter(18), theta_per_length = Expr::parameter(19),
             v_d = Expr::parameter(20);
  const Vec3 dp = p - p_d;
  // Eq. 7 extrapolated, Rodrigues: n_d = n0 cos a + (r x n0) sin a + r (r . n0)(1 - cos a).
  const Expr a = theta_per_length * e.dot(dp);
  const Expr c = cos(a), s = sin(a);
  const Vec3 n_d = n0 * c + r_x_n0 * s + r * (r_dot_n0 * (1.0 - c));
  r_ = {w.dot(dp), 1.0 - n.dot(n_d), e.dot(v) - v_d};
  tapes_ = StageResidualTapes(r_, n_, kNumParameters);
}

void ExprPathTerms::segment_parameters(const Segment& s, double v_d, double* p) {
  Eigen::Map<Eigen::Matrix<double, kNumParameters, 1>> out(p);
  out << s.p, s.e, s.w, s.n, s.r.cross(s.n), s.r, s.r.dot(s.n), s.theta / s.length, v_d;
}

void ExprPathTerms::calc(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                         Eigen::Ref<Eigen::Vector3d> r) {
  std::copy(q.data(), q.data() + n_, x_.begin());
  std::copy(qd.data(), qd.data() + n_, x_.begin() + n_);
  tapes_.residual.evaluate(x_.data(), p_.data(), nullptr, r.data());
}

void ExprPathTerms::calc_diff(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                              Eigen::Ref<Eigen::MatrixXd> dr_dq,
                              Eigen::Ref<Eigen::MatrixXd> dr_dqd) {
  std::copy(q.data(), q.data() + n_, x_.begin());
  std::copy(qd.data(), qd.data() + n_, x_.begin() + n_);
  tapes_.jacobian(x_.data(), p_.data(), dr_dq, dr_dqd);
}

// --- compiled residuals ------------------------------------------------------------------------

StageResidualTapes::StageResidualTapes(const std::vector<nlp::Expr>& r, int num_joints,
                                       int num_parameters)
    : n(num_joints) {
  std::vector<nlp::Expr> entries;
  for (std::size_t i = 0; i < r.size(); ++i) {
    const nlp::SparseGradient g = nlp::gradient(r[i]);
    for (std::size_t k = 0; k < g.index.size(); ++k) {
      row.push_back(static_cast<int>(i));
      col.push_back(g.index[k]);
      entries.push_back(g.value[k]);
    }
  }
  residual = nlp::Tape(r, 2 * n, num_parameters, 0);
  jacobian_tape = nlp::Tape(entries, 2 * n, num_parameters, 0);
  values.assign(entries.size(), 0.0);
}

void StageResidualTapes::jacobian(const double* x, const double* p,
                                  Eigen::Ref<Eigen::MatrixXd> dr_dq,
                                  Eigen::Ref<Eigen::MatrixXd> dr_dqd) {
  jacobian_tape.evaluate(x, p, nullptr, values.data());
  dr_dq.setZero();
  dr_dqd.setZero();
  for (std::size_t k = 0; k < values.size(); ++k) {
    if (col[k] < n) {
      dr_dq(row[k], col[k]) = values[k];
    } else {
      dr_dqd(row[k], col[k] - n) = values[k];
    }
  }
}

}  // namespace ppfc::problems
