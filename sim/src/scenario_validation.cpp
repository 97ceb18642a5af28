#include "scenario_validation.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <vector>

#include "ppfc/nlp/solver.hpp"
#include "ppfc/problems/path.hpp"
#include "ppfc/sim/raster.hpp"
#include "ppfc/sim/world.hpp"

namespace ppfc::sim::detail {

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

void check_csv_path(const Reader& r, const PathConfig& c) {
  if (c.source != PathSource::kCsv) return;
  try {
    (void)problems::load_path_csv(c.csv_file);
  } catch (const std::exception& e) {
    r.fail_at("path.csv_file", e.what());
  }
}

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
  sized("simulation.start.q", s.simulation.start.q,
        s.simulation.start.mode == StartMode::kExplicit);
  sized("simulation.start.seed", s.simulation.start.seed, false);
  sized("simulation.start.nominal", s.simulation.start.nominal, false);
  // The margin is the start IK's; an explicit start does not run it.
  for (int j = 0; j < n && s.simulation.start.mode == StartMode::kAuto; ++j) {
    const double range = chain.position_upper()[j] - chain.position_lower()[j];
    if (2.0 * s.simulation.start.limit_margin >= range) {
      fail("simulation.start.limit_margin",
           "leaves no room inside the limits of joint " + std::to_string(j));
    }
  }
  for (auto [key, v] : {std::pair{"robot.jerk_limits", &s.robot.jerk_limits},
                        {"robot.position_lower", &s.robot.position_lower},
                        {"robot.position_upper", &s.robot.position_upper},
                        {"plant.torque_limits", &s.plant.torque_limits}}) {
    if (!v->empty() && static_cast<int>(v->size()) != n) {
      fail(key, "expected " + std::to_string(n) + " values, got " + std::to_string(v->size()));
    }
  }
  // A physics plant needs every moving link's mass and inertia (MuJoCo refuses less).
  if (s.plant.kind == PlantKind::kMujoco) {
    for (const kinematics::Joint& j : chain.joints()) {
      if (!j.has_inertial) {
        fail("plant.kind", "\"mujoco\" needs the mass and inertia of every moving link: link '" +
                               j.link + "' (moved by joint '" + j.name + "') has no <inertial>");
      }
    }
  }
  if (!s.robot.acceleration_limits.empty() &&
      static_cast<int>(s.robot.acceleration_limits.size()) != n) {
    fail("robot.acceleration_limits", "expected " + std::to_string(n) + " values, got " +
                                          std::to_string(s.robot.acceleration_limits.size()));
  }
}

void check_scenario(const Reader& r, const json& root, const std::string& source, Scenario& s,
                    const json* calibration_transform) {
  // Consistency between sections.
  if (calibration_transform != nullptr) {
    check_transform_json(r, "calibration.transform", *calibration_transform,
                         s.calibration.transform());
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
  if (s.ocp.dt / s.simulation.dt > kMaxSubsteps) {
    r.fail_at("simulation.dt",
              "gives ocp.dt / simulation.dt = " + Reader::repr(s.ocp.dt / s.simulation.dt) +
                  " robot steps per control period, more than the limit of " +
                  Reader::repr(kMaxSubsteps));
  }
  if (s.simulation.duration / s.ocp.dt > kMaxPeriods) {
    r.fail_at(
        "simulation.duration",
        "gives simulation.duration / ocp.dt = " + Reader::repr(s.simulation.duration / s.ocp.dt) +
            " control periods, more than the limit of " + Reader::repr(kMaxPeriods));
  }
  if (s.simulation.settling_time >= s.simulation.duration) {
    r.fail_at("simulation.settling_time",
              "must be < simulation.duration (" + Reader::repr(s.simulation.duration) + ")");
  }
  if (s.external_controller.kind == ExternalControllerKind::kLayerHeight &&
      !(s.external_controller.h_d > s.sensor.min_range &&
        s.external_controller.h_d < s.sensor.max_range)) {
    r.fail_at("external_controller.h_d",
              "outside the sensor range (sensor.min_range, "
              "sensor.max_range)");
  }
  if (s.controller.kind == ControllerKind::kPpfc &&
      s.controller.mode == control::SolveMode::kRealTime) {
    if (!nlp::make_solver(s.solver.name)->offers_real_time_iterations()) {
      r.fail_at("controller.mode",
                "\"rti\" needs a solver with real-time iterations (gpsqp); "
                "solver.name is \"" +
                    s.solver.name + "\"");
    }
    if (s.solver.hessian == nlp::HessianChoice::kQuasiNewton) {
      r.fail_at("controller.mode",
                "\"rti\" needs an exact or Gauss-Newton Hessian, not solver.hessian "
                "\"quasi_newton\"");
    }
  }
  if (s.path.source == PathSource::kFillet && s.surface.shape != SurfaceShape::kFillet) {
    r.fail_at("path.source", "\"fillet\" needs surface.shape \"fillet\"");
  }
  if (s.path.source == PathSource::kRaster && s.surface.shape == SurfaceShape::kFillet) {
    r.fail_at("path.source",
              "a raster on the fillet crosses the joint: use \"fillet\" (or \"csv\")");
  }
  // A scan's raster is checked when it is planned (every point must find the surface).
  if (s.path.source == PathSource::kRaster && s.surface.shape != SurfaceShape::kScan) {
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
}

}  // namespace ppfc::sim::detail
