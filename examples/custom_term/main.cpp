// The tutorial's cost term (docs/tutorial-new-cost-term.md): a lead angle of the tool
// axis along the travel direction, r = n . e_k + sin(lead), written once as a template
// in tool space. It is registered by name in a registry of our own (a value, passed to
// whatever builds cost terms: sim::load_scenario, sim::make_cost_terms, sim::ClosedLoop),
// used in a PPFC OCP on the embedded Panda
// next to the letter's terms, checked with the derivative checker, and one Algorithm-2
// solve with gpsqp is run. Exit status 0 only if both succeed.
#include <Eigen/Dense>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "ppfc/control/ocp_driver.hpp"
#include "ppfc/kinematics/kinematics.hpp"
#include "ppfc/nlp/derivative_checker.hpp"
#include "ppfc/nlp/solver.hpp"
#include "ppfc/problems/cost_registry.hpp"
#include "ppfc/problems/ocp.hpp"
#include "ppfc/problems/residuals.hpp"
#include "ppfc/problems/tool_residual.hpp"

namespace pp = ppfc::problems;

// Step 1: the residual, a template over the scalar type T (double, or an AD scalar).
// x.p, x.n, x.v: tool point, axis and velocity; s: the frozen segment's frame.
struct LeadAngle {
  static constexpr int kDimension = 1;
  double lead = 0.0;  // [rad]; > 0: the axis tip turns against the travel direction
  template <class T>
  void operator()(const pp::ToolQuantities<T>& x, const pp::SegmentFrame& s,
                  Eigen::Matrix<T, 1, 1>& r) const {
    r[0] = x.n.dot(s.e.cast<T>()) + std::sin(lead);
  }
};

// Step 2: register it, with its parameter checked, in a registry that also holds the
// letter's six terms.
pp::CostTermRegistry registry_with_lead_angle() {
  pp::CostTermRegistry registry = pp::letter_term_registry();
  registry.add(
      "lead_angle",
      [](const pp::TermParameters& params) -> std::shared_ptr<const pp::StageResidual> {
        pp::CostTermRegistry::check_parameters("lead_angle", params, {"angle_deg"});
        LeadAngle f;
        const auto it = params.find("angle_deg");
        f.lead = (it == params.end() ? 0.0 : it->second) * std::numbers::pi / 180.0;
        // reads_velocity = false: the term needs p and n only (first-order kinematics).
        return std::make_shared<pp::ToolSpaceResidual<LeadAngle>>("lead_angle", f, false);
      },
      "n . e_k + sin(lead): lead angle of the tool along the path");
  return registry;
}

// A small path: 20 mm along y at z = 0.40 m, the tool axis pointing down.
pp::Path straight_path() {
  std::vector<Eigen::Vector3d> points, axes;
  for (int i = 0; i <= 20; ++i) {
    points.emplace_back(0.45, -0.01 + 0.001 * i, 0.40);
    axes.emplace_back(0.0, 0.0, -1.0);
  }
  return pp::Path::from_points(points, axes);
}

// Damped least-squares IK onto (p, n) from an elbow-up posture.
Eigen::VectorXd solve_ik(const ppfc::kinematics::Chain& chain, const Eigen::Vector3d& p,
                         const Eigen::Vector3d& n) {
  Eigen::VectorXd q(7);
  q << 0.0, 0.0, 0.0, -2.2, 0.0, 2.2, 0.785;
  ppfc::kinematics::ChainData d(chain);
  for (int it = 0; it < 200; ++it) {
    ppfc::kinematics::compute_jacobian(chain, d, q);
    Eigen::Matrix<double, 6, 1> e;
    e.head<3>() = p - d.position;
    e.tail<3>() = d.axis.cross(n);
    if (e.norm() < 1e-12) break;
    const Eigen::MatrixXd J = d.jacobian;
    const Eigen::MatrixXd JJt = J * J.transpose() + 1e-6 * Eigen::MatrixXd::Identity(6, 6);
    q += J.transpose() * JJt.ldlt().solve(e);
    q = q.cwiseMax(chain.position_lower()).cwiseMin(chain.position_upper());
  }
  return q;
}

int main() {
  const pp::CostTermRegistry registry = registry_with_lead_angle();

  // Step 3: the OCP with the letter's terms plus the new one (what a scenario's
  // "ocp.costs" entry {"term": "lead_angle", "weight": 1e4, "params": {"angle_deg": 10}}
  // builds in the simulator).
  auto chain = ppfc::kinematics::panda_chain();
  chain.set_tool(0.0, 0.0, 0.10, 0.0, 0.0, 0.0);
  pp::OcpOptions options;
  auto terms = pp::paper_cost_terms(options.weights);
  terms.push_back({registry.create("lead_angle", {{"angle_deg", 10.0}}), 1e4});
  const pp::Path path = straight_path();
  pp::PpfcOcp ocp(chain, path, options, terms);

  pp::OcpState state;
  state.q = solve_ik(ocp.chain(), path.point(2), path.axis(2));
  state.qd = Eigen::VectorXd::Zero(7);
  state.u0 = Eigen::VectorXd::Zero(7);
  state.k0 = 2;
  ocp.set_state(state);

  // Step 4: the derivative checker at a few points (gradient and Jacobians against
  // central differences).
  bool derivatives_ok = true;
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::VectorXd mu = 0.2 * Eigen::VectorXd::Random(ocp.num_inputs());
    Eigen::VectorXd x;
    ocp.variables_from_mu(mu, x);
    ppfc::nlp::DerivativeCheckOptions check;
    check.check_hessian = false;
    const auto report = ppfc::nlp::check_derivatives(ocp.problem(), x, check);
    std::printf("derivative check %d: max relative error %.3g (%s)\n", trial,
                report.max_rel_error(), report.passed() ? "passed" : "FAILED");
    derivatives_ok = derivatives_ok && report.passed();
  }

  // Step 5: one Algorithm-2 solve with the gradient-projection SQP.
  ppfc::nlp::SolverOptions so;
  so.tolerance = 1e-6;
  auto solver = ppfc::nlp::make_solver("gpsqp", so);
  ppfc::control::OcpDriver algorithm2(ocp);
  const ppfc::control::OcpSolution sol =
      algorithm2.solve(*solver, Eigen::VectorXd::Zero(ocp.num_inputs()));
  const bool solved = sol.status == ppfc::nlp::SolveStatus::kConverged ||
                      sol.status == ppfc::nlp::SolveStatus::kAcceptable;
  std::printf("gpsqp: %s, objective %.6g, %d outer / %d inner iterations\n",
              ppfc::nlp::to_string(sol.status), sol.objective, sol.outer_iterations,
              sol.inner_iterations);
  return derivatives_ok && solved ? 0 : 1;
}
