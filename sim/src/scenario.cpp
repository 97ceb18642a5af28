#include "ppfc/sim/scenario.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <set>
#include <sstream>
#include <utility>

#include "ppfc/kinematics/error.hpp"
#include "ppfc/kinematics/evaluate.hpp"
#include "ppfc/kinematics/panda.hpp"
#include "ppfc/nlp/solver.hpp"
#include "ppfc/problems/residuals.hpp"
#include "ppfc/problems/variants.hpp"

namespace ppfc::sim {

using json = nlohmann::json;
using ojson = nlohmann::ordered_json;

Eigen::VectorXd panda_home() {
  Eigen::VectorXd q(7);
  const double pi = std::numbers::pi;
  q << 0.0, -pi / 4, 0.0, -3 * pi / 4, 0.0, pi / 2, pi / 4;
  return q;
}

Eigen::Isometry3d ToolOffset::transform() const {
  return kinematics::transform_from_xyz_rpy(x, y, z, roll, pitch, yaw);
}

const char* to_string(SurfaceShape shape) {
  switch (shape) {
    case SurfaceShape::kCylinder:
      return "cylinder";
    case SurfaceShape::kEllipsoid:
      return "ellipsoid";
    case SurfaceShape::kPlane:
      return "plane";
    case SurfaceShape::kFillet:
      return "fillet";
  }
  return "?";
}

Eigen::Isometry3d CalibrationConfig::transform() const {
  return calibration_error(translation_mm, rotation_deg, translation_direction, rotation_axis,
                           pivot);
}

Scenario default_scenario() {
  Scenario s;
  s.description =
      "3-D bio-printing on a forearm-like cylinder (radius 40 mm, axis along y through "
      "(0.45, 0, 0.36) m) with the embedded Panda and a 0.1 m print head; 28 mm x 28 mm "
      "raster at 0.8 mm; true surface off by 2 mm and 1 degree";
  s.simulation.start.q = panda_home();
  s.simulation.start.seed = panda_home();
  s.simulation.start.nominal = panda_home();
  s.robot.acceleration_limits.assign(kinematics::kPandaAccelerationLimits.begin(),
                                     kinematics::kPandaAccelerationLimits.end());
  return s;
}

// ============================================================================ reading
namespace {

const char* type_name(const json& j) {
  return j.type_name();
}

// The message of a JSON syntax error. nlohmann's parse errors carry the line and column;
// a number too large for a double (out_of_range.406, "number overflow parsing '1e999'")
// does not, so the token is looked up in the text to name its line.
std::string json_error(const json::exception& e, std::string_view text) {
  std::string what = e.what();
  const std::size_t open = what.find('\'');
  const std::size_t close = what.rfind('\'');
  if (e.id == 406 && open != std::string::npos && close > open + 1) {
    const std::string token = what.substr(open + 1, close - open - 1);
    const std::size_t at = text.find(token);
    if (at != std::string_view::npos) {
      const auto line =
          1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n');
      const std::size_t line_start = text.rfind('\n', at);
      const std::size_t column = line_start == std::string_view::npos ? at + 1 : at - line_start;
      what += " at line " + std::to_string(line) + ", column " + std::to_string(column) +
              " (not representable as a double)";
    }
  }
  return what;
}

class Reader {
 public:
  Reader(std::string source, const json& j, std::string path)
      : source_(std::move(source)), j_(&j), path_(std::move(path)) {
    if (!j.is_object()) fail("expected an object, got " + std::string(type_name(j)));
  }

  [[noreturn]] void fail(const std::string& what) const { fail_at(path_, what); }
  [[noreturn]] void fail_at(const std::string& path, const std::string& what) const {
    throw ScenarioError(source_ + ": " + (path.empty() ? std::string("(top level)") : path) + ": " +
                        what);
  }
  std::string child(const std::string& key) const {
    return path_.empty() ? key : path_ + "." + key;
  }
  const std::string& source() const { return source_; }

  const json* get(const std::string& key) {
    used_.insert(key);
    auto it = j_->find(key);
    return it == j_->end() ? nullptr : &*it;
  }
  bool has(const std::string& key) const { return j_->contains(key); }

  Reader object(const std::string& key) {
    static const json empty = json::object();
    const json* v = get(key);
    return Reader(source_, v ? *v : empty, child(key));
  }

  double number_value(const json& v, const std::string& p) const {
    if (!v.is_number()) fail_at(p, "expected a number, got " + std::string(type_name(v)));
    const double x = v.get<double>();
    if (!std::isfinite(x)) fail_at(p, "must be finite");
    return x;
  }
  void number(const std::string& key, double& out) {
    if (const json* v = get(key)) out = number_value(*v, child(key));
  }
  // Checked number: `ok(x)` false -> fail with `rule`.
  template <class Ok>
  void number(const std::string& key, double& out, Ok ok, const char* rule) {
    number(key, out);
    if (!ok(out)) fail_at(child(key), std::string(rule) + ", got " + repr(out));
  }
  void integer(const std::string& key, int& out) {
    if (const json* v = get(key)) {
      if (!v->is_number_integer()) {
        fail_at(child(key), "expected an integer, got " + std::string(type_name(*v)));
      }
      const auto x = v->get<long long>();
      if ((v->is_number_unsigned() &&
           v->get<std::uint64_t>() > static_cast<std::uint64_t>(std::numeric_limits<int>::max())) ||
          x < std::numeric_limits<int>::min() || x > std::numeric_limits<int>::max()) {
        fail_at(child(key), "integer out of range, got " + v->dump());
      }
      out = static_cast<int>(x);
    }
  }
  template <class Ok>
  void integer(const std::string& key, int& out, Ok ok, const char* rule) {
    integer(key, out);
    if (!ok(out)) fail_at(child(key), std::string(rule) + ", got " + std::to_string(out));
  }
  void unsigned64(const std::string& key, std::uint64_t& out) {
    if (const json* v = get(key)) {
      if (!v->is_number_integer() ||
          (v->is_number_integer() && !v->is_number_unsigned() && v->get<long long>() < 0)) {
        fail_at(child(key), "expected a non-negative integer, got " + v->dump());
      }
      out = v->get<std::uint64_t>();
    }
  }
  void boolean(const std::string& key, bool& out) {
    if (const json* v = get(key)) {
      if (!v->is_boolean()) {
        fail_at(child(key), "expected true or false, got " + std::string(type_name(*v)));
      }
      out = v->get<bool>();
    }
  }
  void string(const std::string& key, std::string& out) {
    if (const json* v = get(key)) {
      if (!v->is_string()) {
        fail_at(child(key), "expected a string, got " + std::string(type_name(*v)));
      }
      out = v->get<std::string>();
    }
  }
  void choice(const std::string& key, std::string& out, std::initializer_list<const char*> known) {
    string(key, out);
    std::string list;
    for (const char* k : known) {
      if (out == k) return;
      list += (list.empty() ? "" : ", ") + std::string(k);
    }
    fail_at(child(key), "unknown value \"" + out + "\" (known: " + list + ")");
  }
  std::vector<double> numbers_value(const json& v, const std::string& p) const {
    if (!v.is_array()) fail_at(p, "expected an array of numbers, got " + std::string(type_name(v)));
    std::vector<double> out;
    for (std::size_t i = 0; i < v.size(); ++i) {
      out.push_back(number_value(v[i], p + "[" + std::to_string(i) + "]"));
    }
    return out;
  }
  void numbers(const std::string& key, std::vector<double>& out) {
    if (const json* v = get(key)) out = numbers_value(*v, child(key));
  }
  void vector(const std::string& key, Eigen::VectorXd& out) {
    if (const json* v = get(key)) {
      const auto x = numbers_value(*v, child(key));
      out = Eigen::Map<const Eigen::VectorXd>(x.data(), static_cast<Eigen::Index>(x.size()));
    }
  }
  void vec3(const std::string& key, Eigen::Vector3d& out, bool nonzero = false) {
    if (const json* v = get(key)) {
      const auto x = numbers_value(*v, child(key));
      if (x.size() != 3) {
        fail_at(child(key), "expected 3 numbers, got " + std::to_string(x.size()));
      }
      out = Eigen::Vector3d(x[0], x[1], x[2]);
    }
    if (nonzero && out.norm() < 1e-12) fail_at(child(key), "must be a non-zero vector");
  }

  // Unknown keys.
  void finish() const {
    for (auto it = j_->begin(); it != j_->end(); ++it) {
      if (!used_.count(it.key())) {
        std::string known;
        for (const auto& k : used_) known += (known.empty() ? "" : ", ") + k;
        fail_at(child(it.key()), "unknown key (known here: " + known + ")");
      }
    }
  }

  static std::string repr(double x) {
    std::ostringstream os;
    os.precision(17);
    os << x;
    return os.str();
  }

 private:
  std::string source_;
  const json* j_;
  std::string path_;
  std::set<std::string> used_;
};

// The most points a generated path (raster or fillet) may have.
constexpr double kMaxPathPoints = 1e6;
constexpr auto kPositive = [](double x) { return x > 0.0; };
constexpr auto kNonNegative = [](double x) { return x >= 0.0; };
constexpr auto kProbability = [](double x) { return x >= 0.0 && x <= 1.0; };

std::string resolve_file(const std::string& name, const std::filesystem::path& base) {
  if (name.empty()) return name;
  std::filesystem::path p(name);
  if (p.is_relative() && !base.empty()) p = base / p;
  return p.lexically_normal().string();
}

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
    t.number("x", c.tool.x);
    t.number("y", c.tool.y);
    t.number("z", c.tool.z);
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
  r.number("time_constant", c.time_constant, kNonNegative, "must be >= 0");
  r.boolean("saturate_velocity", c.saturate_velocity);
  r.finish();
}

void read_surface(Reader r, SurfaceConfig& c) {
  std::string shape = to_string(c.shape);
  r.choice("shape", shape, {"cylinder", "ellipsoid", "plane", "fillet"});
  c.shape = shape == "cylinder"    ? SurfaceShape::kCylinder
            : shape == "ellipsoid" ? SurfaceShape::kEllipsoid
            : shape == "fillet"    ? SurfaceShape::kFillet
                                   : SurfaceShape::kPlane;
  {
    Reader s = r.object("fillet");
    s.vec3("origin", c.fillet.origin);
    s.vec3("joint_direction", c.fillet.joint_direction, true);
    s.vec3("bisector", c.fillet.bisector, true);
    s.finish();
    const Eigen::Vector3d a = c.fillet.joint_direction.normalized();
    const Eigen::Vector3d b = c.fillet.bisector;
    if ((b - b.dot(a) * a).norm() < 1e-6 * b.norm()) {
      s.fail_at(s.child("bisector"), "must not be parallel to joint_direction");
    }
  }
  {
    Reader s = r.object("cylinder");
    s.number("radius", c.cylinder.radius, kPositive, "must be > 0");
    s.vec3("axis_point", c.cylinder.axis_point);
    s.vec3("axis_direction", c.cylinder.axis_direction, true);
    s.vec3("reference_direction", c.cylinder.reference_direction, true);
    s.finish();
    const Eigen::Vector3d a = c.cylinder.axis_direction.normalized();
    const Eigen::Vector3d rr = c.cylinder.reference_direction;
    if ((rr - rr.dot(a) * a).norm() < 1e-6 * rr.norm()) {
      s.fail_at(s.child("reference_direction"), "must not be parallel to axis_direction");
    }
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
  r.choice("source", c.source, {"raster", "csv", "fillet"});
  r.choice("segment_switching", c.segment_switching, {"end_plane", "bisector"});
  r.string("csv_file", c.csv_file);
  c.csv_file = resolve_file(c.csv_file, base);
  if (c.source == "csv" && c.csv_file.empty()) {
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
void read_costs(Reader& r, const json& v, std::vector<CostTermConfig>& out) {
  const std::string p = r.child("costs");
  if (!v.is_array()) r.fail_at(p, "expected an array of {term, weight, params}");
  problems::register_variant_terms();
  const auto& registry = problems::CostTermRegistry::global();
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

void read_ocp(Reader r, problems::OcpOptions& o, std::vector<CostTermConfig>& costs) {
  if (const json* c = r.get("costs")) read_costs(r, *c, costs);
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
    w.finish();
  }
  std::string f = problems::to_string(o.formulation);
  r.choice("formulation", f, {"condensed", "sparse"});
  o.formulation = problems::formulation_from_string(f);
  r.boolean("acceleration_bounds", o.acceleration_bounds);
  r.number("outer_tolerance", o.outer_tolerance, kPositive, "must be > 0");
  r.integer(
      "max_outer_iterations", o.max_outer_iterations, [](int x) { return x >= 1; }, "must be >= 1");
  std::string ai =
      o.axis_interpolation == problems::AxisInterpolation::kClamped ? "clamped" : "extrapolated";
  r.choice("axis_interpolation", ai, {"extrapolated", "clamped"});
  o.axis_interpolation = ai == "clamped" ? problems::AxisInterpolation::kClamped
                                         : problems::AxisInterpolation::kExtrapolated;
  r.number(
      "limit_margin", o.limit_margin, [](double x) { return x >= 0.0 && x < 0.5; },
      "must be in [0, 0.5)");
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
  r.choice("hessian", c.hessian, {"auto", "exact", "gauss_newton", "quasi_newton"});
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
  r.finish();
}

void read_external(Reader r, ExternalControllerConfig& c) {
  r.choice("kind", c.kind, {"layer_height", "contact_force", "none"});
  r.number("k_h", c.k_h, kNonNegative, "must be >= 0");
  r.number("h_d", c.h_d, kNonNegative, "must be >= 0");
  r.number("stiffness", c.stiffness, kPositive, "must be > 0");
  r.number("desired_force", c.desired_force, kNonNegative, "must be >= 0");
  r.number("gain", c.gain, kNonNegative, "must be >= 0");
  r.number("noise", c.noise, kNonNegative, "must be >= 0");
  r.number("max_speed", c.max_speed, kPositive, "must be > 0");
  r.number("max_reading_age", c.max_reading_age, kPositive, "must be > 0");
  r.number("outlier_gate", c.outlier_gate, kPositive, "must be > 0");
  r.finish();
}

void read_controller(Reader r, ControllerConfig& c) {
  r.choice("kind", c.kind, {"ppfc", "tracking"});
  r.choice("projection", c.projection, {"joint_space", "task_space", "none"});
  r.number("external_damping", c.external_damping, kNonNegative, "must be >= 0");
  r.number(
      "brake_fraction", c.brake_fraction, [](double x) { return x > 0.0 && x <= 1.0; },
      "must be in (0, 1]");
  r.number("stop_time", c.stop_time, kPositive, "must be > 0");
  r.number("position_gain", c.position_gain, kNonNegative, "must be >= 0");
  r.number("orientation_gain", c.orientation_gain, kNonNegative, "must be >= 0");
  r.number("tracking_damping", c.tracking_damping, kNonNegative, "must be >= 0");
  r.number("solve_deadline", c.solve_deadline, kNonNegative, "must be >= 0 (0: no deadline)");
  r.finish();
}

// faults: [{"kind": name, "start": t0, "end": t1, "magnitude": m}, ...]
void read_faults(Reader& r, const json& v, std::vector<FaultWindow>& out) {
  const std::string p = r.child("faults");
  if (!v.is_array()) r.fail_at(p, "expected an array of {kind, start, end, magnitude}");
  out.clear();
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string pi = p + "[" + std::to_string(i) + "]";
    if (!v[i].is_object()) {
      r.fail_at(pi, "expected an object, got " + std::string(type_name(v[i])));
    }
    Reader e(r.source(), v[i], pi);
    FaultWindow w;
    std::string kind;
    if (!e.has("kind")) e.fail_at(e.child("kind"), "required");
    e.string("kind", kind);
    try {
      w.kind = fault_kind_from_string(kind);
    } catch (const std::exception& ex) {
      e.fail_at(e.child("kind"), ex.what());
    }
    if (!e.has("start")) e.fail_at(e.child("start"), "required");
    if (!e.has("end")) e.fail_at(e.child("end"), "required");
    e.number("start", w.start, kNonNegative, "must be >= 0");
    e.number("end", w.end);
    if (!(w.end >= w.start)) {
      e.fail_at(e.child("end"),
                "must be >= start (" + Reader::repr(w.start) + "), got " + Reader::repr(w.end));
    }
    e.number("magnitude", w.magnitude, kNonNegative, "must be >= 0 (0: the default)");
    e.finish();
    out.push_back(w);
  }
}

void read_sensor(Reader r, SensorOptions& o) {
  r.number("noise_std", o.noise_std, kNonNegative, "must be >= 0");
  r.number("rate_hz", o.rate_hz, kNonNegative, "must be >= 0 (0: every call)");
  r.integer(
      "decimation", o.decimation, [](int x) { return x >= 1; }, "must be >= 1");
  r.number("min_range", o.min_range);
  r.number("max_range", o.max_range);
  if (!(o.min_range < o.max_range)) {
    r.fail_at(r.child("max_range"), "must be > min_range (" + Reader::repr(o.min_range) +
                                        "), got " + Reader::repr(o.max_range));
  }
  r.boolean("report_penetration", o.report_penetration);
  r.unsigned64("seed", o.seed);
  r.number("dropout_probability", o.dropout_probability, kProbability, "must be in [0, 1]");
  if (const json* w = r.get("dropout_windows")) {
    const std::string p = r.child("dropout_windows");
    if (!w->is_array()) r.fail_at(p, "expected an array of [t0, t1] pairs");
    o.dropout_windows.clear();
    for (std::size_t i = 0; i < w->size(); ++i) {
      const std::string pi = p + "[" + std::to_string(i) + "]";
      const auto x = r.numbers_value((*w)[i], pi);
      if (x.size() != 2) r.fail_at(pi, "expected [t0, t1]");
      if (x[1] < x[0]) r.fail_at(pi, "t1 must be >= t0");
      o.dropout_windows.emplace_back(x[0], x[1]);
    }
  }
  r.number("outlier_probability", o.outlier_probability, kProbability, "must be in [0, 1]");
  r.number("outlier_magnitude", o.outlier_magnitude, kNonNegative, "must be >= 0");
  r.finish();
}

void read_simulation(Reader r, SimulationConfig& c) {
  r.number("dt", c.dt, kPositive, "must be > 0");
  r.number("duration", c.duration, kPositive, "must be > 0");
  r.number("settling_time", c.settling_time, kNonNegative, "must be >= 0");
  {
    Reader s = r.object("start");
    s.choice("mode", c.start.mode, {"auto", "explicit"});
    s.vector("q", c.start.q);
    s.vec3("offset", c.start.offset);
    s.vector("seed", c.start.seed);
    s.vector("nominal", c.start.nominal);
    s.number("limit_margin", c.start.limit_margin, kNonNegative, "must be >= 0");
    s.finish();
  }
  r.finish();
}

ojson vec_json(const Eigen::VectorXd& v) {
  ojson a = ojson::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}
ojson vec3_json(const Eigen::Vector3d& v) {
  return ojson::array({v.x(), v.y(), v.z()});
}

ojson transform_json(const Eigen::Isometry3d& T) {
  ojson t;
  t["translation"] = vec3_json(T.translation());
  ojson rot = ojson::array();
  for (int i = 0; i < 3; ++i) rot.push_back(vec3_json(T.linear().row(i).transpose()));
  t["rotation"] = rot;
  return t;
}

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
    out += "\n" + std::string(static_cast<std::size_t>(indent), ' ') + "}";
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
    out += "\n" + std::string(static_cast<std::size_t>(indent), ' ') + "]";
  } else {
    out += j.dump();
  }
}

void check_transform_json(const Reader& r, const std::string& path, const json& given,
                          const Eigen::Isometry3d& expected) {
  const json want = json::parse(transform_json(expected).dump());
  auto fail = [&]() {
    r.fail_at(path,
              "does not match the transform the other keys define (it is written for "
              "information only: delete it or make it consistent); expected " +
                  want.dump());
  };
  if (!given.is_object() || given.size() != 2 || !given.contains("translation") ||
      !given.contains("rotation")) {
    fail();
  }
  try {
    const auto t = given.at("translation").get<std::vector<double>>();
    const auto R = given.at("rotation").get<std::vector<std::vector<double>>>();
    if (t.size() != 3 || R.size() != 3) fail();
    double err = 0.0;
    for (int i = 0; i < 3; ++i) {
      err = std::max(err, std::abs(t[static_cast<std::size_t>(i)] - expected.translation()[i]));
      if (R[static_cast<std::size_t>(i)].size() != 3) fail();
      for (int k = 0; k < 3; ++k) {
        err = std::max(err, std::abs(R[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)] -
                                     expected.linear()(i, k)));
      }
    }
    if (err > 1e-9) fail();
  } catch (const json::exception&) {
    fail();
  }
}

// A "csv" path is read while the file is parsed, so that a missing or invalid path file
// is reported against path.csv_file (the path error names the CSV file and line).
void check_csv_path(const Reader& r, const PathConfig& c) {
  if (c.source != "csv") return;
  try {
    (void)problems::load_path_csv(c.csv_file);
  } catch (const std::exception& e) {
    r.fail_at("path.csv_file", e.what());
  }
}

// Cross-section checks that need the chain.
void check_with_chain(const std::string& source, Scenario& s) {
  auto fail = [&](const std::string& path, const std::string& what) {
    throw ScenarioError(source + ": " + path + ": " + what);
  };
  kinematics::Chain chain = [&]() {
    try {
      return make_chain(s);
    } catch (const ScenarioError& e) {
      throw ScenarioError(source + ": " + e.what());
    } catch (const std::exception& e) {
      throw ScenarioError(source + ": robot: " + e.what());
    }
  }();
  const int n = chain.num_joints();
  auto sized = [&](const char* path, Eigen::VectorXd& v, bool check_limits) {
    if (v.size() == 0) {
      v = (s.robot.urdf == "embedded:panda" && n == 7)
              ? panda_home()
              : Eigen::VectorXd(0.5 * (chain.position_lower() + chain.position_upper()));
    }
    if (v.size() != n) {
      fail(path,
           "expected " + std::to_string(n) + " joint values, got " + std::to_string(v.size()));
    }
    if (check_limits) {
      for (int j = 0; j < n; ++j) {
        if (v[j] < chain.position_lower()[j] || v[j] > chain.position_upper()[j]) {
          fail(std::string(path) + "[" + std::to_string(j) + "]",
               "outside the joint limits [" + Reader::repr(chain.position_lower()[j]) + ", " +
                   Reader::repr(chain.position_upper()[j]) + "], got " + Reader::repr(v[j]));
        }
      }
    }
  };
  sized("simulation.start.q", s.simulation.start.q, s.simulation.start.mode == "explicit");
  sized("simulation.start.seed", s.simulation.start.seed, false);
  sized("simulation.start.nominal", s.simulation.start.nominal, false);
  for (int j = 0; j < n; ++j) {
    const double range = chain.position_upper()[j] - chain.position_lower()[j];
    if (2.0 * s.simulation.start.limit_margin >= range) {
      fail("simulation.start.limit_margin",
           "leaves no room inside the limits of joint " + std::to_string(j));
    }
  }
  if (!s.robot.acceleration_limits.empty() &&
      static_cast<int>(s.robot.acceleration_limits.size()) != n) {
    fail("robot.acceleration_limits", "expected " + std::to_string(n) + " values, got " +
                                          std::to_string(s.robot.acceleration_limits.size()));
  }
}

}  // namespace

Scenario parse_scenario(std::string_view text, std::string_view source_view,
                        const std::filesystem::path& base_directory) {
  const std::string source(source_view);
  json root;
  try {
    root = json::parse(text.begin(), text.end());
  } catch (const json::exception& e) {
    throw ScenarioError(source + ": (top level): invalid JSON: " + json_error(e, text));
  }
  Scenario s = default_scenario();
  Reader r(source, root, "");
  r.string("name", s.name);
  r.string("description", s.description);
  read_robot(r.object("robot"), s.robot, base_directory);
  if (s.robot.urdf != "embedded:panda" && !r.object("robot").has("acceleration_limits")) {
    s.robot.acceleration_limits.clear();
  }
  read_surface(r.object("surface"), s.surface);
  read_path(r.object("path"), s.path, base_directory);
  bool check_transform = false;
  json transform;
  read_calibration(r.object("calibration"), s.calibration, s.surface, s.path.raster,
                   check_transform, transform);
  read_ocp(r.object("ocp"), s.ocp, s.costs);
  read_solver(r.object("solver"), s.solver);
  read_external(r.object("external_controller"), s.external_controller);
  read_controller(r.object("controller"), s.controller);
  read_sensor(r.object("sensor"), s.sensor);
  read_simulation(r.object("simulation"), s.simulation);
  if (const json* f = r.get("faults")) read_faults(r, *f, s.faults);
  r.finish();

  // Consistency between sections.
  if (check_transform) {
    check_transform_json(r, "calibration.transform", transform, s.calibration.transform());
  }
  {
    const json& tool =
        root.contains("robot") && root["robot"].is_object() && root["robot"].contains("tool")
            ? root["robot"]["tool"]
            : json();
    if (tool.is_object() && tool.contains("transform")) {
      check_transform_json(r, "robot.tool.transform", tool["transform"], s.robot.tool.transform());
    }
  }
  if (s.simulation.dt > s.ocp.dt * (1 + 1e-12)) {
    r.fail_at("simulation.dt", "must not exceed ocp.dt (" + Reader::repr(s.ocp.dt) + "), got " +
                                   Reader::repr(s.simulation.dt));
  }
  if (s.simulation.settling_time >= s.simulation.duration) {
    r.fail_at("simulation.settling_time",
              "must be < simulation.duration (" + Reader::repr(s.simulation.duration) + ")");
  }
  if (s.external_controller.kind == "layer_height" &&
      !(s.external_controller.h_d > s.sensor.min_range &&
        s.external_controller.h_d < s.sensor.max_range)) {
    r.fail_at("external_controller.h_d",
              "outside the sensor range (sensor.min_range, "
              "sensor.max_range)");
  }
  if (s.path.source == "fillet" && s.surface.shape != SurfaceShape::kFillet) {
    r.fail_at("path.source", "\"fillet\" needs surface.shape \"fillet\"");
  }
  if (s.path.source == "raster" && s.surface.shape == SurfaceShape::kFillet) {
    r.fail_at("path.source",
              "a raster on the fillet crosses the joint: use \"fillet\" (or \"csv\")");
  }
  if (s.path.source == "raster") {
    try {
      (void)raster_area(*make_nominal_surface(s), s.path.raster);
    } catch (const std::exception& e) {
      r.fail_at("path.raster", e.what());
    }
  }
  try {
    (void)make_true_surface(s);
  } catch (const std::exception& e) {
    r.fail_at("surface", e.what());
  }
  check_csv_path(r, s.path);
  check_with_chain(source, s);
  return s;
}

OcpProblemFile parse_ocp_problem(std::string_view text, std::string_view source_view,
                                 const std::filesystem::path& base_directory) {
  const std::string source(source_view);
  json root;
  try {
    root = json::parse(text.begin(), text.end());
  } catch (const json::exception& e) {
    throw ScenarioError(source + ": (top level): invalid JSON: " + json_error(e, text));
  }
  OcpProblemFile f;
  f.scenario = default_scenario();
  Scenario& s = f.scenario;
  Reader r(source, root, "");
  read_robot(r.object("robot"), s.robot, base_directory);
  if (s.robot.urdf != "embedded:panda" && !r.object("robot").has("acceleration_limits")) {
    s.robot.acceleration_limits.clear();
  }
  read_surface(r.object("surface"), s.surface);
  read_path(r.object("path"), s.path, base_directory);
  read_ocp(r.object("ocp"), s.ocp, s.costs);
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
// The whole file, read in blocks up to a limit: /dev/zero or a wrong multi-GB file is
// refused, not read without end (scenarios are a few kB).
std::string read_json_file(const std::filesystem::path& file) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) {
    throw ScenarioError(file.string() + ": (top level): is a folder");
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ScenarioError(file.string() + ": (top level): cannot open the file");
  constexpr std::size_t kMaxBytes = std::size_t{64} << 20;
  std::string text;
  std::vector<char> block(std::size_t{1} << 16);
  while (in.read(block.data(), static_cast<std::streamsize>(block.size())) || in.gcount() > 0) {
    text.append(block.data(), static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxBytes) {
      throw ScenarioError(file.string() + ": (top level): larger than 64 MiB: not read");
    }
  }
  if (in.bad()) throw ScenarioError(file.string() + ": (top level): cannot read the file");
  return text;
}
}  // namespace

OcpProblemFile load_ocp_problem(const std::filesystem::path& file) {
  return parse_ocp_problem(read_json_file(file), file.string(), file.parent_path());
}

Scenario load_scenario(const std::filesystem::path& file) {
  return parse_scenario(read_json_file(file), file.string(), file.parent_path());
}

// ============================================================================ writing
std::string to_json(const Scenario& s) {
  ojson j;
  j["name"] = s.name;
  j["description"] = s.description;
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
    r["source"] = s.path.source;
    r["csv_file"] = s.path.csv_file;
    r["segment_switching"] = s.path.segment_switching;
    r["raster"] = ojson{{"area_width", o.area_width},
                        {"area_length", o.area_length},
                        {"line_spacing", o.line_spacing},
                        {"point_spacing", o.point_spacing},
                        {"height", o.height},
                        {"center_u", o.center_u},
                        {"center_v", o.center_v},
                        {"start_corner", to_string(o.start_corner)},
                        {"lines_along", to_string(o.lines_along)}};
    if (s.path.source == "fillet") {
      const FilletPathOptions& f = s.path.fillet;
      r["fillet"] = ojson{{"length", f.length},
                          {"start", f.start},
                          {"point_spacing", f.point_spacing},
                          {"height", f.height}};
    }
    j["path"] = r;
  }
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
                         {"joint_velocity", o.weights.joint_velocity}};
    r["formulation"] = problems::to_string(o.formulation);
    r["acceleration_bounds"] = o.acceleration_bounds;
    r["outer_tolerance"] = o.outer_tolerance;
    r["max_outer_iterations"] = o.max_outer_iterations;
    r["axis_interpolation"] =
        o.axis_interpolation == problems::AxisInterpolation::kClamped ? "clamped" : "extrapolated";
    r["limit_margin"] = o.limit_margin;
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
    r["hessian"] = c.hessian;
    r["print_level"] = c.print_level;
    ojson b = ojson::object();
    for (const auto& [k, v] : c.backend) {
      const std::string& key = k;  // a structured binding cannot be captured before clang 16
      std::visit([&](const auto& x) { b[key] = x; }, v);
    }
    r["backend"] = b;
    j["solver"] = r;
  }
  j["external_controller"] = ojson{{"kind", s.external_controller.kind},
                                   {"k_h", s.external_controller.k_h},
                                   {"h_d", s.external_controller.h_d},
                                   {"max_reading_age", s.external_controller.max_reading_age},
                                   {"outlier_gate", s.external_controller.outlier_gate}};
  if (s.external_controller.kind == "contact_force") {
    const ExternalControllerConfig& c = s.external_controller;
    j["external_controller"]["stiffness"] = c.stiffness;
    j["external_controller"]["desired_force"] = c.desired_force;
    j["external_controller"]["gain"] = c.gain;
    j["external_controller"]["noise"] = c.noise;
    j["external_controller"]["max_speed"] = c.max_speed;
  }
  {
    const ControllerConfig& c = s.controller;
    j["controller"] = ojson{{"kind", c.kind},
                            {"projection", c.projection},
                            {"external_damping", c.external_damping},
                            {"brake_fraction", c.brake_fraction},
                            {"stop_time", c.stop_time},
                            {"position_gain", c.position_gain},
                            {"orientation_gain", c.orientation_gain},
                            {"tracking_damping", c.tracking_damping},
                            {"solve_deadline", c.solve_deadline}};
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
    r["start"] = ojson{{"mode", c.start.mode},
                       {"q", vec_json(c.start.q)},
                       {"offset", vec3_json(c.start.offset)},
                       {"seed", vec_json(c.start.seed)},
                       {"nominal", vec_json(c.start.nominal)},
                       {"limit_margin", c.start.limit_margin}};
    j["simulation"] = r;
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
  std::string out;
  dump_pretty(j, out, 0);
  return out + "\n";
}

void write_scenario(const Scenario& scenario, const std::filesystem::path& file) {
  std::ofstream out(file, std::ios::binary);
  if (!out) throw ScenarioError(file.string() + ": cannot open the file for writing");
  out << to_json(scenario);
  if (!out) throw ScenarioError(file.string() + ": write failed");
}

// ================================================================ building the world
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
  }
  throw ScenarioError("surface.shape: unknown shape");
}

std::shared_ptr<const Surface> make_true_surface(const Scenario& s) {
  return std::make_shared<TransformedSurface>(make_nominal_surface(s), s.calibration.transform());
}

namespace {

problems::Path make_path_points(const Scenario& s) {
  if (s.path.source == "csv") return problems::load_path_csv(s.path.csv_file);
  if (s.path.source == "fillet") {
    const auto surface = make_nominal_surface(s);
    const auto* fillet = dynamic_cast<const Fillet*>(surface.get());
    if (fillet == nullptr) throw ScenarioError("path.source: \"fillet\" needs a fillet surface");
    return generate_fillet_path(*fillet, s.path.fillet);
  }
  return generate_raster_path(*make_nominal_surface(s), s.path.raster);
}

}  // namespace

problems::Path make_path(const Scenario& s) {
  problems::Path path = make_path_points(s);
  try {
    path.set_segment_switching(problems::segment_switching_from_string(s.path.segment_switching));
  } catch (const std::invalid_argument& e) {
    throw ScenarioError(std::string("path.segment_switching: ") + e.what());
  }
  return path;
}

std::vector<problems::WeightedResidual> make_cost_terms(const Scenario& s) {
  if (s.costs.empty()) return problems::paper_cost_terms(s.ocp.weights);
  problems::register_variant_terms();
  const auto& registry = problems::CostTermRegistry::global();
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

ProcessTargets process_targets(const Scenario& s) {
  ProcessTargets t;
  auto param = [](const CostTermConfig& c, const char* key, double fallback) {
    const auto it = c.params.find(key);
    return it == c.params.end() ? fallback : it->second;
  };
  for (const CostTermConfig& c : s.costs) {
    if (c.term == "torch_angles") {
      t.torch = true;
      t.work_angle_deg = param(c, "work_angle_deg", 0.0);
      t.travel_angle_deg = param(c, "travel_angle_deg", 0.0);
    } else if (c.term == "weave_lateral") {
      t.weave = true;
      t.weave_amplitude_mm = param(c, "amplitude_mm", 0.0);
      t.weave_wavelength_mm = param(c, "wavelength_mm", 10.0);
    } else if (c.term == "axis_cone") {
      t.cone = true;
      t.cone_half_angle_deg = param(c, "half_angle_deg", 5.0);
    }
  }
  if (s.external_controller.kind == "contact_force") {
    t.force = true;
    t.desired_force = s.external_controller.desired_force;
  }
  return t;
}

RobotOptions make_robot_options(const Scenario& s) {
  RobotOptions o;
  o.dt = s.simulation.dt;
  o.time_constant = s.robot.time_constant;
  o.saturate = s.robot.saturate_velocity;
  return o;
}

IkResult solve_start(const Scenario& s, const kinematics::Chain& chain,
                     const problems::Path& path) {
  const StartConfig& st = s.simulation.start;
  if (st.mode == "explicit") {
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
  return solve_ik(chain, path.point(0) + st.offset, path.axis(0), st.seed, o);
}

World build_world(const Scenario& s) {
  kinematics::Chain chain = make_chain(s);
  auto nominal = make_nominal_surface(s);
  auto truth = make_true_surface(s);
  problems::Path path = make_path(s);
  IkResult ik = solve_start(s, chain, path);
  if (!ik.success) {
    throw ScenarioError(s.name + ": simulation.start: " + ik.message);
  }
  Eigen::VectorXd q0 = ik.q;
  return World{std::move(chain), std::move(nominal), std::move(truth),
               std::move(path),  std::move(q0),      std::move(ik)};
}

}  // namespace ppfc::sim
