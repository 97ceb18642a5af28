#pragma once
// The cost terms of the letter (method.md section 4, eqs. 4, 12, 13), one stage
// residual each. With k = k_i frozen:
//   lateral_error     r = w_k . (p(q_i) - p_d,k)                   (eq. 12, k_d)
//   axis_alignment    r = 1 - n(q_i) . n_d(p(q_i))                 (eq. 12, k_a)
//   tangential_speed  r = e_k . J_p(q_i) q'_i - v_d                (eq. 13, k_v)
//   input             r = u_i                                      (eq. 4,  k_u)
//   input_rate        r = u_i - u_{i-1}                            (eq. 4,  k_du)
//   joint_velocity    r = q'_i                                     (eq. 4,  k_q)
#include <vector>

#include "ppfc/problems/ocp_options.hpp"
#include "ppfc/problems/stage.hpp"

namespace ppfc::problems {

class LateralErrorResidual final : public StageResidual {
 public:
  std::string name() const override { return "lateral_error"; }
  int dimension(int) const override { return 1; }
  unsigned reads() const override { return kReadsQ; }
  kinematics::Level kinematics_level() const override { return kinematics::Level::kJacobian; }
  void calc(const StageContext&, const StageData& d, Eigen::Ref<Eigen::VectorXd> r) const override;
  void calc_diff(const StageContext&, const StageData& d, StagePartials& J) const override;
};

class AxisAlignmentResidual final : public StageResidual {
 public:
  std::string name() const override { return "axis_alignment"; }
  int dimension(int) const override { return 1; }
  unsigned reads() const override { return kReadsQ; }
  kinematics::Level kinematics_level() const override { return kinematics::Level::kJacobian; }
  void calc(const StageContext&, const StageData& d, Eigen::Ref<Eigen::VectorXd> r) const override;
  void calc_diff(const StageContext&, const StageData& d, StagePartials& J) const override;
};

class TangentialSpeedResidual final : public StageResidual {
 public:
  std::string name() const override { return "tangential_speed"; }
  int dimension(int) const override { return 1; }
  unsigned reads() const override { return kReadsQ | kReadsQd; }
  kinematics::Level kinematics_level() const override { return kinematics::Level::kSecondOrder; }
  void calc(const StageContext& ctx, const StageData& d,
            Eigen::Ref<Eigen::VectorXd> r) const override;
  void calc_diff(const StageContext&, const StageData& d, StagePartials& J) const override;
};

class InputResidual final : public StageResidual {
 public:
  std::string name() const override { return "input"; }
  int dimension(int n) const override { return n; }
  unsigned reads() const override { return kReadsU; }
  bool is_affine() const override { return true; }
  bool diagonal_partials() const override { return true; }
  void calc(const StageContext&, const StageData& d, Eigen::Ref<Eigen::VectorXd> r) const override;
  void calc_diff(const StageContext&, const StageData& d, StagePartials& J) const override;
};

class InputRateResidual final : public StageResidual {
 public:
  std::string name() const override { return "input_rate"; }
  int dimension(int n) const override { return n; }
  unsigned reads() const override { return kReadsU | kReadsUPrev; }
  bool is_affine() const override { return true; }
  bool diagonal_partials() const override { return true; }
  void calc(const StageContext&, const StageData& d, Eigen::Ref<Eigen::VectorXd> r) const override;
  void calc_diff(const StageContext&, const StageData& d, StagePartials& J) const override;
};

class JointVelocityResidual final : public StageResidual {
 public:
  std::string name() const override { return "joint_velocity"; }
  int dimension(int n) const override { return n; }
  unsigned reads() const override { return kReadsQd; }
  bool is_affine() const override { return true; }
  bool diagonal_partials() const override { return true; }
  void calc(const StageContext&, const StageData& d, Eigen::Ref<Eigen::VectorXd> r) const override;
  void calc_diff(const StageContext&, const StageData& d, StagePartials& J) const override;
};

// The six terms of the letter with the given weights, in the order above.
std::vector<WeightedResidual> paper_cost_terms(const OcpWeights& weights);

}  // namespace ppfc::problems
