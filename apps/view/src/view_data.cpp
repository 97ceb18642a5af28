#include "view_data.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <string>

#include "ppfc/kinematics/evaluate.hpp"
#include "ppfc/plot/run_plots.hpp"
#include "ppfc/sim/world.hpp"

namespace ppfc::view {

namespace {

using nlohmann::json;

// Rounded to `digits` decimals (short JSON); NaN becomes null.
json rounded(double x, double digits) {
  if (!std::isfinite(x)) return nullptr;
  const double scale = std::pow(10.0, digits);
  return std::round(x * scale) / scale;
}

// Appends p (m) as mm relative to origin, to the micrometre.
void append_point(json& flat, const Eigen::Vector3d& p, const Eigen::Vector3d& origin) {
  for (int i = 0; i < 3; ++i) flat.push_back(rounded(1e3 * (p[i] - origin[i]), 3));
}

// A grid of points of `surface` around the path: rays along -n (n the path's mean
// outward surface normal) from a rectangle spanning the path's extent plus a margin,
// first hit. Any shape works alike (analytic or scanned mesh); a ray that misses gives
// null, and the page leaves those cells open.
json sample_surface(const sim::Surface& surface, const std::vector<Eigen::Vector3d>& path,
                    const Eigen::Vector3d& origin, int samples) {
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  for (const auto& p : path) n += surface.normal_at(p);
  n = n.norm() > 0.0 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d e1 = n.unitOrthogonal();
  const Eigen::Vector3d e2 = n.cross(e1);
  double a0 = 1e300, a1 = -1e300, b0 = 1e300, b1 = -1e300, depth = 0.0;
  for (const auto& p : path) {
    const Eigen::Vector3d d = p - origin;
    a0 = std::min(a0, d.dot(e1));
    a1 = std::max(a1, d.dot(e1));
    b0 = std::min(b0, d.dot(e2));
    b1 = std::max(b1, d.dot(e2));
    depth = std::max(depth, std::abs(d.dot(n)));
  }
  const double margin = std::max(0.01, 0.2 * std::max(a1 - a0, b1 - b0));
  a0 -= margin, a1 += margin, b0 -= margin, b1 += margin;
  const double lift = depth + a1 - a0 + b1 - b0;  // starts the rays outside the surface
  json points = json::array();
  for (int j = 0; j < samples; ++j) {
    for (int i = 0; i < samples; ++i) {
      const double a = a0 + (a1 - a0) * i / (samples - 1);
      const double b = b0 + (b1 - b0) * j / (samples - 1);
      const Eigen::Vector3d start = origin + a * e1 + b * e2 + lift * n;
      double t = 0.0;
      Eigen::Vector3d hit, normal;
      if (surface.intersect_ray(start, -n, t, hit, normal)) {
        append_point(points, hit, origin);
      } else {
        for (int k = 0; k < 3; ++k) points.push_back(nullptr);
      }
    }
  }
  return json{{"samples", samples}, {"points", std::move(points)}};
}

// log.csv's column of joint j (1-based).
std::string joint_column(int j) {
  std::string name = "q";
  name += std::to_string(j);
  return name;
}

}  // namespace

std::vector<std::string> view_columns(int num_joints) {
  std::vector<std::string> names{
      "time",           "px",          "py", "pz", "nx", "ny", "nz", "lateral_error",
      "axis_error_deg", "height_error"};
  for (int j = 1; j <= num_joints; ++j) names.push_back(joint_column(j));
  return names;
}

json view_data(const sim::Scenario& scenario, const sim::World& world, const RunLog& log,
               const json& summary, const ViewOptions& options) {
  const kinematics::Chain& chain = world.chain;
  const problems::Path& path = world.path;
  const sim::Surface& nominal = *world.nominal_surface;
  const sim::Surface& true_surface = *world.true_surface;

  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  for (const auto& p : path.points()) origin += p;
  origin /= static_cast<double>(path.num_points());

  json path_points = json::array();
  for (const auto& p : path.points()) append_point(path_points, p, origin);

  const std::size_t stride = (log.rows + options.max_frames - 1) / options.max_frames;
  json t = json::array(), p = json::array(), n = json::array(), lateral = json::array(),
       axis = json::array(), height = json::array(), robot = json::array();
  const int nj = chain.num_joints();
  kinematics::ChainData data(chain);
  Eigen::VectorXd q(nj);
  const auto& time = log.at("time");
  std::vector<const std::vector<double>*> q_columns;
  for (int j = 1; j <= nj; ++j) q_columns.push_back(&log.at(joint_column(j)));
  for (std::size_t r = 0; r < log.rows; r += stride) {
    t.push_back(rounded(time[r], 4));
    append_point(p, {log.at("px")[r], log.at("py")[r], log.at("pz")[r]}, origin);
    for (const char* c : {"nx", "ny", "nz"}) n.push_back(rounded(log.at(c)[r], 4));
    lateral.push_back(rounded(1e3 * log.at("lateral_error")[r], 5));
    axis.push_back(rounded(log.at("axis_error_deg")[r], 4));
    height.push_back(rounded(1e3 * log.at("height_error")[r], 5));
    // The robot as the polyline base - joint origins - tool point, from the logged q.
    for (int j = 0; j < nj; ++j) q[j] = (*q_columns[static_cast<std::size_t>(j)])[r];
    kinematics::compute_pose(chain, data, q);
    append_point(robot, Eigen::Vector3d::Zero(), origin);
    for (int j = 0; j < nj; ++j) append_point(robot, data.joint_origins.col(j), origin);
    append_point(robot, data.position, origin);
  }
  json meta{{"scenario", scenario.name},
            {"robot", plot::robot_label(scenario.robot)},
            {"controller", summary.value("controller", "")},
            {"solver", summary.value("solver", "")},
            {"three", PPFC_THREE_VERSION},
            {"periods", log.rows},
            {"stride", stride},
            {"dt", scenario.ocp.dt},
            {"settling_time", summary.value("settling_time_s", 0.0)}};
  return json{
      {"meta", std::move(meta)},
      {"summary", summary},
      {"origin_mm", {1e3 * origin.x(), 1e3 * origin.y(), 1e3 * origin.z()}},
      {"path", std::move(path_points)},
      {"frames",
       {{"t", std::move(t)},
        {"p", std::move(p)},
        {"n", std::move(n)},
        {"lateral", std::move(lateral)},
        {"axis", std::move(axis)},
        {"height", std::move(height)}}},
      {"robot", {{"points_per_frame", nj + 2}, {"points", std::move(robot)}}},
      {"surfaces",
       {{"nominal", sample_surface(nominal, path.points(), origin, options.surface_samples)},
        {"true", sample_surface(true_surface, path.points(), origin, options.surface_samples)}}}};
}

}  // namespace ppfc::view
