#pragma once
// The decoupled PPFC optimal control problem (method.md sections 2-5) expressed through
// the NLP layer, in two interchangeable formulations:
//
//  - condensed (the letter's): variables mu = [u_1; ...; u_hp] (step-major); the
//    prediction (eq. 2) is substituted, so the joint limits become linear inequality
//    rows with a constant lower-triangular Jacobian, and the Gauss-Newton Hessian is
//    dense (n hp x n hp);
//  - sparse (multiple shooting): variables u (as mu) and the states
//    s = [q_1; q'_1; ...; q_hp; q'_hp]; the model (eq. 1) becomes linear equality rows,
//    the joint limits simple bounds; Hessian and Jacobian are banded.
//
// Both minimise the same J(mu) (eq. 3) with the same cost terms, so they share the
// optimum. A PpfcOcp is built once (structure frozen); each control period sets the
// state (set_state); Algorithm 2 (control::OcpDriver) then tracks, freezes the segments
// and runs an inner solver on problem(), warm-started from a shifted solution.
#include <memory>
#include <string>
#include <vector>

#include "ppfc/kinematics/chain.hpp"
#include "ppfc/nlp/composite_problem.hpp"
#include "ppfc/problems/ocp_options.hpp"
#include "ppfc/problems/path.hpp"
#include "ppfc/problems/stage.hpp"

namespace ppfc::problems {

// The prediction model of eq. 2 (constant, lower block-triangular sensitivities).
class CondensedPrediction {
 public:
  CondensedPrediction(int n, int hp, double dt);
  int n() const { return n_; }
  int hp() const { return hp_; }
  double dt() const { return dt_; }
  // dq_i/du_j = dt^2 (i - j + 1/2) I and dq'_i/du_j = dt I for 1 <= j <= i, else 0.
  double dq_du(int i, int j) const { return j <= i ? dt_ * dt_ * (i - j + 0.5) : 0.0; }
  double dqd_du(int i, int j) const { return j <= i ? dt_ : 0.0; }
  // Predicted q_i and q'_i (columns i-1 of Q and Qd, n x hp) for inputs mu.
  void predict(const Eigen::VectorXd& q0, const Eigen::VectorXd& qd0,
               const Eigen::Ref<const Eigen::VectorXd>& mu, Eigen::MatrixXd& Q,
               Eigen::MatrixXd& Qd) const;

 private:
  int n_, hp_;
  double dt_;
};

// The state an OCP instance is solved for.
struct OcpState {
  Eigen::VectorXd q, qd;  // measured joint positions and velocities
  Eigen::VectorXd u0;     // input applied in the previous period
  std::size_t k0 = 0;     // the controller's current segment
};

// Bytes the formulation's NLP structure needs (patterns, values, the least-squares terms'
// Gauss-Newton pairs), from hp, n and the terms alone: the condensed form grows as
// d n^2 hp^3 (every stage residual reads u_1..u_i), the sparse one linearly in hp.
double estimate_formulation_bytes(const OcpOptions& options, int num_joints,
                                  const std::vector<WeightedResidual>& terms);
// Throws std::invalid_argument naming the formulation, hp and the estimate (and the
// sparse form's, for the condensed one) when the estimate exceeds
// options.memory_limit_mib.
void check_formulation_memory(const OcpOptions& options, int num_joints,
                              const std::vector<WeightedResidual>& terms);

class PpfcOcp {
 public:
  // `terms` default to paper_cost_terms(options.weights).
  PpfcOcp(kinematics::Chain chain, Path path, OcpOptions options,
          std::vector<WeightedResidual> terms = {});
  ~PpfcOcp();
  PpfcOcp(const PpfcOcp&) = delete;
  PpfcOcp& operator=(const PpfcOcp&) = delete;

  const kinematics::Chain& chain() const { return chain_; }
  const Path& path() const { return path_; }
  const OcpOptions& options() const { return options_; }
  int num_joints() const { return n_; }
  int horizon() const { return options_.hp; }
  int num_inputs() const { return n_ * options_.hp; }  // size of mu
  const CondensedPrediction& prediction() const { return prediction_; }

  // The NLP the solvers see (variables: "mu", or "u" and "s"; then "sigma", the position
  // slacks, when options().position_slack_penalty > 0).
  nlp::CompositeProblem& problem() { return *problem_; }
  // Names and weights of the cost terms, in problem().costs() order.
  std::vector<std::string> term_names() const;
  void set_weight(const std::string& term, double weight);

  // Sets x_0 = (q, q'), u_0 and k_0: refreshes the constraint bounds. Throws
  // std::invalid_argument for wrong sizes or non-finite values.
  void set_state(const OcpState& state);
  const OcpState& state() const { return state_; }

  // The desired tangential speed v_d used by the cost (a controller lowers it to stop at
  // the end of the path); options().v_d is the nominal value.
  void set_desired_speed(double v_d);
  double desired_speed() const;

  // Algorithm 1 along the prediction of mu, started from k_0.
  void track(const Eigen::VectorXd& mu, std::vector<std::size_t>& segments) const;
  // Freezes the segment indices used by the cost (k_i of step i = segments[i-1]).
  void freeze_segments(const std::vector<std::size_t>& segments);
  const std::vector<std::size_t>& frozen_segments() const;

  // Solver variables <-> mu (the identity for the condensed formulation; the sparse
  // one simulates the states).
  void variables_from_mu(const Eigen::VectorXd& mu, Eigen::VectorXd& x) const;
  void mu_from_variables(const Eigen::VectorXd& x, Eigen::VectorXd& mu) const;

  // Evaluation at mu with the current frozen segments (for `ppfc ocp eval`, tests).
  struct Evaluation {
    std::vector<std::string> term_names;
    Eigen::VectorXd term_values;
    double total = 0.0;
    Eigen::VectorXd gradient;         // d J / d mu
    Eigen::Matrix3Xd tool_positions;  // p(q_i), i = 1..hp
    Eigen::Matrix3Xd tool_axes;       // n(q_i)
    Eigen::MatrixXd q, qd;            // predicted, n x hp
  };
  Evaluation evaluate(const Eigen::VectorXd& mu);

  // Gradient of J with respect to mu through the current formulation (chain rule from
  // the solver variables when sparse).
  void gradient_mu(const Eigen::VectorXd& mu, Eigen::VectorXd& grad);

  struct Impl;

 private:
  void add_slack_variables();
  void declare_stages();  // the sparse formulation's stages (nlp/stages.hpp)  // "sigma"
                          // (limits.hpp), when position_slack_penalty > 0

  kinematics::Chain chain_;
  Path path_;
  OcpOptions options_;
  int n_;
  CondensedPrediction prediction_;
  OcpState state_;
  std::unique_ptr<Impl> impl_;
  std::unique_ptr<nlp::CompositeProblem> problem_;
  Eigen::VectorXd x_work_;
  std::vector<std::size_t> k_work_;
};

}  // namespace ppfc::problems
