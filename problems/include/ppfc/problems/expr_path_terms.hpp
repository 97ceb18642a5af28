#pragma once
// The path terms of the PPFC cost written in the modelling layer (ppfc/nlp/expr.hpp):
// the kinematics enter the expression graph as one external function node with its own
// derivatives (ToolKinematicsFunction), the residuals around it are expressions:
//   lateral_error     r = w_k . (p(q) - p_d,k)                      (eq. 12, k_d)
//   axis_alignment    r = 1 - n(q) . n_d(p(q)),                     (eq. 12, k_a)
//                     n_d = R(r_k, gamma theta_k) n_d,k, gamma = e_k . (p - p_d,k) / dp_k
//                     (eq. 7 extrapolated: AxisInterpolation::kExtrapolated)
//   tangential_speed  r = e_k . J_p(q) q' - v_d                     (eq. 13, k_v)
// at one prediction step with segment k frozen. The variables are x = (q, q'), the
// parameters the segment's data (segment_parameters), so one compiled tape serves every
// segment. The hand-derived counterparts are in residuals.hpp; the two agree to rounding
// (tests/expr/test_expr_path_terms.cpp) and bench/expr measures the cost of the layer.
#include <Eigen/Core>

#include <memory>
#include <string>
#include <vector>

#include "ppfc/kinematics/chain.hpp"
#include "ppfc/kinematics/evaluate.hpp"
#include "ppfc/nlp/expr_external.hpp"
#include "ppfc/nlp/expr_tape.hpp"
#include "ppfc/problems/path.hpp"

namespace ppfc::problems {

// F(q, q') = (p(q), n(q), J_p(q) q'): 2n inputs, 9 outputs, Jacobian
//   [J_p 0; dn/dq 0; d(J_p q')/dq J_p]  (the (p, n) rows do not depend on q').
// The kinematics are computed once per (q, q'): the value and the Jacobian at the same
// point share them, as the hand-derived terms share one StageData. With velocity =
// false only (p, n) (6 outputs, first-order kinematics) for terms that do not read q'.
class ToolKinematicsFunction final : public nlp::ExternalFunction {
 public:
  explicit ToolKinematicsFunction(const kinematics::Chain& chain, bool velocity = true);
  std::string name() const override { return velocity_ ? "tool_kinematics" : "tool_pose"; }
  int num_inputs() const override { return 2 * n_; }
  int num_outputs() const override { return velocity_ ? 9 : 6; }
  bool jacobian_nonzero(int output, int input) const override { return input < n_ || output >= 6; }
  void eval(const double* u, double* y) override;
  void jacobian(const double* u, double* J) override;

 private:
  void update(const double* u);
  const kinematics::Chain* chain_;
  int n_;
  bool velocity_;
  kinematics::ChainData kin_;
  Eigen::VectorXd q_, qd_;
  bool valid_ = false;
};

// Residuals r(x; p) of one step, x = (q, q') (2n variables), compiled once: the
// residual tape, and the Jacobian tape of dr/dx's structural nonzeros (row, col).
struct StageResidualTapes {
  StageResidualTapes() = default;
  StageResidualTapes(const std::vector<nlp::Expr>& r, int n, int num_parameters);
  // dr/dq and dr/dq' (both zeroed first; rows x n) from the Jacobian tape at (x, p).
  void jacobian(const double* x, const double* p, Eigen::Ref<Eigen::MatrixXd> dr_dq,
                Eigen::Ref<Eigen::MatrixXd> dr_dqd);
  int n = 0;
  std::vector<int> row, col;
  nlp::Tape residual, jacobian_tape;
  std::vector<double> values;
};

// The three path residuals as expressions, their Jacobian in (q, q') and compiled tapes.
class ExprPathTerms {
 public:
  // Parameter layout: p_d,k, e_k, w_k, n_d,k, r_k x n_d,k, r_k (3 each), r_k . n_d,k,
  // theta_k / dp_k, v_d (the products of Rodrigues' formula are constant per segment).
  static constexpr int kNumParameters = 21;

  explicit ExprPathTerms(const kinematics::Chain& chain);

  // Residuals (lateral_error, axis_alignment, tangential_speed) in x = (q, q').
  const std::vector<nlp::Expr>& residuals() const { return r_; }
  int num_variables() const { return 2 * n_; }
  // The parameters of segment s (kNumParameters values).
  static void segment_parameters(const Segment& s, double v_d, double* p);
  void set_segment(const Segment& s, double v_d) { segment_parameters(s, v_d, p_.data()); }
  const std::vector<double>& parameters() const { return p_; }

  // r (3) at (q, q').
  void calc(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, Eigen::Ref<Eigen::Vector3d> r);
  // Partials (3 x n each) at (q, q'); dr_dqd has only the tangential speed's row.
  void calc_diff(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                 Eigen::Ref<Eigen::MatrixXd> dr_dq, Eigen::Ref<Eigen::MatrixXd> dr_dqd);
  // Instructions of the residual and Jacobian tapes.
  std::size_t residual_instructions() const { return tapes_.residual.instructions(); }
  std::size_t jacobian_instructions() const { return tapes_.jacobian_tape.instructions(); }

 private:
  int n_;
  std::vector<nlp::Expr> r_;
  StageResidualTapes tapes_;
  std::vector<double> p_, x_;
};

}  // namespace ppfc::problems
