// The world factory: the objects of a closed-loop run made from a scenario.
#include "ppfc/sim/world.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <numbers>
#include <string>
#include <utility>
#include <variant>

#include "ppfc/kinematics/evaluate.hpp"
#include "ppfc/kinematics/panda.hpp"
#include "ppfc/problems/residuals.hpp"
#include "ppfc/sim/planner.hpp"
#include "ppfc/sim/raster.hpp"

namespace ppfc::sim {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kStartSeeds = 16;  // IK retries after simulation.start.seed

std::shared_ptr<const Surface> load_scan(const ScanParams& c, const std::string& file) {
  return load_scanned_surface(file, {c.frame_origin, c.frame_normal, c.frame_u_direction}, c.scale);
}

}  // namespace

kinematics::Chain make_chain(const Scenario& s) {
  kinematics::Chain chain = [&]() {
    if (s.robot.urdf == "embedded:panda") {
      if (s.robot.base_link == kinematics::kPandaBaseLink &&
          s.robot.tip_link == kinematics::kPandaFlangeLink) {
        return kinematics::panda_chain();
      }
      return kinematics::Chain::from_urdf_string(std::string(kinematics::panda_urdf()),
                                                 s.robot.base_link, s.robot.tip_link);
    }
    return kinematics::Chain::from_urdf_file(s.robot.urdf, s.robot.base_link, s.robot.tip_link);
  }();
  chain.set_tool(s.robot.tool.transform());
  if (!s.robot.acceleration_limits.empty()) {
    if (static_cast<int>(s.robot.acceleration_limits.size()) != chain.num_joints()) {
      throw ScenarioError("robot.acceleration_limits: expected " +
                          std::to_string(chain.num_joints()) + " values");
    }
    chain.set_acceleration_limits(Eigen::Map<const Eigen::VectorXd>(
        s.robot.acceleration_limits.data(),
        static_cast<Eigen::Index>(s.robot.acceleration_limits.size())));
  }
  const auto& lo = s.robot.position_lower;
  const auto& up = s.robot.position_upper;
  if (!lo.empty() || !up.empty()) {
    const Eigen::Index n = chain.num_joints();
    for (auto [key, v] : {std::pair{"robot.position_lower", &lo}, {"robot.position_upper", &up}}) {
      if (!v->empty() && static_cast<Eigen::Index>(v->size()) != n) {
        throw ScenarioError(std::string(key) + ": expected " + std::to_string(n) + " values");
      }
    }
    const Eigen::VectorXd lower =
        lo.empty() ? chain.position_lower() : Eigen::Map<const Eigen::VectorXd>(lo.data(), n);
    const Eigen::VectorXd upper =
        up.empty() ? chain.position_upper() : Eigen::Map<const Eigen::VectorXd>(up.data(), n);
    try {
      chain.set_position_limits(lower, upper);
    } catch (const std::exception& e) {
      throw ScenarioError(std::string("robot.position_lower/position_upper: ") + e.what());
    }
  }
  return chain;
}

std::shared_ptr<const Surface> make_nominal_surface(const Scenario& s) {
  const SurfaceConfig& c = s.surface;
  switch (c.shape) {
    case SurfaceShape::kCylinder:
      return std::make_shared<Cylinder>(c.cylinder.radius, c.cylinder.axis_point,
                                        c.cylinder.axis_direction, c.cylinder.reference_direction);
    case SurfaceShape::kEllipsoid:
      return std::make_shared<Ellipsoid>(
          c.ellipsoid.center, c.ellipsoid.semi_axes,
          kinematics::rotation_from_rpy(c.ellipsoid.rpy.x(), c.ellipsoid.rpy.y(),
                                        c.ellipsoid.rpy.z()));
    case SurfaceShape::kPlane:
      return std::make_shared<Plane>(c.plane.origin, c.plane.normal, c.plane.u_direction);
    case SurfaceShape::kFillet:
      return std::make_shared<Fillet>(c.fillet.origin, c.fillet.joint_direction, c.fillet.bisector);
    case SurfaceShape::kScan:
      return load_scan(c.scan, c.scan.file);
  }
  throw ScenarioError("surface.shape: unknown shape");
}

std::shared_ptr<const Surface> make_true_surface(const Scenario& s) {
  return make_true_surface(s, make_nominal_surface(s));
}

std::shared_ptr<const Surface> make_true_surface(const Scenario& s,
                                                 std::shared_ptr<const Surface> nominal) {
  // A second scan as the truth (surface.scan.true_file), else the nominal one, moved.
  if (s.surface.shape == SurfaceShape::kScan && !s.surface.scan.true_file.empty()) {
    nominal = load_scan(s.surface.scan, s.surface.scan.true_file);
  }
  return std::make_shared<TransformedSurface>(std::move(nominal), s.calibration.transform());
}

namespace {

problems::Path make_path_points(const Scenario& s) {
  switch (s.path.source) {
    case PathSource::kCsv:
      return problems::load_path_csv(s.path.csv_file);
    case PathSource::kFillet: {
      const auto surface = make_nominal_surface(s);
      const auto* fillet = dynamic_cast<const Fillet*>(surface.get());
      if (fillet == nullptr) throw ScenarioError("path.source: \"fillet\" needs a fillet surface");
      return generate_fillet_path(*fillet, s.path.fillet);
    }
    case PathSource::kRaster:
      break;
  }
  if (s.surface.shape == SurfaceShape::kScan) {
    // The planner checks that every point finds the surface (a hole, off the scan).
    const RasterOptions& r = s.path.raster;
    PlanOptions o;
    o.center_u = r.center_u;
    o.center_v = r.center_v;
    o.width = r.lines_along == LineDirection::kU ? r.area_width : r.area_length;
    o.length = r.lines_along == LineDirection::kU ? r.area_length : r.area_width;
    o.lines_along = r.lines_along;
    o.start_corner = r.start_corner;
    o.spacing = r.line_spacing;
    o.point_spacing = r.point_spacing;
    o.height = r.height;
    try {
      return plan_path(*make_nominal_surface(s), o);
    } catch (const std::invalid_argument& e) {
      throw ScenarioError(std::string("path.raster: ") + e.what());
    }
  }
  return generate_raster_path(*make_nominal_surface(s), s.path.raster);
}

}  // namespace

problems::Path make_path(const Scenario& s) {
  problems::Path path = make_path_points(s);
  path.set_segment_switching(s.path.segment_switching);
  return path;
}

std::vector<problems::WeightedResidual> make_cost_terms(
    const Scenario& s, const problems::CostTermRegistry& registry) {
  if (s.costs.empty()) return problems::default_cost_terms(s.ocp);
  std::vector<problems::WeightedResidual> terms;
  for (std::size_t i = 0; i < s.costs.size(); ++i) {
    const CostTermConfig& c = s.costs[i];
    try {
      terms.push_back({registry.create(c.term, c.params), c.weight});
    } catch (const std::exception& e) {
      throw ScenarioError("ocp.costs[" + std::to_string(i) + "]: " + e.what());
    }
  }
  return terms;
}

ProcessTargets process_targets(const Scenario& s, const problems::CostTermRegistry& registry) {
  ProcessTargets t;
  // Each term declares its own targets (its registry entry); a term the registry does
  // not know (a tracking run needs no terms) implies none.
  for (const CostTermConfig& c : s.costs) {
    if (registry.contains(c.term)) registry.add_process_targets(c.term, c.params, t);
  }
  if (s.external_controller.kind == ExternalControllerKind::kContactForce) {
    t.force = true;
    t.desired_force = s.external_controller.desired_force;
  }
  return t;
}

nlp::SolverOptions make_solver_options(const SolverConfig& c) {
  nlp::SolverOptions o;
  o.tolerance = c.tolerance;
  o.max_iterations = c.max_iterations;
  o.time_budget = c.time_budget;
  o.print_level = c.print_level;
  o.hessian = c.hessian;
  for (const auto& [k, v] : c.backend) {
    std::visit([&, key = k](const auto& x) { o.backend[key] = x; }, v);
  }
  return o;
}

std::unique_ptr<Plant> make_kinematic_plant(const Scenario& scenario, const World& world) {
  return std::make_unique<RobotSimulator>(world.chain, world.q0, make_robot_options(scenario));
}

RobotOptions make_robot_options(const Scenario& s) {
  RobotOptions o;
  o.dt = s.simulation.dt;
  o.time_constant = s.robot.time_constant;
  o.saturate = s.robot.saturate_velocity;
  o.jerk_limits = Eigen::Map<const Eigen::VectorXd>(
      s.robot.jerk_limits.data(), static_cast<Eigen::Index>(s.robot.jerk_limits.size()));
  return o;
}

IkResult solve_start(const Scenario& s, const kinematics::Chain& chain,
                     const problems::Path& path) {
  const StartConfig& st = s.simulation.start;
  if (st.mode == StartMode::kExplicit) {
    IkResult r;
    r.q = st.q;
    r.success = st.q.size() == chain.num_joints() &&
                (st.q.array() >= chain.position_lower().array()).all() &&
                (st.q.array() <= chain.position_upper().array()).all();
    r.message = r.success ? "explicit start" : "explicit start outside the joint limits";
    return r;
  }
  IkOptions o;
  o.nominal = st.nominal;
  o.limit_margin = st.limit_margin;
  const Eigen::Vector3d target = path.point(0) + st.offset;
  IkResult first = solve_ik(chain, target, path.axis(0), st.seed, o);
  if (first.success) return first;
  // The seed may lie in the wrong basin (a singular stretched arm, another elbow): retry
  // from seeds spread over the chain's own limits (a Halton sequence, deterministic),
  // ranges wider than a turn folded to [-pi, pi] about their middle.
  const int n = chain.num_joints();
  const Eigen::VectorXd middle = 0.5 * (chain.position_lower() + chain.position_upper());
  constexpr std::array<int, 16> kPrimes = {2,  3,  5,  7,  11, 13, 17, 19,
                                           23, 29, 31, 37, 41, 43, 47, 53};
  for (int k = 1; k <= kStartSeeds; ++k) {
    Eigen::VectorXd seed(n);
    for (int j = 0; j < n; ++j) {
      double h = 0.0, f = 1.0;  // the radical inverse of k in base prime_j
      const int base = kPrimes[static_cast<std::size_t>(j) % kPrimes.size()];
      for (int i = k; i > 0; i /= base) h += (f /= base) * (i % base);
      const double lo = std::max(chain.position_lower()[j], middle[j] - kPi);
      const double hi = std::min(chain.position_upper()[j], middle[j] + kPi);
      seed[j] = std::isfinite(lo) && std::isfinite(hi) ? lo + h * (hi - lo) : kPi * (2 * h - 1);
    }
    IkResult r = solve_ik(chain, target, path.axis(0), seed, o);
    if (r.success) {
      r.message += " (from start seed " + std::to_string(k) + " of " + std::to_string(kStartSeeds) +
                   ": simulation.start.seed did not converge)";
      return r;
    }
  }
  first.message +=
      " (nor from " + std::to_string(kStartSeeds) + " more seeds spread over the joint limits)";
  return first;
}

World build_world(const Scenario& s) {
  kinematics::Chain chain = make_chain(s);
  auto nominal = make_nominal_surface(s);
  auto truth = make_true_surface(s, nominal);
  problems::Path path = make_path(s);
  IkResult ik = solve_start(s, chain, path);
  if (!ik.success) {
    throw ScenarioError(s.name + ": simulation.start: " + ik.message);
  }
  Eigen::VectorXd q0 = ik.q;
  return World{std::move(chain), std::move(nominal), std::move(truth),
               std::move(path),  std::move(q0),      std::move(ik)};
}

Scenario resolved_scenario(Scenario scenario, const kinematics::Chain& chain) {
  auto fill = [](std::vector<double>& values, const Eigen::VectorXd& from_urdf) {
    if (values.empty() && from_urdf.allFinite()) {
      values.assign(from_urdf.data(), from_urdf.data() + from_urdf.size());
    }
  };
  fill(scenario.robot.acceleration_limits, chain.acceleration_limits());
  fill(scenario.robot.jerk_limits, chain.jerk_limits());
  return scenario;
}

}  // namespace ppfc::sim
