// The scenario writer: the resolved scenario as JSON, every field written (docs/scenario.md).
#include <fstream>
#include <string>
#include <variant>

#include "ppfc/sim/scenario.hpp"
#include "scenario_json.hpp"

namespace ppfc::sim {
namespace detail {
namespace {

ojson vec_json(const Eigen::VectorXd& v) {
  ojson a = ojson::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}
ojson vec3_json(const Eigen::Vector3d& v) {
  return ojson::array({v.x(), v.y(), v.z()});
}

}  // namespace

ojson transform_json(const Eigen::Isometry3d& T) {
  ojson t;
  t["translation"] = vec3_json(T.translation());
  ojson rot = ojson::array();
  for (int i = 0; i < 3; ++i) rot.push_back(vec3_json(T.linear().row(i).transpose()));
  t["rotation"] = rot;
  return t;
}

namespace {

// 2-space indented JSON with arrays of numbers / strings on one line.
void dump_pretty(const ojson& j, std::string& out, int indent) {
  const std::string pad(static_cast<std::size_t>(indent) + 2, ' ');
  if (j.is_object()) {
    if (j.empty()) {
      out += "{}";
      return;
    }
    out += "{\n";
    bool first = true;
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (!first) out += ",\n";
      first = false;
      out += pad + ojson(it.key()).dump() + ": ";
      dump_pretty(it.value(), out, indent + 2);
    }
    // Appended piecewise: GCC 12 -O3 warns (-Wrestrict, a false positive) on
    // "literal" + std::string&& here.
    out += '\n';
    out.append(static_cast<std::size_t>(indent), ' ');
    out += '}';
  } else if (j.is_array()) {
    bool flat = true;
    for (const auto& e : j) flat = flat && e.is_primitive();
    if (flat) {
      out += "[";
      for (std::size_t i = 0; i < j.size(); ++i) out += (i ? ", " : "") + j[i].dump();
      out += "]";
      return;
    }
    out += "[\n";
    for (std::size_t i = 0; i < j.size(); ++i) {
      if (i) out += ",\n";
      out += pad;
      dump_pretty(j[i], out, indent + 2);
    }
    out += '\n';
    out.append(static_cast<std::size_t>(indent), ' ');
    out += ']';
  } else {
    out += j.dump();
  }
}

}  // namespace
}  // namespace detail

using detail::ojson;
using detail::transform_json;
using detail::vec3_json;
using detail::vec_json;

namespace {

// robot, surface, calibration, path.
void write_world_sections(const Scenario& s, ojson& j) {
  {
    ojson r;
    r["urdf"] = s.robot.urdf;
    r["base_link"] = s.robot.base_link;
    r["tip_link"] = s.robot.tip_link;
    const ToolOffset& t = s.robot.tool;
    r["tool"] = ojson{{"x", t.x},
                      {"y", t.y},
                      {"z", t.z},
                      {"roll", t.roll},
                      {"pitch", t.pitch},
                      {"yaw", t.yaw},
                      {"transform", transform_json(t.transform())}};
    r["acceleration_limits"] = s.robot.acceleration_limits;
    r["jerk_limits"] = s.robot.jerk_limits;
    if (!s.robot.position_lower.empty()) r["position_lower"] = s.robot.position_lower;
    if (!s.robot.position_upper.empty()) r["position_upper"] = s.robot.position_upper;
    r["time_constant"] = s.robot.time_constant;
    r["saturate_velocity"] = s.robot.saturate_velocity;
    j["robot"] = r;
  }
  {
    const SurfaceConfig& c = s.surface;
    ojson r;
    r["shape"] = to_string(c.shape);
    r["cylinder"] = ojson{{"radius", c.cylinder.radius},
                          {"axis_point", vec3_json(c.cylinder.axis_point)},
                          {"axis_direction", vec3_json(c.cylinder.axis_direction)},
                          {"reference_direction", vec3_json(c.cylinder.reference_direction)}};
    r["ellipsoid"] = ojson{{"center", vec3_json(c.ellipsoid.center)},
                           {"semi_axes", vec3_json(c.ellipsoid.semi_axes)},
                           {"rpy", vec3_json(c.ellipsoid.rpy)}};
    r["plane"] = ojson{{"origin", vec3_json(c.plane.origin)},
                       {"normal", vec3_json(c.plane.normal)},
                       {"u_direction", vec3_json(c.plane.u_direction)}};
    if (c.shape == SurfaceShape::kScan) r["scan"] = detail::scan_json(c.scan);
    if (c.shape == SurfaceShape::kFillet) {
      r["fillet"] = ojson{{"origin", vec3_json(c.fillet.origin)},
                          {"joint_direction", vec3_json(c.fillet.joint_direction)},
                          {"bisector", vec3_json(c.fillet.bisector)}};
    }
    j["surface"] = r;
  }
  {
    const CalibrationConfig& c = s.calibration;
    ojson r;
    r["translation_mm"] = c.translation_mm;
    r["rotation_deg"] = c.rotation_deg;
    r["translation_direction"] = vec3_json(c.translation_direction);
    r["rotation_axis"] = vec3_json(c.rotation_axis);
    r["pivot"] = vec3_json(c.pivot);
    r["random_directions"] = c.random_directions;
    r["seed"] = c.seed;
    r["transform"] = transform_json(c.transform());
    j["calibration"] = r;
  }
  {
    const RasterOptions& o = s.path.raster;
    ojson r;
    r["source"] = to_string(s.path.source);
    r["csv_file"] = s.path.csv_file;
    r["segment_switching"] = enum_name(s.path.segment_switching);
    r["raster"] = ojson{{"area_width", o.area_width},
                        {"area_length", o.area_length},
                        {"line_spacing", o.line_spacing},
                        {"point_spacing", o.point_spacing},
                        {"height", o.height},
                        {"center_u", o.center_u},
                        {"center_v", o.center_v},
                        {"start_corner", to_string(o.start_corner)},
                        {"lines_along", to_string(o.lines_along)}};
    if (s.path.source == PathSource::kFillet) {
      const FilletPathOptions& f = s.path.fillet;
      r["fillet"] = ojson{{"length", f.length},
                          {"start", f.start},
                          {"point_spacing", f.point_spacing},
                          {"height", f.height}};
    }
    j["path"] = r;
  }
}

// ocp (with ocp.costs when given), solver.
void write_ocp_sections(const Scenario& s, ojson& j) {
  {
    const problems::OcpOptions& o = s.ocp;
    ojson r;
    r["hp"] = o.hp;
    r["dt"] = o.dt;
    r["v_d"] = o.v_d;
    r["weights"] = ojson{{"lateral_error", o.weights.lateral_error},
                         {"axis_alignment", o.weights.axis_alignment},
                         {"tangential_speed", o.weights.tangential_speed},
                         {"input", o.weights.input},
                         {"input_rate", o.weights.input_rate},
                         {"joint_velocity", o.weights.joint_velocity},
                         {"axis_cross", o.weights.axis_cross},
                         {"joint_velocity_deviation", o.weights.joint_velocity_deviation}};
    r["formulation"] = problems::to_string(o.formulation);
    r["acceleration_bounds"] = o.acceleration_bounds;
    r["outer_tolerance"] = o.outer_tolerance;
    r["max_outer_iterations"] = o.max_outer_iterations;
    r["axis_interpolation"] = enum_name(o.axis_interpolation);
    r["axis_term"] = problems::to_string(o.axis_term);
    r["velocity_term"] = problems::to_string(o.velocity_term);
    r["limit_margin"] = o.limit_margin;
    r["braking_constraint"] = o.braking_constraint;
    r["position_slack_penalty"] = o.position_slack_penalty;
    r["memory_limit_mib"] = o.memory_limit_mib;
    if (!s.costs.empty()) {
      ojson costs = ojson::array();
      for (const CostTermConfig& c : s.costs) {
        ojson e{{"term", c.term}, {"weight", c.weight}};
        if (!c.params.empty()) {
          ojson params = ojson::object();
          for (const auto& [k, v] : c.params) params[k] = v;
          e["params"] = params;
        }
        costs.push_back(e);
      }
      r["costs"] = costs;
    }
    j["ocp"] = r;
  }
  {
    const SolverConfig& c = s.solver;
    ojson r;
    r["name"] = c.name;
    r["tolerance"] = c.tolerance;
    r["max_iterations"] = c.max_iterations;
    r["time_budget"] = c.time_budget;
    r["hessian"] = enum_name(c.hessian);
    r["print_level"] = c.print_level;
    ojson b = ojson::object();
    for (const auto& [k, v] : c.backend) {
      const std::string& key = k;  // a structured binding cannot be captured before clang 16
      std::visit([&](const auto& x) { b[key] = x; }, v);
    }
    r["backend"] = b;
    j["solver"] = r;
  }
}

// external_controller, controller, sensor, simulation, faults (when given).
void write_loop_sections(const Scenario& s, ojson& j) {
  const bool registered = s.external_controller.kind == ExternalControllerKind::kRegistered;
  j["external_controller"] =
      ojson{{"kind", registered ? s.external_controller.registered
                                : std::string(to_string(s.external_controller.kind))},
            {"k_h", s.external_controller.k_h},
            {"h_d", s.external_controller.h_d},
            {"k_i", s.external_controller.k_i},
            {"integral_limit", s.external_controller.integral_limit},
            {"max_reading_age", s.external_controller.max_reading_age},
            {"outlier_gate", s.external_controller.outlier_gate}};
  if (registered) j["external_controller"]["params"] = s.external_controller.params;
  if (s.external_controller.kind == ExternalControllerKind::kContactForce) {
    const ExternalControllerConfig& c = s.external_controller;
    j["external_controller"]["stiffness"] = c.stiffness;
    j["external_controller"]["desired_force"] = c.desired_force;
    j["external_controller"]["gain"] = c.gain;
    j["external_controller"]["noise"] = c.noise;
    j["external_controller"]["max_speed"] = c.max_speed;
  }
  {
    const ControllerConfig& c = s.controller;
    j["controller"] = ojson{{"kind", to_string(c.kind)},
                            {"mode", enum_name(c.mode)},
                            {"projection", enum_name(c.projection)},
                            {"external_damping", c.external_damping},
                            {"brake_fraction", c.brake_fraction},
                            {"stop_time", c.stop_time},
                            {"stall_time", c.stall_time},
                            {"held_drift", c.held_drift},
                            {"max_tool_speed_factor", c.max_tool_speed_factor},
                            {"max_lateral_error", c.max_lateral_error},
                            {"position_gain", c.position_gain},
                            {"orientation_gain", c.orientation_gain},
                            {"tracking_damping", c.tracking_damping},
                            {"solve_deadline", c.solve_deadline},
                            {"deadline_clock", enum_name(c.deadline_clock)}};
  }
  {
    const SensorOptions& o = s.sensor;
    ojson r;
    r["noise_std"] = o.noise_std;
    r["rate_hz"] = o.rate_hz;
    r["decimation"] = o.decimation;
    r["min_range"] = o.min_range;
    r["max_range"] = o.max_range;
    r["report_penetration"] = o.report_penetration;
    r["seed"] = o.seed;
    r["dropout_probability"] = o.dropout_probability;
    ojson w = ojson::array();
    for (const auto& [a, b] : o.dropout_windows) w.push_back(ojson::array({a, b}));
    r["dropout_windows"] = w;
    r["outlier_probability"] = o.outlier_probability;
    r["outlier_magnitude"] = o.outlier_magnitude;
    j["sensor"] = r;
  }
  {
    const SimulationConfig& c = s.simulation;
    ojson r;
    r["dt"] = c.dt;
    r["duration"] = c.duration;
    r["settling_time"] = c.settling_time;
    r["start"] =
        ojson{{"mode", to_string(c.start.mode)},      {"q", vec_json(c.start.q)},
              {"offset", vec3_json(c.start.offset)},  {"seed", vec_json(c.start.seed)},
              {"nominal", vec_json(c.start.nominal)}, {"limit_margin", c.start.limit_margin}};
    j["simulation"] = r;
  }
  if (s.plant.kind != PlantKind::kKinematic) {
    const PlantConfig& c = s.plant;
    j["plant"] = ojson{{"kind", to_string(c.kind)},
                       {"tool_mass", c.tool_mass},
                       {"payload_mass", c.payload_mass},
                       {"stiffness", c.stiffness},
                       {"damping", c.damping},
                       {"torque_limits", c.torque_limits},
                       {"torque_rate_limit", c.torque_rate_limit},
                       {"friction_scale", c.friction_scale},
                       {"friction_compensation", c.friction_compensation},
                       {"latency_periods", c.latency_periods},
                       {"noise_q", c.noise_q},
                       {"noise_qd", c.noise_qd},
                       {"seed", c.seed}};
    if (c.friction_model_scale) j["plant"]["friction_model_scale"] = *c.friction_model_scale;
  }
  if (!s.faults.empty()) {
    ojson f = ojson::array();
    for (const FaultWindow& w : s.faults) {
      f.push_back(ojson{{"kind", to_string(w.kind)},
                        {"start", w.start},
                        {"end", w.end},
                        {"magnitude", w.magnitude}});
    }
    j["faults"] = f;
  }
}

}  // namespace

std::string to_json(const Scenario& s) {
  ojson j;
  j["name"] = s.name;
  j["description"] = s.description;
  write_world_sections(s, j);
  write_ocp_sections(s, j);
  write_loop_sections(s, j);
  std::string out;
  detail::dump_pretty(j, out, 0);
  return out + "\n";
}

void write_scenario(const Scenario& scenario, const std::filesystem::path& file) {
  std::ofstream out(file, std::ios::binary);
  if (!out) throw ScenarioError(file.string() + ": cannot open the file for writing");
  out << to_json(scenario);
  if (!out) throw ScenarioError(file.string() + ": write failed");
}

}  // namespace ppfc::sim
