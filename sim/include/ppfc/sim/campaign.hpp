#pragma once
// Randomised closed-loop campaigns (docs/simulation.md "Campaigns", issue 9): N
// scenarios drawn around the bio-printing case — surface shape and size, calibration
// error up to 3 mm / 2 degrees in random directions, start configuration, sensor noise,
// dropouts and outliers, raster shape and speed, and optionally injected faults — each
// run in closed loop, with the figures a safety review asks for: completion rate, the
// worst joint-limit margin, the worst errors and the failures by kind.
//
// Every draw comes from one std::mt19937_64 per run seeded from (campaign seed, run
// index), so run i of a campaign is the same whatever N is, and a campaign is
// reproducible from its seed.
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "ppfc/sim/closed_loop.hpp"
#include "ppfc/sim/scenario.hpp"

namespace ppfc::sim {

struct CampaignOptions {
  int runs = 10;
  std::uint64_t seed = 1;
  std::string solver = "gpsqp";
  double max_translation_mm = 3.0;  // calibration error bounds
  double max_rotation_deg = 2.0;
  bool faults = true;  // also inject random fault windows (sim/faults.hpp)
  // path.segment_switching; empty: the scenario default.
  std::optional<problems::SegmentSwitching> segment_switching;
  // Another arm (`ppfc campaign --urdf ...`): the robot section and the start postures
  // of this (read and checked) scenario replace the Panda's in every run; the surfaces,
  // paths and faults are drawn as for the Panda, around the letter's workspace.
  std::optional<Scenario> robot_from;
  // The controller's own settings (`ppfc campaign --scenario F`): the ocp section and
  // ocp.costs (cost terms, forms, weights, horizon; not v_d, which is drawn), the
  // controller section (except the solve deadline, which the campaign sets with its
  // fault windows), the solver section (its name too unless `solver_from_options`) and
  // the external_controller section of this (read and checked) scenario replace the
  // defaults in every run. The draws (surface, path, calibration, start, sensor, faults,
  // limit binding) do not change, so two campaigns with the same seed compare settings
  // on the same runs.
  std::optional<Scenario> settings_from;
  bool solver_from_options = true;  // settings_from: `solver` names the backend
  // Limits that bind (issue 14, docs/simulation.md "Campaigns"): this share of the runs
  // pins one joint to a band of 3 to 30 mrad on each side of its start value, so the
  // OCP, the corrections (c)-(d) and the safety clamp have to keep a limit that is
  // active. 0: none (the campaigns before issue 14).
  double limit_binding_share = 0.3;
  // [s] > 0: each run's simulation.duration is at most this (its settling time at most
  // half of it): a short smoke campaign. The draws do not change. 0: the full 120 s.
  double max_duration = 0.0;
  // The plant of every run (docs/simulation.md "Plants"; `ppfc campaign --plant`,
  // `--plant-from`): not drawn, so the other draws of run i do not depend on it. A
  // physics plant's noise seed is derived from run i's seed and plant.seed.
  PlantConfig plant;
  // The factories of the plants plant.kind may name besides "kinematic"
  // (RunOptions::plants; the MuJoCo plant: ppfc::sim_mujoco's mujoco_plant_factory()).
  std::map<PlantKind, PlantFactory> plants;
};

// What was drawn for one run, and how it went.
struct CampaignRun {
  int index = 0;
  std::uint64_t seed = 0;
  std::string surface;
  double translation_mm = 0.0, rotation_deg = 0.0;
  double path_length_mm = 0.0;
  std::string faults;         // the injected fault kinds, "+"-joined
  std::string limit_binding;  // the pinned joint and its band ("q3 -0.012/+0.021 rad"); empty: none
  std::string failure;        // empty: none; else the kind (see CampaignSummary::failures)
  std::string message;        // details of the failure
  RunSummary summary;         // valid when the run started
  bool started = false;       // the world could be built (reachable start, valid path)
};

struct CampaignSummary {
  int runs = 0, started = 0, completed = 0;
  long periods = 0;
  double worst_joint_margin = 0.0;  // [rad], over all runs (negative: a violation)
  long joint_limit_violations = 0;
  // Velocity, acceleration and jerk limit violations, from the robot's samples, and the
  // peaks over all runs (peak / limit).
  long velocity_limit_violations = 0, acceleration_limit_violations = 0;
  long jerk_limit_violations = 0;
  double max_velocity_ratio = 0.0, max_acceleration_ratio = 0.0, max_jerk_ratio = 0.0;
  long jerk_limited_commands = 0;  // periods the jerk bound cut the plan (RunSummary)
  long nonfinite_commands = 0;
  // A physics plant's torque figures (PlantFigures; 0 on the kinematic plant): the
  // (1 ms sample, joint) pairs clipped to the torque limit, the worst |tau| / tau_max.
  long torque_limit_violations = 0;
  double worst_torque_ratio = 0.0;
  double worst_lateral_mm = 0.0, worst_axis_deg = 0.0, worst_height_mm = 0.0;  // max |.|
  double worst_lateral_rms_mm = 0.0;
  // Largest |mean tool speed - v_d| / v_d over the completed runs with a speed window [%].
  double worst_tool_speed_error_percent = 0.0;
  long solver_failure_periods = 0, late_solves = 0, external_holds = 0;
  // The limit-binding runs (CampaignOptions::limit_binding_share): how many were drawn,
  // how many had a limit active in >= 5 % of their periods (RunSummary::
  // limit_active_periods), their periods and their outcomes.
  int binding_runs = 0, limit_active_runs = 0;
  long binding_periods = 0, limit_active_periods = 0;
  std::map<std::string, int> binding_outcomes;
  std::map<std::string, long> modes;    // periods per control mode
  std::map<std::string, int> failures;  // runs per failure kind
  std::map<std::string, long> faults;   // injected periods per fault kind
};

// Draws run `index` of a campaign (throws nothing; the scenario may still be unusable,
// which build_world reports).
Scenario random_scenario(const CampaignOptions& options, int index, CampaignRun& drawn);

// Draws and runs run `index` (never throws: a failure is recorded in the result). It
// depends on (options.seed, index) only, so runs may be computed anywhere, in any order
// (the Python bindings' ppfc.campaign(client=...) spreads them over Dask workers).
CampaignRun run_campaign_run(const CampaignOptions& options, int index);

// Runs the campaign (run_campaign_run for 0..runs-1); `progress` (optional) is called after each
// run.
std::vector<CampaignRun> run_campaign(
    const CampaignOptions& options,
    const std::function<void(const CampaignRun&, int done, int total)>& progress = {});

CampaignSummary summarize(const std::vector<CampaignRun>& runs);
std::string campaign_table(const CampaignSummary& summary, const CampaignOptions& options);
std::string campaign_json(const CampaignSummary& summary, const CampaignOptions& options);
std::string campaign_csv(const std::vector<CampaignRun>& runs);

}  // namespace ppfc::sim
