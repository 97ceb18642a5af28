#pragma once
// The OCP's default axis term written in the modelling layer (ppfc/nlp/expr.hpp):
//   axis_cross with AxisInterpolation::kBlended    r = n(q) x n_d(p(q))   (3 rows, k_n)
// n_d is eq. 7 extrapolated on the frozen segment k and, inside a corner's window, the C1
// blend with the neighbour segment's (path_blend.cpp, docs/ocp.md): both corners of k and
// all three extrapolations are in the graph, and the window is chosen by step() nodes
// (zero derivative), exactly as detail::blended_axis branches. The kinematics enter as
// the external node ToolKinematicsFunction (expr_path_terms.hpp), first order (p, n). One compiled
// tape serves every segment: the segment, its neighbours and its corners are parameters.
#include <Eigen/Core>

#include <vector>

#include "ppfc/kinematics/chain.hpp"
#include "ppfc/nlp/expr.hpp"
#include "ppfc/nlp/expr_tape.hpp"
#include "ppfc/problems/expr_path_terms.hpp"
#include "ppfc/problems/path.hpp"

namespace ppfc::problems {

class ExprBlendedAxisCross {
 public:
  // Per segment (k - 1, k, k + 1; k's own data where a neighbour does not exist):
  // p_d, e, n_d, r x n_d, r (3 each), r . n_d, theta / dp (17); per corner (k, k + 1):
  // corner point, the switching plane's normal, the window half-width, 1 if it exists (8).
  static constexpr int kSegmentParameters = 17;
  static constexpr int kCornerParameters = 8;
  static constexpr int kNumParameters = 3 * kSegmentParameters + 2 * kCornerParameters;

  explicit ExprBlendedAxisCross(const kinematics::Chain& chain);

  const std::vector<nlp::Expr>& residuals() const { return r_; }
  int num_variables() const { return 2 * n_; }
  // The parameters of segment k of the path (kNumParameters values).
  static void stage_parameters(const Path& path, std::size_t k, double* p);
  void set_segment(const Path& path, std::size_t k) { stage_parameters(path, k, p_.data()); }

  // r (3) and dr/dq (3 x n) at q (r does not depend on q').
  void calc(const Eigen::VectorXd& q, Eigen::Ref<Eigen::Vector3d> r);
  void calc_diff(const Eigen::VectorXd& q, Eigen::Ref<Eigen::MatrixXd> dr_dq);
  std::size_t residual_instructions() const { return tapes_.residual.instructions(); }
  std::size_t jacobian_instructions() const { return tapes_.jacobian_tape.instructions(); }

 private:
  void load(const Eigen::VectorXd& q);
  int n_;
  std::vector<nlp::Expr> r_;
  StageResidualTapes tapes_;
  std::vector<double> p_, x_;
  Eigen::MatrixXd dr_dqd_;  // always zero: r does not depend on q'
};

}  // namespace ppfc::problems
