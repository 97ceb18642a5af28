#pragma once
// The cost terms of the letter (method.md section 4, eqs. 4, 12, 13), one stage
// residual each. With k = k_i frozen:
//   lateral_error     r = w_k . (p(q_i) - p_d,k)                   (eq. 12, k_d)
//   axis_alignment    r = 1 - n(q_i) . n_d(p(q_i))                 (eq. 12, k_a)
//   tangential_speed  r = e_k . J_p(q_i) q'_i - v_d                (eq. 13, k_v)
//   input             r = u_i                                      (eq. 4,  k_u)
//   input_rate        r = u_i - u_{i-1}                            (eq. 4,  k_du)
//   joint_velocity    r = q'_i                                     (eq. 4,  k_q)
#include <span>
#include <vector>

#include "ppfc/kinematics/chain.hpp"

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

// ppfc's forms without the letter's biases (docs/ocp.md, "Unbiased forms"):
//   axis_cross                r = n(q_i) x n_d(p(q_i))      (k_n: quadratic in the angle)
//   joint_velocity_deviation  r = q'_i - q'_d               (k_qd: does not oppose v_d)
// q'_d,i = J^+(q_0) [v_d e_ki; v_d n_d x (dn_d/dp e_ki)] at the measured state and the
// frozen segment k_i of step i: the joint velocity that moves the tool along the path at
// v_d and turns its axis with n_d (constant during a solve, so the term is affine).

class AxisCrossResidual final : public StageResidual {
 public:
  std::string name() const override { return "axis_cross"; }
  int dimension(int) const override { return 3; }
  unsigned reads() const override { return kReadsQ; }
  kinematics::Level kinematics_level() const override { return kinematics::Level::kJacobian; }
  void calc(const StageContext&, const StageData& d, Eigen::Ref<Eigen::VectorXd> r) const override;
  void calc_diff(const StageContext&, const StageData& d, StagePartials& J) const override;
};

class JointVelocityDeviationResidual final : public StageResidual {
 public:
  std::string name() const override { return "joint_velocity_deviation"; }
  int dimension(int n) const override { return n; }
  unsigned reads() const override { return kReadsQd | kReadsProgressVelocity; }
  bool is_affine() const override { return true; }
  bool diagonal_partials() const override { return true; }
  void calc(const StageContext& ctx, const StageData& d,
            Eigen::Ref<Eigen::VectorXd> r) const override;
  void calc_diff(const StageContext&, const StageData& d, StagePartials& J) const override;
};

// The joint velocities q'_d of joint_velocity_deviation at joint positions q, column i
// for segment segments[i] (`kin`: a workspace for the chain; `qd_d` n x segments.size()).
// Damped least squares with a small fixed damping (the arm is far from singular on the
// process paths). Allocation-free.
void progress_joint_velocity(const kinematics::Chain& chain, kinematics::ChainData& kin,
                             const Path& path, AxisInterpolation interpolation,
                             const Eigen::VectorXd& q, std::span<const std::size_t> segments,
                             double v_d, Eigen::MatrixXd& qd_d);

// The six terms of the letter with the given weights, in the order above.
std::vector<WeightedResidual> paper_cost_terms(const OcpWeights& weights);

// The default cost of an OCP with these options: the letter's six terms with the axis
// and joint-velocity terms in the forms options.axis_term / velocity_term select.
std::vector<WeightedResidual> default_cost_terms(const OcpOptions& options);

}  // namespace ppfc::problems
