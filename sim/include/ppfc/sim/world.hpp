#pragma once
// The world of a scenario: the objects a closed-loop run is built from (the chain with
// its tool, the nominal and true surfaces, the path, the cost terms, the start
// configuration), made from the scenario's data (ppfc/sim/scenario.hpp).
#include <Eigen/Core>

#include <memory>
#include <vector>

#include "ppfc/kinematics/chain.hpp"
#include "ppfc/nlp/solver.hpp"
#include "ppfc/problems/cost_registry.hpp"
#include "ppfc/problems/path.hpp"
#include "ppfc/problems/stage.hpp"
#include "ppfc/sim/ik.hpp"
#include "ppfc/sim/robot.hpp"
#include "ppfc/sim/scenario.hpp"
#include "ppfc/sim/surface.hpp"
#include "ppfc/sim/variants.hpp"

namespace ppfc::sim {

/// The chain with the tool offset and acceleration limits applied.
[[nodiscard]] kinematics::Chain make_chain(const Scenario& scenario);
[[nodiscard]] std::shared_ptr<const Surface> make_nominal_surface(const Scenario& scenario);
/// The nominal surface moved by the calibration error.
[[nodiscard]] std::shared_ptr<const Surface> make_true_surface(const Scenario& scenario);
/// The same from an already built nominal surface (a scan is loaded once); with
/// surface.scan.true_file, that second scan moved by the calibration error.
[[nodiscard]] std::shared_ptr<const Surface> make_true_surface(
    const Scenario& scenario, std::shared_ptr<const Surface> nominal);
/// The raster on the nominal surface, the fillet's weld path, or the CSV file.
[[nodiscard]] problems::Path make_path(const Scenario& scenario);
[[nodiscard]] RobotOptions make_robot_options(const Scenario& scenario);
/// The nlp::SolverOptions of the scenario's solver section.
[[nodiscard]] nlp::SolverOptions make_solver_options(const SolverConfig& solver);

/// The OCP's cost terms: ocp.costs created with `registry` (default: every built-in
/// term), or default_cost_terms(ocp) when empty.
[[nodiscard]] std::vector<problems::WeightedResidual> make_cost_terms(
    const Scenario& scenario,
    const problems::CostTermRegistry& registry = problems::builtin_term_registry());
/// The metrics a run of this scenario reports (RunSummary::process_metrics): those the
/// cost terms declare in `registry`, and the force figures of a contact_force
/// external controller.
[[nodiscard]] ProcessTargets process_targets(
    const Scenario& scenario,
    const problems::CostTermRegistry& registry = problems::builtin_term_registry());

/// Everything a closed-loop run starts from.
struct World {
  kinematics::Chain chain;
  std::shared_ptr<const Surface> nominal_surface;
  std::shared_ptr<const Surface> true_surface;
  problems::Path path;
  Eigen::VectorXd q0;  // start configuration (auto: the IK solution)
  IkResult start_ik;   // the IK result (mode "auto"); success = true for "explicit"
};
/// Builds the world; throws ScenarioError (naming simulation.start) if the start IK
/// fails or an explicit q is outside the limits.
[[nodiscard]] World build_world(const Scenario& scenario);
/// The scenario as run: robot.acceleration_limits / jerk_limits filled from the URDF's
/// extension limits (chain) when the scenario gives none and the URDF gives them all,
/// so that the scenario.json written beside a run repeats it (`ppfc simulate --out`).
[[nodiscard]] Scenario resolved_scenario(Scenario scenario, const kinematics::Chain& chain);
/// The start configuration alone.
[[nodiscard]] IkResult solve_start(const Scenario& scenario, const kinematics::Chain& chain,
                                   const problems::Path& path);

}  // namespace ppfc::sim
