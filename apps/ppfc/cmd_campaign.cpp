// `ppfc campaign`: N randomised closed-loop scenarios (sim/campaign.hpp), with a
// progress line per run, a summary table, and (with --out) campaign.csv (one row per
// run), campaign.json (the totals) and run-<i>.json, the scenario of each failed run (or
// of every run: --save-scenarios all) for `ppfc simulate --scenario`. Exit status 0 when no run
// violated a joint limit, produced a non-finite command or threw during the run; 4 otherwise.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>

#include "command.hpp"
#include "ppfc/problems/variants.hpp"
#include "ppfc/sim/campaign.hpp"
#include "ppfc/sim/mujoco_plant.hpp"
#include "simulate_flags.hpp"

namespace {

// A CLI11 check for a finite number in [lo, hi]: CLI::Range lets nan through, and the
// campaign then fails half-way with its files written.
CLI::Validator finite_range(double lo, double hi) {
  std::ostringstream os;
  os << "[" << lo << ", " << hi << "]";
  const std::string range = os.str();
  return CLI::Validator(
      [lo, hi, range](std::string& text) -> std::string {
        char* end = nullptr;
        const double x = std::strtod(text.c_str(), &end);
        if (text.empty() || end != text.c_str() + text.size()) {
          return "'" + text + "' is not a number";
        }
        if (!std::isfinite(x) || x < lo || x > hi) {
          return "must be a finite number in " + range + ", got " + text;
        }
        return {};
      },
      "NUMBER in " + range);
}

struct CampaignCliOptions {
  ppfc::sim::CampaignOptions campaign;
  std::string segment_switching;  // empty: the scenario's
  std::string plant;              // overrides plant.kind (of --plant-from's or the default)
  std::string plant_from;         // a scenario file whose plant section every run uses
  std::string settings_from;      // --scenario: ocp, controller, solver, external_controller
  bool solver_given = false;      // --solver on the command line (overrides the file's)
  std::string out;
  std::string save_scenarios = "failed";  // which runs' scenarios go to --out: failed, all, none
  bool no_faults = false;
  bool quiet = false;
  ppfc::app::RobotPathFlags robot;
};

int run_campaign_command(CampaignCliOptions o) {
  o.campaign.faults = !o.no_faults;
  if (!o.segment_switching.empty()) {
    o.campaign.segment_switching = ppfc::sim::parse_enum<ppfc::problems::SegmentSwitching>(
        o.segment_switching, "--segment-switching");
  }
  if (!o.plant_from.empty()) {
    o.campaign.plant =
        ppfc::sim::load_scenario(o.plant_from, ppfc::problems::builtin_term_registry()).plant;
  }
  if (!o.plant.empty()) {
    o.campaign.plant.kind = ppfc::sim::parse_enum<ppfc::sim::PlantKind>(o.plant, "--plant");
  }
  if (!o.settings_from.empty()) {
    o.campaign.settings_from =
        ppfc::sim::load_scenario(o.settings_from, ppfc::problems::builtin_term_registry());
    o.campaign.solver_from_options = o.solver_given;
  }
  o.campaign.plants[ppfc::sim::PlantKind::kMujoco] = ppfc::sim::mujoco_plant_factory();
  if (o.robot.any()) {
    // Read and checked as a scenario would be (links, tool, start postures, limits).
    o.campaign.robot_from =
        ppfc::app::load_scenario_with_flags("", o.robot, ppfc::problems::builtin_term_registry());
  }
  // Refuse an unusable output folder before hours of simulation, not after.
  const std::filesystem::path out =
      o.out.empty() ? std::filesystem::path() : ppfc::app::make_output_folder(o.out);
  const auto runs = ppfc::sim::run_campaign(
      o.campaign, [&](const ppfc::sim::CampaignRun& r, int done, int total) {
        if (o.quiet) return;
        std::cerr << "[" << done << "/" << total << "] run " << r.index << " " << r.surface
                  << ", calibration " << r.translation_mm << " mm / " << r.rotation_deg
                  << " deg, faults " << (r.faults.empty() ? "none" : r.faults) << ": "
                  << (r.failure.empty() ? "ok" : r.failure) << ", " << r.summary.periods
                  << " periods, lateral max " << r.summary.lateral_error_mm.max_abs << " mm"
                  << (r.message.empty() ? "" : " (" + r.message + ")") << "\n";
      });
  const auto summary = ppfc::sim::summarize(runs);
  std::cout << ppfc::sim::campaign_table(summary, o.campaign);
  if (!out.empty()) {
    ppfc::sim::write_text_file(out / "campaign.csv", ppfc::sim::campaign_csv(runs));
    ppfc::sim::write_text_file(out / "campaign.json",
                               ppfc::sim::campaign_json(summary, o.campaign));
    // A run can be replayed alone: ppfc simulate --scenario <out>/run-<i>.json (run i
    // depends only on the seed and i, so the file is the scenario the campaign ran).
    int replays = 0;
    for (const auto& r : runs) {
      if (o.save_scenarios == "none" || (o.save_scenarios == "failed" && r.failure.empty())) {
        continue;
      }
      ppfc::sim::CampaignRun drawn;
      const auto sc = ppfc::sim::random_scenario(o.campaign, r.index, drawn);
      ppfc::sim::write_text_file(out / ("run-" + std::to_string(r.index) + ".json"),
                                 ppfc::sim::to_json(sc));
      ++replays;
    }
    std::cout << "wrote " << (out / "campaign.csv").string() << ", campaign.json";
    if (replays > 0) {
      std::cout << " and the scenarios of the " << replays
                << (o.save_scenarios == "all" ? " runs" : " failed runs") << " (run-<i>.json)";
    }
    std::cout << "\n";
  }
  const bool unsafe = summary.joint_limit_violations > 0 || summary.velocity_limit_violations > 0 ||
                      summary.acceleration_limit_violations > 0 || summary.nonfinite_commands > 0 ||
                      summary.failures.count("exception") > 0;
  return unsafe ? 4 : 0;
}

const ppfc::app::CommandRegistration kCampaign{ppfc::app::Command{
    "campaign", "Randomised closed-loop runs (surfaces, calibration errors, starts, sensor faults)",
    [](CLI::App& sub) -> std::function<int()> {
      auto o = std::make_shared<CampaignCliOptions>();
      sub.add_option("--runs", o->campaign.runs, "Number of randomised runs")
          ->check(CLI::Range(1, 1000000));
      sub.add_option("--seed", o->campaign.seed, "Campaign seed (run i is the same for any N)");
      sub.add_option("--scenario", o->settings_from,
                     "A scenario file whose ocp, controller, solver and external_controller "
                     "sections every run uses (the draws do not change)")
          ->check(CLI::ExistingFile);
      CLI::Option* solver = sub.add_option("--solver", o->campaign.solver,
                                           "OCP solver: gpsqp or ipopt (default: the "
                                           "--scenario file's, else gpsqp)")
                                ->check(CLI::IsMember({"gpsqp", "ipopt"}));
      sub.add_option("--max-translation-mm", o->campaign.max_translation_mm,
                     "Calibration translation error bound [mm]")
          ->check(finite_range(0.0, 50.0));
      sub.add_option("--max-rotation-deg", o->campaign.max_rotation_deg,
                     "Calibration rotation error bound [deg]")
          ->check(finite_range(0.0, 30.0));
      sub.add_option("--limit-binding", o->campaign.limit_binding_share,
                     "Share of the runs with one joint pinned near its start value (a limit "
                     "that binds; default 0.3, 0: none)")
          ->check(finite_range(0.0, 1.0));
      sub.add_flag("--no-faults", o->no_faults, "Do not inject solver or sensor faults");
      sub.add_option("--segment-switching", o->segment_switching,
                     "Algorithm 1's switching rule (default: the scenario's)")
          ->check(CLI::IsMember({"end_plane", "bisector"}));
      sub.add_option("--plant", o->plant,
                     "What the commands drive: kinematic (default) or mujoco (the arm's "
                     "dynamics behind its 1 kHz joint controller); overrides --plant-from's kind")
          ->check(CLI::IsMember({"kinematic", "mujoco"}));
      sub.add_option("--plant-from", o->plant_from,
                     "Scenario file whose plant section (kind, payload, latency, friction, "
                     "torque limits, noise) every run uses")
          ->check(CLI::ExistingFile);
      ppfc::app::add_robot_flags(sub, o->robot);
      sub.add_option("--out", o->out, "Folder for campaign.csv and campaign.json");
      sub.add_option("--save-scenarios", o->save_scenarios,
                     "Which runs' scenarios to write to --out as run-<i>.json for `ppfc "
                     "simulate --scenario`: failed (default), all or none")
          ->check(CLI::IsMember({"failed", "all", "none"}));
      sub.add_flag("--quiet", o->quiet, "No progress lines");
      return [o, solver] {
        o->solver_given = solver->count() > 0;
        return run_campaign_command(*o);
      };
    }}};

}  // namespace
