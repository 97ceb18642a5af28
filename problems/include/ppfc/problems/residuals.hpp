#pragma once
// The cost terms of the letter (method.md section 4, eqs. 4, 12, 13), one stage
// residual each. With k = k_i frozen:
//   lateral_error     r = w_k . (p(q_i) - p_d,k)                   (eq. 12, k_d)
//   axis_alignment    r = 1 - n(q_i) . n_d(p(q_i))                 (eq. 12, k_a)
//   tangential_speed  r = e_k . J_p(q_i) q'_i - v_d                (eq. 13, k_v)
//   input             r = u_i                                      (eq. 4,  k_u)
//   input_rate        r = u_i - u_{i-1}                            (eq. 4,  k_du)
//   joint_velocity    r = q'_i                                     (eq. 4,  k_q)
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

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
// q'_d,i = T^+(q_0) [v_d e_ki; B^T v_d n_d x (dn_d/dp e_ki)] at the measured state and
// the frozen segment k_i of step i (ProgressJointVelocity): the joint velocity that moves
// the tool along the path at v_d and turns its axis with n_d (constant during a solve, so
// the term is affine).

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

// The joint velocities q'_d of joint_velocity_deviation, column i for segment
// segments[i], at the measured state:
// - the task has five DoF, T = [J_p; B^T J_w] with B two unit vectors _|_ the tool axis:
//   the tool's velocity and its axis's rotation; the spin about the axis is free (no
//   term reads it), so a pinned wrist joint leaves the arm redundant, not singular;
// - damped least squares, the damping growing where the free joints are near singular
//   (Chiaverini 1994): the Panda's printing posture has joints 2, 4 and 6 parallel, and
//   with one of them pinned the plain solution asked the others for rad/s;
// - a joint that cannot keep its share over the horizon without leaving its position
//   range (a limit that binds: pinned, the plain solution still asks it to move, and the
//   term then pulls the others away from v_d) is saturated at the velocity it can keep,
//   and the free joints realise the rest (saturation in the null space, Flacco et al.,
//   IROS 2012).
// Sizes at construction; compute() allocates nothing.
class ProgressJointVelocity {
 public:
  // lower / upper: the position range the OCP keeps (its limit rows'); horizon: hp dt [s].
  ProgressJointVelocity(const kinematics::Chain& chain, Eigen::VectorXd lower,
                        Eigen::VectorXd upper, double horizon);
  // qd_d: n x segments.size(); chain: the one given at construction.
  void compute(const kinematics::Chain& chain, const Path& path, AxisInterpolation interpolation,
               const Eigen::VectorXd& q, std::span<const std::size_t> segments, double v_d,
               Eigen::MatrixXd& qd_d);
  // Saturated (column, joint) pairs in the last compute().
  int saturations() const { return saturations_; }

 private:
  kinematics::ChainData kin_;
  Eigen::VectorXd lower_, upper_, vmax_;
  double horizon_;
  Eigen::VectorXd lo_, up_, w_, fixed_;  // per compute(): room, weights, saturated values
  using Matrix5 = Eigen::Matrix<double, 5, 5>;
  void factor();  // ldlt_ of T W T^T + damping for the free joints w_
  Eigen::Matrix<double, 5, Eigen::Dynamic> task_;  // T: linear rows, axis-turn rows
  Eigen::Matrix<double, 5, Eigen::Dynamic> jw_;    // T W
  Eigen::SelfAdjointEigenSolver<Matrix5> eigen_;
  Eigen::LDLT<Matrix5> ldlt_;
  int saturations_ = 0;
};

// The six terms of the letter with the given weights, in the order above.
std::vector<WeightedResidual> paper_cost_terms(const OcpWeights& weights);

// The default cost of an OCP with these options: the letter's six terms with the axis
// and joint-velocity terms in the forms options.axis_term / velocity_term select.
std::vector<WeightedResidual> default_cost_terms(const OcpOptions& options);

}  // namespace ppfc::problems
