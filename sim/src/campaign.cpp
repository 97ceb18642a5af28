#include "ppfc/sim/campaign.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <random>
#include <sstream>

#include "ppfc/sim/world.hpp"

namespace ppfc::sim {

namespace {

// SplitMix64 of (seed, index): independent streams per run.
std::uint64_t run_seed(std::uint64_t seed, int index) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (static_cast<std::uint64_t>(index) + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// Pins joint j to [q0_j - below, q0_j + above] around the start configuration q0 that
// the scenario's IK finds, and starts there explicitly (the IK then no longer runs, so
// the tighter band cannot change the start). A scenario whose world cannot be built is
// left as it is: the run reports it as a setup failure.
void bind_joint(Scenario& s, int j, double below, double above, CampaignRun& drawn) {
  try {
    const World w = build_world(s);
    const auto n = w.chain.num_joints();
    Eigen::VectorXd lo = w.chain.position_lower(), up = w.chain.position_upper();
    lo[j] = std::max(lo[j], w.q0[j] - below);
    up[j] = std::min(up[j], w.q0[j] + above);
    s.robot.position_lower.assign(lo.data(), lo.data() + n);
    s.robot.position_upper.assign(up.data(), up.data() + n);
    s.simulation.start.mode = StartMode::kExplicit;
    s.simulation.start.q = w.q0;
    char text[64];
    std::snprintf(text, sizeof text, "q%d -%.3f/+%.3f rad", j + 1, below, above);
    drawn.limit_binding = text;
  } catch (const std::exception&) {
  }
}

}  // namespace

Scenario random_scenario(const CampaignOptions& o, int index, CampaignRun& drawn) {
  drawn = CampaignRun{};
  drawn.index = index;
  drawn.seed = run_seed(o.seed, index);
  std::mt19937_64 rng(drawn.seed);
  auto uniform = [&](double a, double b) {
    return std::uniform_real_distribution<double>(a, b)(rng);
  };
  auto pick = [&](int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng); };

  Scenario s = default_scenario();
  if (o.robot_from) {
    s.robot = o.robot_from->robot;
    s.simulation.start = o.robot_from->simulation.start;
  }
  if (o.settings_from) {
    s.ocp = o.settings_from->ocp;
    s.costs = o.settings_from->costs;
    s.controller = o.settings_from->controller;
    s.solver = o.settings_from->solver;
    s.external_controller = o.settings_from->external_controller;
  }
  s.name = "campaign-" + std::to_string(index);
  if (!o.settings_from || o.solver_from_options) s.solver.name = o.solver;
  if (o.segment_switching) s.path.segment_switching = *o.segment_switching;
  // Surface: shape and size around the letter's forearm.
  switch (pick(3)) {
    case 0:
      s.surface.shape = SurfaceShape::kCylinder;
      s.surface.cylinder.radius = uniform(0.03, 0.08);
      s.surface.cylinder.axis_point.z() = 0.40 - s.surface.cylinder.radius;
      s.surface.cylinder.axis_direction =
          Eigen::Vector3d(uniform(-0.3, 0.3), 1.0, uniform(-0.15, 0.15)).normalized();
      break;
    case 1:
      s.surface.shape = SurfaceShape::kEllipsoid;
      s.surface.ellipsoid.semi_axes =
          Eigen::Vector3d(uniform(0.04, 0.07), uniform(0.05, 0.09), uniform(0.03, 0.09));
      s.surface.ellipsoid.center.z() = 0.40 - s.surface.ellipsoid.semi_axes.z();
      s.surface.ellipsoid.rpy.z() = uniform(-0.5, 0.5);
      break;
    default:
      s.surface.shape = SurfaceShape::kPlane;
      s.surface.plane.normal =
          Eigen::Vector3d(uniform(-0.25, 0.25), uniform(-0.25, 0.25), 1.0).normalized();
      break;
  }
  drawn.surface = to_string(s.surface.shape);
  // Raster: size, spacing, start corner, line direction, speed.
  RasterOptions& r = s.path.raster;
  r.area_width = uniform(0.008, 0.024);
  r.area_length = uniform(0.004, 0.016);
  r.line_spacing = uniform(0.002, 0.004);
  r.start_corner = static_cast<StartCorner>(pick(4));
  r.lines_along = pick(2) == 0 ? LineDirection::kU : LineDirection::kV;
  s.ocp.v_d = uniform(0.003, 0.008);
  // Calibration error up to the bounds, in random directions.
  s.calibration.translation_mm = uniform(0.0, o.max_translation_mm);
  s.calibration.rotation_deg = uniform(0.0, o.max_rotation_deg);
  // Drawn here (random_directions is resolved by the scenario reader only).
  const CalibrationDirections d = random_calibration_directions(rng());
  s.calibration.random_directions = false;
  s.calibration.translation_direction = d.translation_direction;
  s.calibration.rotation_axis = d.rotation_axis;
  s.calibration.pivot = s.surface.shape == SurfaceShape::kPlane ? s.surface.plane.origin
                                                                : Eigen::Vector3d(0.45, 0.0, 0.40);
  drawn.translation_mm = s.calibration.translation_mm;
  drawn.rotation_deg = s.calibration.rotation_deg;
  // Start configuration: IK from a perturbed seed onto a point a few millimetres off.
  s.simulation.start.offset =
      Eigen::Vector3d(uniform(-0.003, 0.003), uniform(-0.003, 0.003), uniform(0.0, 0.004));
  if (!o.robot_from) s.simulation.start.seed = panda_home();
  for (Eigen::Index a = 0; a < s.simulation.start.seed.size(); ++a) {
    s.simulation.start.seed[a] += uniform(-0.15, 0.15);
  }
  // Sensor.
  s.sensor.noise_std = uniform(0.0, 5e-5);
  s.sensor.dropout_probability = uniform(0.0, 0.05);
  s.sensor.outlier_probability = uniform(0.0, 0.02);
  s.sensor.outlier_magnitude = uniform(0.001, 0.004);
  s.sensor.seed = rng();
  // Faults: up to three windows after the start transient.
  s.controller.solve_deadline = 0.0;
  s.controller.deadline_clock = DeadlineClock::kWall;
  if (o.faults) {
    const int windows = pick(4);
    for (int w = 0; w < windows; ++w) {
      FaultWindow f;
      f.kind = static_cast<FaultKind>(pick(kNumFaultKinds));
      f.start = uniform(1.0, 10.0);
      f.end = f.start + uniform(0.01, 0.6);
      // An outlier is a spike. A longer window is a sensor bias, which no single-sensor
      // controller can tell from a step of the surface: the reading guard accepts it
      // after reanchor_after periods and follows it (docs/simulation.md "Faults").
      if (f.kind == FaultKind::kSensorOutlier) f.end = f.start + uniform(0.005, 0.025);
      if (f.kind == FaultKind::kBudgetOverrun) {
        // The deadline sees the injected overruns only: a real solve preempted on a
        // loaded machine must not change run i (a replay of its scenario gives its row).
        s.controller.solve_deadline = 4.0 * s.ocp.dt;
        s.controller.deadline_clock = DeadlineClock::kInjected;
        f.magnitude = 10.0 * s.ocp.dt;
      }
      s.faults.push_back(f);
      if (!drawn.faults.empty()) drawn.faults += '+';
      drawn.faults += to_string(f.kind);
    }
  }
  s.simulation.settling_time = 3.0;
  s.simulation.duration = 120.0;
  if (o.max_duration > 0.0 && o.max_duration < s.simulation.duration) {
    // A short smoke campaign (the Python tests): the runs end early, draws unchanged.
    s.simulation.duration = o.max_duration;
    s.simulation.settling_time = std::min(s.simulation.settling_time, 0.5 * o.max_duration);
  }
  // Not drawn: the same plant for every run, its noise stream per run.
  s.plant = o.plant;
  if (s.plant.kind != PlantKind::kKinematic) s.plant.seed = run_seed(drawn.seed ^ o.plant.seed, 0);
  // Drawn last, so that the other draws of run i do not depend on the share.
  if (o.limit_binding_share > 0.0 && uniform(0.0, 1.0) < o.limit_binding_share) {
    const int j = pick(static_cast<int>(s.simulation.start.seed.size()));
    const double below = uniform(0.003, 0.03), above = uniform(0.003, 0.03);
    bind_joint(s, j, below, above, drawn);
  }
  return s;
}

CampaignRun run_campaign_run(const CampaignOptions& o, int index) {
  CampaignRun drawn;
  const Scenario sc = random_scenario(o, index, drawn);
  try {
    RunOptions ro;
    ro.keep_records = false;
    ro.plants = o.plants;
    ClosedLoop loop(sc, ro);
    drawn.started = true;
    drawn.path_length_mm = 1e3 * loop.world().path.length();
    // A run that cannot finish in time is incomplete, not endless.
    drawn.summary = loop.run();
    const RunSummary& s = drawn.summary;
    if (s.joint_limit_violations > 0) {
      drawn.failure = "joint_limit_violation";
    } else if (s.velocity_limit_violations > 0 || s.acceleration_limit_violations > 0) {
      drawn.failure = "velocity_acceleration_violation";
    } else if (s.jerk_limit_violations > 0) {
      drawn.failure = "jerk_violation";
    } else if (s.nonfinite_commands > 0) {
      drawn.failure = "nonfinite_command";
    } else if (!s.completed) {
      drawn.failure = "incomplete";
      drawn.message = s.outcome + ": reached " + std::to_string(1e3 * s.progress) + " of " +
                      std::to_string(1e3 * s.path_length) + " mm";
    }
  } catch (const std::exception& e) {
    drawn.failure = drawn.started ? "exception" : "setup";
    drawn.message = e.what();
  }
  return drawn;
}

std::vector<CampaignRun> run_campaign(
    const CampaignOptions& o,
    const std::function<void(const CampaignRun&, int done, int total)>& progress) {
  std::vector<CampaignRun> runs;
  runs.reserve(static_cast<std::size_t>(std::max(0, o.runs)));
  for (int i = 0; i < o.runs; ++i) {
    runs.push_back(run_campaign_run(o, i));
    if (progress) progress(runs.back(), i + 1, o.runs);
  }
  return runs;
}

CampaignSummary summarize(const std::vector<CampaignRun>& runs) {
  CampaignSummary c;
  c.runs = static_cast<int>(runs.size());
  bool first = true;
  for (const CampaignRun& r : runs) {
    if (!r.failure.empty()) ++c.failures[r.failure];
    if (!r.started) continue;
    const RunSummary& s = r.summary;
    ++c.started;
    if (s.completed) ++c.completed;
    c.periods += s.periods;
    c.worst_joint_margin =
        first ? s.min_joint_margin : std::min(c.worst_joint_margin, s.min_joint_margin);
    first = false;
    c.joint_limit_violations += s.joint_limit_violations;
    c.velocity_limit_violations += s.velocity_limit_violations;
    c.acceleration_limit_violations += s.acceleration_limit_violations;
    c.jerk_limit_violations += s.jerk_limit_violations;
    c.max_velocity_ratio = std::max(c.max_velocity_ratio, s.max_velocity_ratio);
    c.max_acceleration_ratio = std::max(c.max_acceleration_ratio, s.max_acceleration_ratio);
    c.max_jerk_ratio = std::max(c.max_jerk_ratio, s.max_jerk_ratio);
    c.jerk_limited_commands += s.jerk_limited_commands;
    c.nonfinite_commands += s.nonfinite_commands;
    c.torque_limit_violations += s.plant_figures.torque_limit_violations;
    c.worst_torque_ratio = std::max(c.worst_torque_ratio, s.plant_figures.max_torque_ratio);
    c.worst_lateral_mm = std::max(c.worst_lateral_mm, s.lateral_error_mm.max_abs);
    c.worst_lateral_rms_mm = std::max(c.worst_lateral_rms_mm, s.lateral_error_mm.rms);
    c.worst_axis_deg = std::max(c.worst_axis_deg, s.axis_error_deg.max_abs);
    // Over the completed runs: a safe stop's mean speed says nothing of the process.
    if (s.completed && s.tool_speed_mm_s.count > 0 && s.v_d_mm_s > 0.0) {
      c.worst_tool_speed_error_percent =
          std::max(c.worst_tool_speed_error_percent,
                   100.0 * std::abs(s.tool_speed_error_mm_s.mean) / s.v_d_mm_s);
    }
    c.worst_height_mm = std::max(c.worst_height_mm, s.height_error_mm.max_abs);
    if (!r.limit_binding.empty()) {
      ++c.binding_runs;
      c.binding_periods += s.periods;
      c.limit_active_periods += s.limit_active_periods;
      if (s.periods > 0 && s.limit_active_periods >= 0.05 * static_cast<double>(s.periods)) {
        ++c.limit_active_runs;
      }
      ++c.binding_outcomes[s.outcome];
    }
    c.solver_failure_periods += s.solver_failures;
    c.late_solves += s.late_solves;
    c.external_holds += s.external_holds;
    for (const auto& [k, v] : s.modes) c.modes[k] += v;
    for (const auto& [k, v] : s.faults) c.faults[k] += v;
  }
  return c;
}

std::string campaign_table(const CampaignSummary& c, const CampaignOptions& o) {
  std::ostringstream os;
  os << std::fixed;
  os << "campaign: " << c.runs << " runs, seed " << o.seed << ", solver " << o.solver
     << (o.faults ? ", with injected faults" : "") << ", plant " << to_string(o.plant.kind) << "\n";
  const RobotConfig robot = o.robot_from ? o.robot_from->robot : default_scenario().robot;
  os << "  robot                   " << robot.urdf << " (" << robot.base_link << " to "
     << robot.tip_link << ")\n";
  os << "  started                 " << c.started
     << " (setup failures: " << (c.failures.count("setup") ? c.failures.at("setup") : 0) << ")\n";
  os << "  completed               " << c.completed << " of " << c.runs << " ("
     << std::setprecision(1) << (c.runs ? 100.0 * c.completed / c.runs : 0.0) << " %)\n";
  os << "  control periods         " << c.periods << "\n";
  os << "  joint-limit violations  " << c.joint_limit_violations << " (velocity "
     << c.velocity_limit_violations << ", acceleration " << c.acceleration_limit_violations
     << ", jerk " << c.jerk_limit_violations << ")\n";
  os << "  peak / limit            velocity " << std::setprecision(3) << c.max_velocity_ratio
     << ", acceleration " << c.max_acceleration_ratio << ", jerk " << c.max_jerk_ratio
     << " (the jerk bound cut the plan in " << c.jerk_limited_commands << " periods)\n";
  os << "  worst joint-limit margin " << std::setprecision(4) << c.worst_joint_margin << " rad\n";
  os << "  non-finite commands     " << c.nonfinite_commands << "\n";
  if (o.plant.kind != PlantKind::kKinematic) {
    os << "  torque-limit clips      " << c.torque_limit_violations << " (worst |tau| / tau_max "
       << std::setprecision(3) << c.worst_torque_ratio << std::setprecision(4) << ")\n";
  }
  os << "  worst |lateral error|   " << c.worst_lateral_mm << " mm (worst RMS "
     << c.worst_lateral_rms_mm << " mm)\n";
  os << "  worst |axis error|      " << c.worst_axis_deg << " deg\n";
  os << "  worst |tool speed - v_d| " << std::setprecision(2) << c.worst_tool_speed_error_percent
     << " % of v_d (run mean, completed runs)\n"
     << std::setprecision(4);
  os << "  worst |height error|    " << c.worst_height_mm << " mm\n";
  os << "  solver failure periods  " << c.solver_failure_periods << " (late " << c.late_solves
     << "), external controller holds " << c.external_holds << "\n";
  os << "  limit-binding runs      " << c.binding_runs << " (a limit active in >= 5 % of the "
     << "periods: " << c.limit_active_runs << " of " << c.runs << " runs; " << c.binding_periods
     << " periods, active in " << c.limit_active_periods << "); outcomes:";
  if (c.binding_outcomes.empty()) os << " none";
  for (const auto& [k, v] : c.binding_outcomes) os << " " << k << " " << v;
  os << "\n  modes:";
  for (const auto& [k, v] : c.modes) os << " " << k << " " << v;
  os << "\n  injected faults (periods):";
  if (c.faults.empty()) os << " none";
  for (const auto& [k, v] : c.faults) os << " " << k << " " << v;
  os << "\n  failed runs by kind:";
  if (c.failures.empty()) os << " none";
  for (const auto& [k, v] : c.failures) os << " " << k << " " << v;
  os << "\n";
  return os.str();
}

std::string campaign_json(const CampaignSummary& c, const CampaignOptions& o) {
  nlohmann::ordered_json j;
  j["runs"] = c.runs;
  j["seed"] = o.seed;
  j["solver"] = o.solver;
  j["faults_injected"] = o.faults;
  j["plant"] = to_string(o.plant.kind);
  j["robot"] = o.robot_from ? o.robot_from->robot.urdf : default_scenario().robot.urdf;
  j["started"] = c.started;
  j["completed"] = c.completed;
  j["completion_rate"] = c.runs ? static_cast<double>(c.completed) / c.runs : 0.0;
  j["periods"] = c.periods;
  j["joint_limit_violations"] = c.joint_limit_violations;
  j["velocity_limit_violations"] = c.velocity_limit_violations;
  j["acceleration_limit_violations"] = c.acceleration_limit_violations;
  j["jerk_limit_violations"] = c.jerk_limit_violations;
  j["max_velocity_ratio"] = c.max_velocity_ratio;
  j["max_acceleration_ratio"] = c.max_acceleration_ratio;
  j["max_jerk_ratio"] = c.max_jerk_ratio;
  j["jerk_limited_commands"] = c.jerk_limited_commands;
  j["worst_joint_limit_margin_rad"] = c.worst_joint_margin;
  j["nonfinite_commands"] = c.nonfinite_commands;
  if (o.plant.kind != PlantKind::kKinematic) {
    j["torque_limit_violations"] = c.torque_limit_violations;
    j["worst_torque_ratio"] = c.worst_torque_ratio;
  }
  j["worst_lateral_error_mm"] = c.worst_lateral_mm;
  j["worst_lateral_rms_mm"] = c.worst_lateral_rms_mm;
  j["worst_axis_error_deg"] = c.worst_axis_deg;
  j["worst_tool_speed_error_percent"] = c.worst_tool_speed_error_percent;
  j["worst_height_error_mm"] = c.worst_height_mm;
  j["solver_failure_periods"] = c.solver_failure_periods;
  j["late_solves"] = c.late_solves;
  j["external_controller_holds"] = c.external_holds;
  j["limit_binding_share"] = o.limit_binding_share;
  j["limit_binding_runs"] = c.binding_runs;
  j["limit_active_runs"] = c.limit_active_runs;
  j["limit_binding_periods"] = c.binding_periods;
  j["limit_active_periods"] = c.limit_active_periods;
  j["limit_binding_outcomes"] = c.binding_outcomes;
  j["modes"] = c.modes;
  j["fault_periods"] = c.faults;
  j["failures"] = c.failures;
  return j.dump(2) + "\n";
}

std::string campaign_csv(const std::vector<CampaignRun>& runs) {
  std::ostringstream os;
  os << std::setprecision(8);
  os << "index,seed,surface,translation_mm,rotation_deg,path_length_mm,faults,started,completed,"
        "periods,lateral_rms_mm,lateral_max_mm,axis_max_deg,height_max_mm,min_joint_margin_rad,"
        "joint_limit_violations,velocity_limit_violations,acceleration_limit_violations,"
        "jerk_limit_violations,max_acceleration_ratio,max_jerk_ratio,solver_failures,desired_speed_"
        "mm_s,tool_speed_mean_mm_s,"
        "tool_speed_error_rms_mm_s,axis_rms_deg,limit_binding,limit_active_periods,outcome,failure,"
        "message\n";
  for (const CampaignRun& r : runs) {
    const RunSummary& s = r.summary;
    os << r.index << ',' << r.seed << ',' << r.surface << ',' << r.translation_mm << ','
       << r.rotation_deg << ',' << r.path_length_mm << ',' << r.faults << ',' << r.started << ','
       << s.completed << ',' << s.periods << ',' << s.lateral_error_mm.rms << ','
       << s.lateral_error_mm.max_abs << ',' << s.axis_error_deg.max_abs << ','
       << s.height_error_mm.max_abs << ',' << s.min_joint_margin << ',' << s.joint_limit_violations
       << ',' << s.velocity_limit_violations << ',' << s.acceleration_limit_violations << ','
       << s.jerk_limit_violations << ',' << s.max_acceleration_ratio << ',' << s.max_jerk_ratio
       << ',' << s.solver_failures << ',' << s.v_d_mm_s << ',' << s.tool_speed_mm_s.mean << ','
       << s.tool_speed_error_mm_s.rms << ',' << s.axis_error_deg.rms << ',' << r.limit_binding
       << ',' << s.limit_active_periods << ',' << s.outcome << ',' << r.failure << ','
       << csv_field(r.message) << '\n';
  }
  return os.str();
}

}  // namespace ppfc::sim
