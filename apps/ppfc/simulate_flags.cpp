// `ppfc simulate --urdf F --base L --tip L --tool x,y,z[,r,p,y] --path CSV --surface S`
// (simulate_flags.hpp).
#include "simulate_flags.hpp"

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <numbers>
#include <sstream>
#include <utility>
#include <vector>

#include "command.hpp"
#include "ppfc/problems/path.hpp"

namespace ppfc::app {
namespace {

using nlohmann::json;

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::stringstream in(text);
  for (std::string part; std::getline(in, part, separator);) parts.push_back(part);
  if (!text.empty() && text.back() == separator) parts.emplace_back();
  return parts;
}

// "a,b,c" -> numbers; `what` names the flag and the expected fields in the error.
std::vector<double> numbers(const std::string& text, const std::string& what) {
  std::vector<double> values;
  for (const std::string& field : split(text, ',')) {
    char* end = nullptr;
    const double x = std::strtod(field.c_str(), &end);
    if (field.empty() || end != field.c_str() + field.size() || !std::isfinite(x)) {
      throw UsageError(what + ": '" + field + "' in '" + text + "' is not a finite number");
    }
    values.push_back(x);
  }
  return values;
}

json vec3(const std::string& text, const std::string& what) {
  const std::vector<double> v = numbers(text, what);
  if (v.size() != 3) {
    throw UsageError(what + ": expected 3 numbers x,y,z, got " + std::to_string(v.size()) +
                     " in '" + text + "'");
  }
  return json::array({v[0], v[1], v[2]});
}

// A unit vector perpendicular to `n`: the coordinate axis least aligned with it,
// projected (a scenario refuses a reference direction parallel to the axis).
json perpendicular(const json& n) {
  const Eigen::Vector3d v = Eigen::Vector3d(n[0], n[1], n[2]).normalized();
  Eigen::Index i = 0;
  v.cwiseAbs().minCoeff(&i);
  const Eigen::Vector3d u = (Eigen::Vector3d::Unit(i) - v[i] * v).normalized();
  return json::array({u.x(), u.y(), u.z()});
}

// --surface plane:ox,oy,oz:nx,ny,nz | cylinder:px,py,pz:ax,ay,az:radius |
// ellipsoid:cx,cy,cz:a,b,c | a shape name alone (its parameters from the scenario) |
// a scan file (.stl, .ply, .obj, .xyz).
json surface_patch(const std::string& spec, json& calibration) {
  // A scan file (docs/mesh.md): the scenario's surface.scan frame and scale are kept.
  std::string ext = std::filesystem::path(spec).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (ext == ".stl" || ext == ".ply" || ext == ".obj" || ext == ".xyz") {
    return {{"shape", "scan"},
            {"scan", {{"file", std::filesystem::absolute(spec).lexically_normal().string()}}}};
  }
  const std::vector<std::string> parts = split(spec, ':');
  const std::string& shape = parts.front();
  const auto expect = [&](std::size_t n, const char* form) {
    if (parts.size() != n && parts.size() != 1) {
      throw UsageError("--surface " + spec + ": expected " + form);
    }
  };
  json s = {{"shape", shape}};
  if (shape == "plane") {
    expect(3, "plane:ox,oy,oz:nx,ny,nz");
    if (parts.size() == 1) return s;
    const json n = vec3(parts[2], "--surface plane normal");
    s["plane"] = {{"origin", vec3(parts[1], "--surface plane origin")},
                  {"normal", n},
                  {"u_direction", perpendicular(n)}};
    calibration["pivot"] = s["plane"]["origin"];
  } else if (shape == "cylinder") {
    expect(4, "cylinder:px,py,pz:ax,ay,az:radius");
    if (parts.size() == 1) return s;
    const json a = vec3(parts[2], "--surface cylinder axis direction");
    const std::vector<double> r = numbers(parts[3], "--surface cylinder radius");
    if (r.size() != 1) throw UsageError("--surface " + spec + ": expected one radius");
    s["cylinder"] = {{"axis_point", vec3(parts[1], "--surface cylinder axis point")},
                     {"axis_direction", a},
                     {"radius", r[0]},
                     {"reference_direction", perpendicular(a)}};
    calibration["pivot"] = s["cylinder"]["axis_point"];
  } else if (shape == "ellipsoid") {
    expect(3, "ellipsoid:cx,cy,cz:a,b,c");
    if (parts.size() == 1) return s;
    s["ellipsoid"] = {{"center", vec3(parts[1], "--surface ellipsoid center")},
                      {"semi_axes", vec3(parts[2], "--surface ellipsoid semi-axes")}};
    calibration["pivot"] = s["ellipsoid"]["center"];
  } else if (shape != "fillet") {
    throw UsageError("--surface " + spec + ": unknown shape '" + shape +
                     "' (plane, cylinder, ellipsoid or fillet)");
  }
  return s;
}

// The plane a --path CSV was drawn on, if nothing says: through the points moved back by
// the layer height h along their tool axes (the raster's p = s + h n, n_d = -n), normal
// against the mean axis.
json fitted_plane(const std::filesystem::path& csv, double h, json& calibration) {
  const problems::Path path = problems::load_path_csv(csv);
  Eigen::Vector3d centre = Eigen::Vector3d::Zero(), axis = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < path.num_points(); ++i) {
    centre += path.point(i) + h * path.axis(i);
    axis += path.axis(i);
  }
  centre /= static_cast<double>(path.num_points());
  if (axis.norm() < 1e-9) {
    throw UsageError("--path " + csv.string() +
                     ": its tool axes cancel out; give the surface with --surface");
  }
  const Eigen::Vector3d n = -axis.normalized() + Eigen::Vector3d::Zero();  // no -0 printed
  double spread = 0.0;  // the largest angle between a tool axis and the mean one [deg]
  for (std::size_t i = 0; i < path.num_points(); ++i) {
    spread = std::max(spread, std::acos(std::clamp(-path.axis(i).dot(n), -1.0, 1.0)));
  }
  std::cerr << "ppfc simulate: no --surface: printing on the plane through (" << centre.x() << ", "
            << centre.y() << ", " << centre.z() << ") m with normal (" << n.x() << ", " << n.y()
            << ", " << n.z() << ")";
  if (spread * 180.0 / std::numbers::pi > 1.0) {
    std::cerr << "; warning: the path's tool axes differ from it by up to "
              << spread * 180.0 / std::numbers::pi
              << " deg: give the curved surface with --surface";
  }
  std::cerr << "\n";
  const json normal = json::array({n.x(), n.y(), n.z()});
  calibration["pivot"] = json::array({centre.x(), centre.y(), centre.z()});
  return {{"shape", "plane"},
          {"plane",
           {{"origin", calibration["pivot"]},
            {"normal", normal},
            {"u_direction", perpendicular(normal)}}}};
}

std::string absolute(const std::string& file) {
  return std::filesystem::absolute(file).lexically_normal().string();
}

json robot_path_patch(const RobotPathFlags& f, json& calibration) {
  json patch = json::object();
  if (!f.urdf.empty() || !f.path.empty()) patch["name"] = "command_line";
  if (!f.urdf.empty()) patch["robot"]["urdf"] = absolute(f.urdf);
  if (!f.base.empty()) patch["robot"]["base_link"] = f.base;
  if (!f.tip.empty()) patch["robot"]["tip_link"] = f.tip;
  if (!f.tool.empty()) {
    const std::vector<double> t = numbers(f.tool, "--tool");
    if (t.size() != 3 && t.size() != 6) {
      throw UsageError("--tool " + f.tool +
                       ": expected x,y,z [m] or x,y,z,roll,pitch,yaw [m, rad] (6 numbers), got " +
                       std::to_string(t.size()));
    }
    static constexpr std::array<const char*, 6> kKeys = {"x", "y", "z", "roll", "pitch", "yaw"};
    for (std::size_t i = 0; i < 6; ++i)
      patch["robot"]["tool"][kKeys[i]] = i < t.size() ? t[i] : 0.0;
  }
  if (!f.path.empty()) {
    patch["path"] = {{"source", "csv"}, {"csv_file", absolute(f.path)}};
  }
  if (!f.surface.empty()) patch["surface"] = surface_patch(f.surface, calibration);
  return patch;
}

// Appends which flag set a key a scenario error names.
std::string with_flag_hint(const std::string& message, const RobotPathFlags& f) {
  const std::array<std::pair<const char*, const std::string*>, 6> keys = {{
      {"robot.urdf", &f.urdf},
      {"robot.base_link", &f.base},
      {"robot.tip_link", &f.tip},
      {"robot.tool", &f.tool},
      {"path.csv_file", &f.path},
      {"surface", &f.surface},
  }};
  static constexpr std::array<const char*, 6> kFlags = {"--urdf", "--base", "--tip",
                                                        "--tool", "--path", "--surface"};
  std::string hint;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    if (!keys[i].second->empty() && message.find(keys[i].first) != std::string::npos) {
      hint += std::string(hint.empty() ? " (set by " : ", ") + kFlags[i];
    }
  }
  if (hint.empty() && (!f.base.empty() || !f.tip.empty() || !f.urdf.empty()) &&
      message.find("unknown link") != std::string::npos) {
    hint = " (name the chain's links with --base and --tip";
  }
  return message + (hint.empty() ? "" : hint + ")");
}

}  // namespace

void add_robot_flags(CLI::App& sub, RobotPathFlags& f) {
  sub.add_option("--urdf", f.urdf, "Robot description (URDF file) instead of the scenario's")
      ->check(CLI::ExistingFile);
  sub.add_option("--base", f.base, "Base link of the chain (the world frame)");
  sub.add_option("--tip", f.tip, "Tip link of the chain (the flange)");
  sub.add_option("--tool", f.tool, "Tool (TCP) in the tip frame: x,y,z[,roll,pitch,yaw] [m, rad]");
}

void add_robot_path_flags(CLI::App& sub, RobotPathFlags& f) {
  add_robot_flags(sub, f);
  sub.add_option("--path", f.path, "Path CSV (x,y,z,nx,ny,nz per row, docs/path.md)")
      ->check(CLI::ExistingFile);
  sub.add_option("--surface", f.surface,
                 "plane:ox,oy,oz:nx,ny,nz | cylinder:px,py,pz:ax,ay,az:radius | "
                 "ellipsoid:cx,cy,cz:a,b,c | a scan file .stl/.ply/.obj/.xyz (surface.shape scan, "
                 "the scenario's surface.scan frame) (default with --path: the plane of the path)");
}

sim::Scenario load_scenario_with_flags(const std::string& scenario_file, const RobotPathFlags& f,
                                       const problems::CostTermRegistry& registry) {
  const std::filesystem::path file(scenario_file);
  if (!f.any()) {
    return scenario_file.empty() ? sim::default_scenario() : sim::load_scenario(file, registry);
  }
  json calibration = json::object();
  json patch = robot_path_patch(f, calibration);
  const auto load = [&](json p) {
    if (!calibration.empty()) p["calibration"].merge_patch(calibration);
    try {
      return sim::load_scenario_with_overrides(file, p.dump(), registry);
    } catch (const sim::ScenarioError& e) {
      throw sim::ScenarioError(with_flag_hint(e.what(), f));
    }
  };
  sim::Scenario s = load(patch);
  if (!f.path.empty() && f.surface.empty() && scenario_file.empty()) {
    patch["surface"] = fitted_plane(absolute(f.path), s.external_controller.h_d, calibration);
    s = load(patch);
  }
  return s;
}

void warn_missing_limits(const sim::Scenario& scenario, const kinematics::Chain& chain,
                         const std::string& command) {
  std::string joints;
  for (Eigen::Index j = 0; j < chain.num_joints(); ++j) {
    if (std::isinf(chain.acceleration_limits()[j])) {
      joints += (joints.empty() ? "" : ", ") + chain.joints()[static_cast<std::size_t>(j)].name;
    }
  }
  if (joints.empty()) return;
  std::cerr << command << ": warning: no acceleration limit for joint(s) " << joints << " of "
            << scenario.robot.urdf
            << ": the OCP bounds no acceleration and the plant counts no acceleration "
               "violation there (give robot.acceleration_limits in the scenario, or "
               "<limit ppfc:acceleration=\"...\"/> / drake:acceleration in the URDF; "
               "docs/scenario.md)\n";
}

}  // namespace ppfc::app
