#pragma once
// The closed-loop simulation of a scenario (method.md sections 6-8): each control period
// the tool's distance sensor measures the layer height on the TRUE surface, the
// controller (PPFC or the tracking baseline) turns the measured joint state and reading
// into a joint-velocity command, and the robot integrates it at 1 kHz. Every period is
// recorded; the summary holds the letter's Table II figures and the solver statistics.
#include <Eigen/Core>

#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ppfc/control/controller.hpp"
#include "ppfc/control/external_registry.hpp"
#include "ppfc/problems/cost_registry.hpp"
#include "ppfc/sim/plant.hpp"
#include "ppfc/sim/robot.hpp"
#include "ppfc/sim/scenario.hpp"
#include "ppfc/sim/sensor.hpp"
#include "ppfc/sim/world.hpp"

namespace ppfc::sim {

// One control period, as logged (CSV columns in docs/simulation.md).
struct PeriodRecord {
  double time = 0.0;
  Eigen::VectorXd q, qd;
  Eigen::Vector3d position, axis;               // tool, measured (forward kinematics)
  Eigen::Vector3d desired_point, desired_axis;  // path at the tracked (k, lambda)
  std::size_t segment = 0;
  double lambda = 0.0, arc_length = 0.0;
  bool height_valid = false;
  double height_measured = 0.0;  // sensor reading [m] (NaN if invalid)
  double height_true = 0.0;      // noise-free distance along n to the true surface [m]
  double lateral_error = 0.0;    // signed, w_k . (p - p_d,k) [m]
  double axis_error_deg = 0.0;   // angle between n and n_d(p) [deg]
  double height_error = 0.0;     // height_true - h_d [m]
  // The tool's speed along the path, e_k . J_p(q) q' from the measured state [m/s]: the
  // speed the process feels (deposition per millimetre). Free of the tracker's jumps.
  double tool_speed = 0.0;
  // d(arc length of the tracked point)/dt [m/s]: jumps where Algorithm 1 switches
  // segments with the tool off the nominal path (lambda restarts on the new segment).
  double arc_length_rate = 0.0;
  double solve_time = 0.0;  // [s]
  int iterations = 0, outer_iterations = 0;
  std::string solve_status;
  control::ControlMode mode = control::ControlMode::kNormal;
  int limited_joints = 0;
  double normal_velocity = 0.0;  // external controller [m/s]
  double contact_force = 0.0;    // measured contact force [N] (contact_force only, else NaN)
  std::string event;             // why the mode is not normal / the reading was not used
  std::string fault;             // injected faults active this period ("a+b"; empty: none)
  // How old the command the plant's joint controller tracks is [s] (its latency; NaN on
  // the kinematic plant, which has none: the column is then left out of log.csv).
  double command_delay = std::nan("");
};

struct Statistic {
  double rms = 0.0, mean = 0.0, std = 0.0, max_abs = 0.0, p99 = 0.0;
  double median = 0.0;  // of |v|, like p99
  long count = 0;
};
Statistic statistic(const std::vector<double>& values);

struct RunSummary {
  std::string scenario, controller, solver, formulation;
  std::string plant = "kinematic";  // plant.kind
  bool completed = false;           // the path end was reached and the robot stopped
  // How the run ended: "completed"; "stalled_at_limit" or "left_path" (the controller's
  // safe stop, braked to rest); "timeout" (simulation.duration ran out). The detail says
  // why in words.
  std::string outcome = "timeout", outcome_detail;
  double duration = 0.0;  // simulated seconds
  long periods = 0;
  double settling_time = 0.0;                // statistics ignore t < settling_time
  double path_length = 0.0, progress = 0.0;  // [m] arc length reached
  Statistic lateral_error_mm, axis_error_deg, height_error_mm, solve_time_ms;
  // controller.mode: "converged" | "rti". Under rti solve_time_ms is the feedback latency
  // (measurement to u_1) and preparation_time_ms the preparations, apart.
  std::string controller_mode = "converged";
  Statistic preparation_time_ms;
  // The control period (ocp.dt) [ms] and the solved periods whose solve took longer
  // (a real controller would have missed its deadline; 0 with record_timing off).
  double control_period_ms = 0.0;
  long solves_over_period = 0;
  // Over the speed window (speed_window_description()): the tool's speed along the path,
  // its deviation from v_d (rms: the RMS deviation), and the arc-length rate.
  Statistic tool_speed_mm_s, tool_speed_error_mm_s, arc_length_rate_mm_s;
  Statistic iterations, outer_iterations;
  // Per solved period (the periods of solve_time_ms): mean time of each solver phase
  // [ms] (zero with RunOptions::record_timing off) and mean of each solver counter.
  std::map<std::string, double> solve_phase_ms, solver_counters;
  double v_d_mm_s = 0.0;
  double desired_height_mm = 0.0;
  long solver_failures = 0;           // periods whose solve was not usable
  std::map<std::string, long> modes;  // periods per control mode
  long limited_commands = 0;          // periods with a command limited for safety
  long jerk_limited_commands = 0;     // of which the plan's acceleration change beyond J h
  double min_joint_margin = 0.0;      // [rad], smallest distance to a position limit
  long joint_limit_violations = 0;    // position: (1 ms sample, joint) pairs past a limit
  // Measured from the robot's state at 1 ms (sim/robot.hpp), not from the commands.
  long velocity_limit_violations = 0, acceleration_limit_violations = 0;
  long jerk_limit_violations = 0;
  double max_velocity_ratio = 0.0, max_acceleration_ratio = 0.0, max_jerk_ratio = 0.0;
  long undecoupled_periods = 0;  // periods the limits left the tool velocity along n unkept
  long nonviable_periods = 0;    // periods with a joint that could no longer stop in range
  // Periods in which the robot was at a limit (StepReport::limit_active, sim/robot.hpp).
  long limit_active_periods = 0;
  // Periods whose command was slowed to the tool speed cap (controller.max_tool_speed_factor).
  long speed_capped_periods = 0;
  long saturated_commands = 0;  // robot-side velocity saturations
  long invalid_readings = 0;
  long late_solves = 0;     // solutions discarded for missing controller.solve_deadline
  long external_holds = 0;  // periods the external controller held (invalid/stale/outlier)
  std::map<std::string, long> faults;  // injected: periods per fault kind (sim/faults.hpp)
  long nonfinite_commands = 0;         // periods whose command was not finite (must stay 0)
  std::string machine;                 // CPU model, for solve times
  // Metrics of the process variant (docs/variants.md), filled when the scenario has
  // process targets (torch angles, weave, contact force, tool cone); empty otherwise.
  std::map<std::string, double> process_metrics;
  // A physics plant's own figures (sim/plant.hpp) and its mean command delay [ms];
  // written to summary.json only for a plant other than the kinematic one.
  PlantFigures plant_figures;
  double mean_command_delay_ms = 0.0;
};

struct RunOptions {
  // Overrides of the scenario (empty: as in the scenario).
  std::string solver;                        // a registered backend (nlp::solver_names())
  std::optional<ControllerKind> controller;  // ppfc | tracking
  bool external_off = false;
  // The external controllers a scenario's external_controller.kind may name beyond the
  // built-in ones (a plugin's: ppfc/control/plugin.hpp).
  control::ExternalControllerRegistry external_controllers;
  // The plants a scenario's plant.kind may name besides "kinematic" (the MuJoCo plant:
  // ppfc::sim_mujoco's mujoco_plant_factory()).
  std::map<PlantKind, PlantFactory> plants;
  // Fault injection (tests, reliability runs): called with every OCP solution.
  control::SolutionHook solution_hook;
  // Progress: called every `progress_every` periods with the fraction of path done.
  std::function<void(double fraction, const PeriodRecord&)> progress;
  int progress_every = 100;
  bool keep_records = true;
  // False: wall-clock figures (solve times) are written as 0, so that the same scenario
  // gives bit-identical outputs on any run (the behaviour itself never depends on the
  // clock unless the scenario sets controller.solve_deadline or solver.time_budget).
  bool record_timing = true;
};

class ClosedLoop {
 public:
  /// The world is built at once (throws ScenarioError); ocp.costs are created with
  /// `registry` (kept: a copy) when the run starts.
  ClosedLoop(Scenario scenario, RunOptions options, const problems::CostTermRegistry& registry);
  /// With every built-in term (problems::builtin_term_registry()).
  explicit ClosedLoop(Scenario scenario, RunOptions options = {});
  ~ClosedLoop();
  RunSummary run();
  const std::vector<PeriodRecord>& records() const { return records_; }
  const World& world() const { return world_; }
  const Scenario& scenario() const { return scenario_; }

 private:
  // One run's controller, robot, sensors and collected figures (closed_loop.cpp); run()
  // is the period loop over these steps.
  struct RunState;
  std::unique_ptr<control::Controller> make_controller(RunState& state) const;
  std::unique_ptr<Plant> make_plant() const;
  void activate_faults(RunState& state, double t) const;  // this period's fault windows
  control::Measurement measure(RunState& state, double t) const;
  void record_period(RunState& state, long k, const control::Measurement& m) const;
  void accumulate(RunState& state, double t) const;  // summary counts and statistics
  void apply_command(RunState& state, const Eigen::VectorXd& cmd) const;
  RunSummary finish_summary(RunState& state) const;

  Scenario scenario_;
  RunOptions options_;
  problems::CostTermRegistry registry_;
  World world_;
  std::vector<PeriodRecord> records_;
};

/// The scenario's external controller (external_controller section; RunOptions::
/// external_off and RunOptions::external_controllers apply); throws ScenarioError for an
/// unknown registered kind or bad params. What a ClosedLoop's controller gets, for a
/// user's own loop (the Python bindings' Controller).
std::unique_ptr<control::ExternalController> make_external_controller(
    const Scenario& scenario, const RunOptions& options = {});
/// The controller section as control::ControllerOptions.
control::ControllerOptions make_controller_options(const Scenario& scenario);

// Which periods the speed statistics cover, in words (summary.json "speed_window").
const char* speed_window_description();

// Output of a run (each file written to a temporary name and renamed, so a failed run
// never leaves a half-written file behind).
void write_records_csv(const std::vector<PeriodRecord>& records, const std::filesystem::path& file);
std::string summary_json(const RunSummary& summary);
void write_text_file(const std::filesystem::path& file, const std::string& text);
// A CSV field (RFC 4180): quoted when it holds a separator, a quote or a line break.
std::string csv_field(const std::string& text);
// A table like the letter's Table II, for people.
std::string summary_table(const RunSummary& summary);
std::string machine_description();

}  // namespace ppfc::sim
