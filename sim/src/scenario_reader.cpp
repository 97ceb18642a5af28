// The scenario and problem file readers (docs/scenario.md, docs/ocp-eval.md): strict,
// section by section; the cross-section checks are in scenario_validation.cpp.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <string>
#include <unordered_set>
#include <utility>
#include <vector>

#include "ppfc/kinematics/text_file.hpp"
#include "ppfc/nlp/solver.hpp"
#include "ppfc/sim/scenario.hpp"
#include "ppfc/sim/world.hpp"
#include "scenario_json.hpp"
#include "scenario_sections.hpp"
#include "scenario_validation.hpp"

namespace ppfc::sim {

using namespace detail;  // NOLINT(google-build-using-namespace): the reader's vocabulary

namespace {

void read_robot(Reader r, RobotConfig& c, const std::filesystem::path& base) {
  r.string("urdf", c.urdf);
  if (c.urdf.empty()) r.fail_at(r.child("urdf"), "must not be empty");
  if (c.urdf.rfind("embedded:", 0) == 0) {
    if (c.urdf != "embedded:panda") {
      r.fail_at(r.child("urdf"),
                "unknown embedded robot \"" + c.urdf + "\" (known: embedded:panda)");
    }
  } else {
    c.urdf = resolve_file(c.urdf, base);
  }
  r.string("base_link", c.base_link);
  r.string("tip_link", c.tip_link);
  {
    Reader t = r.object("tool");
    // A tool offset of 1e300 m overflows the forward kinematics (a nan joint angle).
    for (auto [key, value] : {std::pair{"x", &c.tool.x}, {"y", &c.tool.y}, {"z", &c.tool.z}}) {
      t.number(key, *value, kToolOffset, "must be within [-10, 10] m");
    }
    t.number("roll", c.tool.roll);
    t.number("pitch", c.tool.pitch);
    t.number("yaw", c.tool.yaw);
    t.get("transform");  // output only (checked below)
    t.finish();
  }
  r.numbers("acceleration_limits", c.acceleration_limits);
  for (std::size_t i = 0; i < c.acceleration_limits.size(); ++i) {
    if (!(c.acceleration_limits[i] > 0.0)) {
      r.fail_at(r.child("acceleration_limits") + "[" + std::to_string(i) + "]",
                "must be > 0, got " + Reader::repr(c.acceleration_limits[i]));
    }
  }
  r.numbers("jerk_limits", c.jerk_limits);
  for (std::size_t i = 0; i < c.jerk_limits.size(); ++i) {
    if (!(c.jerk_limits[i] > 0.0)) {
      r.fail_at(r.child("jerk_limits") + "[" + std::to_string(i) + "]",
                "must be > 0, got " + Reader::repr(c.jerk_limits[i]));
    }
  }
  r.numbers("position_lower", c.position_lower);
  r.numbers("position_upper", c.position_upper);
  r.number("time_constant", c.time_constant, kNonNegative, "must be >= 0");
  r.boolean("saturate_velocity", c.saturate_velocity);
  r.finish();
}

// A direction that defines a frame with `axis` must not be parallel to it.
void require_transverse(const Reader& s, const char* key, const Eigen::Vector3d& v,
                        const char* axis_key, const Eigen::Vector3d& axis) {
  const Eigen::Vector3d a = axis.normalized();
  if ((v - v.dot(a) * a).norm() < 1e-6 * v.norm()) {
    s.fail_at(s.child(key), std::string("must not be parallel to ") + axis_key);
  }
}

void read_surface(Reader r, SurfaceConfig& c, const std::filesystem::path& base) {
  r.choice("shape", c.shape);
  read_scan(r.object("scan"), c.scan, c.shape == SurfaceShape::kScan, base);
  {
    Reader s = r.object("fillet");
    s.vec3("origin", c.fillet.origin);
    s.vec3("joint_direction", c.fillet.joint_direction, true);
    s.vec3("bisector", c.fillet.bisector, true);
    s.finish();
    require_transverse(s, "bisector", c.fillet.bisector, "joint_direction",
                       c.fillet.joint_direction);
  }
  {
    Reader s = r.object("cylinder");
    s.number("radius", c.cylinder.radius, kPositive, "must be > 0");
    s.vec3("axis_point", c.cylinder.axis_point);
    s.vec3("axis_direction", c.cylinder.axis_direction, true);
    s.vec3("reference_direction", c.cylinder.reference_direction, true);
    s.finish();
    require_transverse(s, "reference_direction", c.cylinder.reference_direction, "axis_direction",
                       c.cylinder.axis_direction);
  }
  {
    Reader s = r.object("ellipsoid");
    s.vec3("center", c.ellipsoid.center);
    s.vec3("semi_axes", c.ellipsoid.semi_axes);
    if (!(c.ellipsoid.semi_axes.minCoeff() > 0.0)) {
      s.fail_at(s.child("semi_axes"), "must all be > 0");
    }
    s.vec3("rpy", c.ellipsoid.rpy);
    s.finish();
  }
  {
    Reader s = r.object("plane");
    s.vec3("origin", c.plane.origin);
    s.vec3("normal", c.plane.normal, true);
    s.vec3("u_direction", c.plane.u_direction, true);
    s.finish();
  }
  r.finish();
}

void read_calibration(Reader r, CalibrationConfig& c, const SurfaceConfig& surface,
                      const RasterOptions& raster, bool& check_transform, json& transform) {
  r.number("translation_mm", c.translation_mm);
  r.number(
      "rotation_deg", c.rotation_deg, [](double x) { return std::abs(x) <= 180.0; },
      "must be in [-180, 180]");
  r.boolean("random_directions", c.random_directions);
  r.unsigned64("seed", c.seed);
  r.vec3("translation_direction", c.translation_direction, c.translation_mm != 0.0);
  r.vec3("rotation_axis", c.rotation_axis, c.rotation_deg != 0.0);
  if (const json* p = r.get("pivot")) {
    if (p->is_string()) {
      if (p->get<std::string>() != "raster_center") {
        r.fail_at(r.child("pivot"), "expected 3 numbers or \"raster_center\"");
      }
      Scenario tmp;
      tmp.surface = surface;
      tmp.path.raster = raster;
      try {
        c.pivot = raster_center(*make_nominal_surface(tmp), raster);
      } catch (const std::exception& e) {
        r.fail_at(r.child("pivot"), std::string("cannot compute the raster centre: ") + e.what());
      }
    } else {
      r.vec3("pivot", c.pivot);
    }
  }
  if (c.random_directions) {
    const auto d = random_calibration_directions(c.seed);
    c.translation_direction = d.translation_direction;
    c.rotation_axis = d.rotation_axis;
  } else {
    // Normalised, but a vector already of unit length to rounding is kept as it is: the
    // normalised vector written by to_json must read back to the same digits (normalising
    // twice can change the last bit).
    const auto unit = [](Eigen::Vector3d& v) {
      const double n2 = v.squaredNorm();
      if (n2 > 0 && std::abs(n2 - 1.0) > 1e-15) v /= std::sqrt(n2);
    };
    unit(c.translation_direction);
    unit(c.rotation_axis);
  }
  if (const json* t = r.get("transform")) {
    check_transform = true;
    transform = *t;
  }
  r.finish();
}

void read_raster(Reader r, RasterOptions& o) {
  r.number("area_width", o.area_width, kPositive, "must be > 0");
  r.number("area_length", o.area_length, kPositive, "must be > 0");
  r.number("line_spacing", o.line_spacing, kPositive, "must be > 0");
  r.number("point_spacing", o.point_spacing, kPositive, "must be > 0");
  r.number("height", o.height, kNonNegative, "must be >= 0");
  r.number("center_u", o.center_u);
  r.number("center_v", o.center_v);
  std::string corner = to_string(o.start_corner);
  r.choice("start_corner", corner, {"min_u_min_v", "max_u_min_v", "min_u_max_v", "max_u_max_v"});
  o.start_corner = start_corner_from_string(corner);
  std::string along = to_string(o.lines_along);
  r.choice("lines_along", along, {"u", "v"});
  o.lines_along = line_direction_from_string(along);
  r.finish();
  // Tiny spacings would make the generator allocate without bound (and overflow its
  // counts): the raster is limited to kMaxPathPoints.
  const double lines = std::ceil(o.area_length / o.line_spacing) + 1.0;
  const double per_line = std::ceil(o.area_width / o.point_spacing) + 1.0;
  if (!(lines * per_line <= kMaxPathPoints)) {
    r.fail("about " + Reader::repr(lines) + " lines of " + Reader::repr(per_line) +
           " points, more than the limit of " + Reader::repr(kMaxPathPoints) +
           " points: increase line_spacing or point_spacing");
  }
}

void read_path(Reader r, PathConfig& c, const std::filesystem::path& base) {
  r.choice("source", c.source);
  r.choice("segment_switching", c.segment_switching);
  r.string("csv_file", c.csv_file);
  c.csv_file = resolve_file(c.csv_file, base);
  if (c.source == PathSource::kCsv && c.csv_file.empty()) {
    r.fail_at(r.child("csv_file"), "required when source is \"csv\"");
  }
  read_raster(r.object("raster"), c.raster);
  {
    Reader f = r.object("fillet");
    f.number("length", c.fillet.length, kPositive, "must be > 0");
    f.number("start", c.fillet.start);
    f.number("point_spacing", c.fillet.point_spacing, kPositive, "must be > 0");
    f.number("height", c.fillet.height, kNonNegative, "must be >= 0");
    f.finish();
    if (!(c.fillet.length / c.fillet.point_spacing <= kMaxPathPoints)) {
      f.fail_at(f.child("point_spacing"),
                "gives more than the limit of " + Reader::repr(kMaxPathPoints) + " points");
    }
  }
  r.finish();
}

// ocp.costs: [{"term": name, "weight": w, "params": {key: number}}, ...]; every term
// is created once here so that unknown names and bad parameters fail while reading.
void read_costs(Reader& r, const json& v, std::vector<CostTermConfig>& out,
                const problems::CostTermRegistry& registry) {
  const std::string p = r.child("costs");
  if (!v.is_array()) r.fail_at(p, "expected an array of {term, weight, params}");
  out.clear();
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string pi = p + "[" + std::to_string(i) + "]";
    if (!v[i].is_object()) {
      r.fail_at(pi, "expected an object, got " + std::string(type_name(v[i])));
    }
    Reader e(r.source(), v[i], pi);
    CostTermConfig c;
    if (!e.has("term")) e.fail_at(e.child("term"), "required");
    e.string("term", c.term);
    if (!registry.contains(c.term)) {
      std::string known;
      for (const auto& n : registry.names()) known += (known.empty() ? "" : ", ") + n;
      e.fail_at(e.child("term"), "unknown cost term \"" + c.term + "\" (known: " + known + ")");
    }
    e.number("weight", c.weight, kNonNegative, "must be >= 0");
    if (const json* params = e.get("params")) {
      const std::string pp = e.child("params");
      if (!params->is_object()) {
        e.fail_at(pp, "expected an object of numbers, got " + std::string(type_name(*params)));
      }
      for (auto it = params->begin(); it != params->end(); ++it) {
        c.params[it.key()] = e.number_value(it.value(), pp + "." + it.key());
      }
      try {
        (void)registry.create(c.term, c.params);
      } catch (const std::exception& ex) {
        e.fail_at(pp, ex.what());
      }
    } else {
      try {
        (void)registry.create(c.term, c.params);
      } catch (const std::exception& ex) {
        e.fail_at(e.child("term"), ex.what());
      }
    }
    e.finish();
    out.push_back(std::move(c));
  }
}

void read_ocp(Reader r, problems::OcpOptions& o, std::vector<CostTermConfig>& costs,
              const problems::CostTermRegistry& registry) {
  if (const json* c = r.get("costs")) read_costs(r, *c, costs, registry);
  r.integer(
      "hp", o.hp, [](int x) { return x >= 1; }, "must be >= 1");
  r.number("dt", o.dt, kPositive, "must be > 0");
  r.number("v_d", o.v_d, kPositive, "must be > 0");
  {
    Reader w = r.object("weights");
    w.number("lateral_error", o.weights.lateral_error, kNonNegative, "must be >= 0");
    w.number("axis_alignment", o.weights.axis_alignment, kNonNegative, "must be >= 0");
    w.number("tangential_speed", o.weights.tangential_speed, kNonNegative, "must be >= 0");
    w.number("input", o.weights.input, kNonNegative, "must be >= 0");
    w.number("input_rate", o.weights.input_rate, kNonNegative, "must be >= 0");
    w.number("joint_velocity", o.weights.joint_velocity, kNonNegative, "must be >= 0");
    w.number("axis_cross", o.weights.axis_cross, kNonNegative, "must be >= 0");
    w.number("joint_velocity_deviation", o.weights.joint_velocity_deviation, kNonNegative,
             "must be >= 0");
    w.finish();
  }
  std::string f = problems::to_string(o.formulation);
  r.choice("formulation", f, {"condensed", "sparse"});
  o.formulation = problems::formulation_from_string(f);
  r.boolean("acceleration_bounds", o.acceleration_bounds);
  r.number("outer_tolerance", o.outer_tolerance, kPositive, "must be > 0");
  r.integer(
      "max_outer_iterations", o.max_outer_iterations, [](int x) { return x >= 1; }, "must be >= 1");
  r.choice("axis_interpolation", o.axis_interpolation);
  std::string axis_term = problems::to_string(o.axis_term);
  r.choice("axis_term", axis_term, {"axis_alignment", "axis_cross"});
  o.axis_term = problems::axis_term_from_string(axis_term);
  std::string velocity_term = problems::to_string(o.velocity_term);
  r.choice("velocity_term", velocity_term, {"joint_velocity", "joint_velocity_deviation"});
  o.velocity_term = problems::velocity_term_from_string(velocity_term);
  r.number(
      "limit_margin", o.limit_margin, [](double x) { return x >= 0.0 && x < 0.5; },
      "must be in [0, 0.5)");
  r.boolean("braking_constraint", o.braking_constraint);
  r.number("position_slack_penalty", o.position_slack_penalty, kNonNegative, "must be >= 0");
  r.number("memory_limit_mib", o.memory_limit_mib, kPositive, "must be > 0");
  r.finish();
  try {
    o.validate();
  } catch (const std::exception& e) {
    r.fail(e.what());
  }
}

void read_solver(Reader r, SolverConfig& c) {
  r.string("name", c.name);
  if (c.name.empty()) r.fail_at(r.child("name"), "must not be empty");
  if (const auto names = nlp::solver_names();
      std::find(names.begin(), names.end(), c.name) == names.end()) {
    std::string known;
    for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
    r.fail_at(r.child("name"), "unknown solver \"" + c.name + "\" (known: " + known + ")");
  }
  r.number("tolerance", c.tolerance, kPositive, "must be > 0");
  r.integer(
      "max_iterations", c.max_iterations, [](int x) { return x >= 1; }, "must be >= 1");
  r.number("time_budget", c.time_budget);
  r.choice("hessian", c.hessian);
  r.integer(
      "print_level", c.print_level, [](int x) { return x >= 0; }, "must be >= 0");
  if (const json* b = r.get("backend")) {
    const std::string p = r.child("backend");
    if (!b->is_object()) r.fail_at(p, "expected an object, got " + std::string(type_name(*b)));
    c.backend.clear();
    for (auto it = b->begin(); it != b->end(); ++it) {
      const json& v = it.value();
      if (v.is_number_integer()) {
        const bool fits = v.is_number_unsigned()
                              ? v.get<std::uint64_t>() <=
                                    static_cast<std::uint64_t>(std::numeric_limits<int>::max())
                              : v.get<long long>() >= std::numeric_limits<int>::min() &&
                                    v.get<long long>() <= std::numeric_limits<int>::max();
        if (!fits) r.fail_at(p + "." + it.key(), "integer out of range, got " + v.dump());
        c.backend[it.key()] = static_cast<int>(v.get<long long>());
      } else if (v.is_number_float()) {
        c.backend[it.key()] = v.get<double>();
      } else if (v.is_string()) {
        c.backend[it.key()] = v.get<std::string>();
      } else {
        r.fail_at(p + "." + it.key(),
                  "expected an integer, a number or a string, got " + std::string(type_name(v)));
      }
    }
  }
  // The backend judges its own options: created once here, a refused one fails while
  // reading rather than at every solve (nlp::Solver::option_problems).
  if (const std::string refused =
          nlp::make_solver(c.name, make_solver_options(c))->option_problems();
      !refused.empty()) {
    r.fail_at(r.get("backend") != nullptr ? r.child("backend") : r.child("name"),
              "solver \"" + c.name + "\" refuses its options: " + refused);
  }
  r.finish();
}

void read_simulation(Reader r, SimulationConfig& c) {
  r.number("dt", c.dt, kPositive, "must be > 0");
  r.number("duration", c.duration, kPositive, "must be > 0");
  r.number("settling_time", c.settling_time, kNonNegative, "must be >= 0");
  {
    Reader s = r.object("start");
    s.choice("mode", c.start.mode);
    s.vector("q", c.start.q);
    s.vec3("offset", c.start.offset);
    s.vector("seed", c.start.seed);
    s.vector("nominal", c.start.nominal);
    s.number("limit_margin", c.start.limit_margin, kNonNegative, "must be >= 0");
    s.finish();
  }
  r.finish();
}

// The defaults of default_scenario() that belong to the embedded Panda: for another
// URDF, the acceleration and jerk limits are none (unless given) and the start postures follow
// the chain (check_with_chain: the middle of each joint range).
void forget_panda_defaults(Reader& r, Scenario& s) {
  if (s.robot.urdf == "embedded:panda") return;
  if (!r.object("robot").has("acceleration_limits")) s.robot.acceleration_limits.clear();
  if (!r.object("robot").has("jerk_limits")) s.robot.jerk_limits.clear();
  s.simulation.start.q.resize(0);
  s.simulation.start.seed.resize(0);
  s.simulation.start.nominal.resize(0);
}

}  // namespace

namespace {
Scenario read_scenario(const json& root, const std::string& source,
                       const std::filesystem::path& base_directory,
                       const problems::CostTermRegistry& registry) {
  Scenario s = default_scenario();
  Reader r(source, root, "");
  r.string("name", s.name);
  r.string("description", s.description);
  read_robot(r.object("robot"), s.robot, base_directory);
  forget_panda_defaults(r, s);
  read_surface(r.object("surface"), s.surface, base_directory);
  read_path(r.object("path"), s.path, base_directory);
  bool check_transform = false;
  json transform;
  read_calibration(r.object("calibration"), s.calibration, s.surface, s.path.raster,
                   check_transform, transform);
  read_ocp(r.object("ocp"), s.ocp, s.costs, registry);
  read_solver(r.object("solver"), s.solver);
  read_external(r.object("external_controller"), s.external_controller);
  read_controller(r.object("controller"), s.controller);
  read_sensor(r.object("sensor"), s.sensor);
  read_simulation(r.object("simulation"), s.simulation);
  read_plant(r.object("plant"), s.plant);
  if (const json* f = r.get("faults")) read_faults(r, *f, s.faults);
  r.finish();

  check_scenario(r, root, source, s, check_transform ? &transform : nullptr);
  return s;
}
}  // namespace

Scenario parse_scenario(std::string_view text, std::string_view source,
                        const std::filesystem::path& base_directory,
                        const problems::CostTermRegistry& registry) {
  return read_scenario(parse_json_text(text, std::string(source)), std::string(source),
                       base_directory, registry);
}

OcpProblemFile parse_ocp_problem(std::string_view text, std::string_view source_view,
                                 const std::filesystem::path& base_directory,
                                 const problems::CostTermRegistry& registry) {
  const std::string source(source_view);
  const json root = parse_json_text(text, source);
  OcpProblemFile f;
  f.scenario = default_scenario();
  Scenario& s = f.scenario;
  Reader r(source, root, "");
  read_robot(r.object("robot"), s.robot, base_directory);
  forget_panda_defaults(r, s);
  read_surface(r.object("surface"), s.surface, base_directory);
  read_path(r.object("path"), s.path, base_directory);
  read_ocp(r.object("ocp"), s.ocp, s.costs, registry);
  {
    Reader st = r.object("state");
    if (!r.has("state")) r.fail_at("state", "required: {\"q\": [...], \"qd\": [...], ...}");
    st.vector("q", f.q);
    st.vector("qd", f.qd);
    st.vector("u0", f.u0);
    int k0 = 0;
    st.integer(
        "k0", k0, [](int x) { return x >= 0; }, "must be >= 0");
    f.k0 = static_cast<std::size_t>(k0);
    st.finish();
    if (f.q.size() == 0) st.fail_at("state.q", "required");
    if (f.qd.size() == 0) f.qd = Eigen::VectorXd::Zero(f.q.size());
    if (f.u0.size() == 0) f.u0 = Eigen::VectorXd::Zero(f.q.size());
  }
  r.vector("mu", f.mu);
  r.finish();
  check_csv_path(r, s.path);
  check_with_chain(source, s);
  const int n = make_chain(s).num_joints();
  auto size_check = [&](const Eigen::VectorXd& v, const char* key, Eigen::Index expected) {
    if (v.size() != expected) {
      r.fail_at(
          key, "has " + std::to_string(v.size()) + " values, expected " + std::to_string(expected));
    }
  };
  size_check(f.q, "state.q", n);
  size_check(f.qd, "state.qd", n);
  size_check(f.u0, "state.u0", n);
  if (f.mu.size() == 0) f.mu = Eigen::VectorXd::Zero(n * s.ocp.hp);
  size_check(f.mu, "mu", static_cast<Eigen::Index>(n) * s.ocp.hp);
  return f;
}

namespace {
// Scenario and problem files are a few kB: the usual 64 MiB cap of read_text_file.
std::string read_json_file(const std::filesystem::path& file) {
  try {
    return kinematics::read_text_file(file, "JSON file");
  } catch (const kinematics::TextFileError& e) {
    throw ScenarioError(file.string() + ": (top level): " + e.what());
  }
}
}  // namespace

OcpProblemFile load_ocp_problem(const std::filesystem::path& file,
                                const problems::CostTermRegistry& registry) {
  return parse_ocp_problem(read_json_file(file), file.string(), file.parent_path(), registry);
}

Scenario load_scenario(const std::filesystem::path& file,
                       const problems::CostTermRegistry& registry) {
  return parse_scenario(read_json_file(file), file.string(), file.parent_path(), registry);
}

Scenario load_scenario_with_overrides(const std::filesystem::path& file, std::string_view overrides,
                                      const problems::CostTermRegistry& registry) {
  const std::string source = file.empty() ? "the embedded scenario" : file.string();
  const std::string text = file.empty() ? std::string("{}") : read_json_file(file);
  json root = parse_json_text(text, source);
  const json patch = parse_json_text(overrides, source + " (command-line overrides)");
  if (!patch.is_object()) {
    throw ScenarioError(source + " (command-line overrides): (top level): expected an object");
  }
  root.merge_patch(patch);
  return read_scenario(root, source, file.empty() ? std::filesystem::path() : file.parent_path(),
                       registry);
}

}  // namespace ppfc::sim
