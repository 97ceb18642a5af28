// `ppfc simulate`: the closed-loop simulation of a scenario (default: the embedded
// bio-printing experiment), with a progress bar, a summary table like the letter's
// Table II, and (with --out) the per-period log, JSON summary, resolved scenario, path
// and plots.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "command.hpp"
#include "plugins.hpp"
#include "ppfc/plot/run_plots.hpp"
#include "ppfc/problems/path.hpp"
#include "ppfc/problems/variants.hpp"
#include "ppfc/sim/closed_loop.hpp"
#include "ppfc/sim/mujoco_plant.hpp"
#include "ppfc/sim/scenario.hpp"
#include "ppfc/view/view.hpp"
#include "simulate_flags.hpp"

namespace {

struct SimulateOptions {
  std::string scenario;
  std::string solver;
  std::string controller;
  std::string plant;  // overrides plant.kind
  std::string out;
  bool no_external = false;
  bool quiet = false;
  double progress_lines = 0.0;  // > 0: a progress line every that many wall seconds
  bool no_timing = false;
  double duration = 0.0;
  ppfc::app::RobotPathFlags robot_path;
  std::vector<std::string> plugins;
};

int run_simulate(const SimulateOptions& o) {
  // The cost terms a scenario may name: every built-in one and the plugins' ones.
  ppfc::problems::CostTermRegistry registry = ppfc::problems::builtin_term_registry();
  ppfc::sim::RunOptions ro;
  ppfc::app::load_plugins(o.plugins, registry, &ro.external_controllers);
  ppfc::sim::Scenario scenario =
      ppfc::app::load_scenario_with_flags(o.scenario, o.robot_path, registry);
  if (o.duration > 0.0) {
    if (o.duration / scenario.ocp.dt > ppfc::sim::kMaxPeriods) {
      std::ostringstream os;
      os << "--duration " << o.duration
         << ": gives --duration / ocp.dt = " << o.duration / scenario.ocp.dt
         << " control periods, more than the limit of "
         << static_cast<long long>(ppfc::sim::kMaxPeriods);
      throw ppfc::app::UsageError(os.str());
    }
    scenario.simulation.duration = o.duration;
    if (scenario.simulation.settling_time >= o.duration) {
      scenario.simulation.settling_time = 0.5 * o.duration;
    }
  }
  ro.solver = o.solver;
  ro.plants[ppfc::sim::PlantKind::kMujoco] = ppfc::sim::mujoco_plant_factory();
  if (!o.plant.empty()) {
    scenario.plant.kind = ppfc::sim::parse_enum<ppfc::sim::PlantKind>(o.plant, "--plant");
  }
  if (!o.controller.empty()) {
    ro.controller = ppfc::sim::parse_enum<ppfc::sim::ControllerKind>(o.controller, "--controller");
  }
  ro.external_off = o.no_external;
  ro.record_timing = !o.no_timing;
  if (!ro.solver.empty()) scenario.solver.name = ro.solver;
  if (ro.controller) scenario.controller.kind = *ro.controller;
  if (ro.external_off) scenario.external_controller.kind = ppfc::sim::ExternalControllerKind::kNone;

  const auto start = std::chrono::steady_clock::now();
  const bool tty = !o.quiet && o.progress_lines <= 0.0;
  double next_line = o.progress_lines;
  const double duration = scenario.simulation.duration;
  ro.progress = [&](double fraction, const ppfc::sim::PeriodRecord& r) {
    if (o.progress_lines > 0.0) {
      // For logs (scripts/report.sh): the run ends at the path end or at the duration,
      // whichever comes first; the time left assumes the rate so far.
      const double elapsed =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (elapsed < next_line) return;
      next_line = elapsed + o.progress_lines;
      const double done = std::clamp(std::max(fraction, r.time / duration), 1e-9, 1.0);
      std::fprintf(stderr,
                   "ppfc simulate: %3.0f %% (t = %.1f s simulated), %.0f s elapsed, ~%.0f s left\n",
                   100.0 * done, r.time, elapsed, elapsed * (1.0 - done) / done);
      return;
    }
    if (!tty) return;
    const int width = 30;
    const int filled = static_cast<int>(fraction * width);
    std::cerr << "\r[" << std::string(static_cast<std::size_t>(filled), '#')
              << std::string(static_cast<std::size_t>(width - filled), '.') << "] "
              << static_cast<int>(100 * fraction) << "%  t = " << static_cast<int>(r.time)
              << " s  lateral " << 1e3 * r.lateral_error << " mm      " << std::flush;
  };
  // Building the world (path file, start IK) may still refuse the scenario: name its file.
  ppfc::sim::ClosedLoop loop = [&] {
    try {
      return ppfc::sim::ClosedLoop(scenario, ro, registry);
    } catch (const ppfc::sim::ScenarioError& e) {
      if (o.scenario.empty()) throw;
      throw ppfc::sim::ScenarioError(o.scenario + ": " + e.what());
    }
  }();
  ppfc::app::warn_missing_limits(scenario, loop.world().chain, "ppfc simulate");
  // The output folder is created only once the inputs are known to be good, so that a
  // refused scenario leaves nothing behind.
  const std::filesystem::path out =
      o.out.empty() ? std::filesystem::path() : ppfc::app::make_output_folder(o.out);
  std::cerr << "ppfc simulate: " << scenario.name << ", " << to_string(scenario.controller.kind)
            << " controller, solver " << scenario.solver.name << ", path "
            << 1e3 * loop.world().path.length() << " mm, " << loop.world().path.num_points()
            << " points\n";
  const ppfc::sim::RunSummary summary = loop.run();
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (tty) std::cerr << "\r" << std::string(80, ' ') << "\r";
  std::cout << ppfc::sim::summary_table(summary);
  std::cout << "(simulated " << summary.duration << " s in " << wall << " s of wall time)\n";
  if (!out.empty()) {
    ppfc::sim::write_records_csv(loop.records(), out / "log.csv");
    ppfc::sim::write_text_file(out / "summary.json", ppfc::sim::summary_json(summary));
    ppfc::sim::write_text_file(
        out / "scenario.json",
        ppfc::sim::to_json(ppfc::sim::resolved_scenario(scenario, loop.world().chain)));
    ppfc::sim::write_text_file(out / "path.csv",
                               ppfc::problems::format_path_csv(loop.world().path));
    std::string message;
    const auto plots =
        ppfc::plot::write_run_plots(loop.records(), loop.world(), scenario, summary, out, message);
    if (!message.empty()) std::cerr << "ppfc simulate: warning: " << message << "\n";
    std::cout << "wrote " << (out / "log.csv").string() << ", summary.json, scenario.json, "
              << "path.csv";
    for (const auto& p : plots) std::cout << ", " << p.filename().string();
    // The run's files are written: a page that cannot be made is a warning, not a failure.
    try {
      std::cout << ", " << ppfc::view::write_view(out, scenario, loop.world()).filename().string();
    } catch (const ppfc::view::ViewError& e) {
      std::cerr << "ppfc simulate: warning: no view.html: " << e.what() << "\n";
    }
    std::cout << "\n";
  }
  return summary.completed ? 0 : 3;
}

const ppfc::app::CommandRegistration kSimulate{ppfc::app::Command{
    "simulate",
    "Closed-loop simulation of a scenario (default: the embedded bio-printing experiment)",
    [](CLI::App& sub) -> std::function<int()> {
      auto o = std::make_shared<SimulateOptions>();
      sub.add_option("--scenario", o->scenario,
                     "Scenario file (JSON, docs/scenario.md); default: the embedded one")
          ->check(CLI::ExistingFile);
      sub.add_option("--solver", o->solver, "OCP solver: gpsqp or ipopt (overrides the scenario)")
          ->check(CLI::IsMember({"gpsqp", "ipopt"}));
      sub.add_option("--controller", o->controller,
                     "ppfc (default) or tracking (time-parameterised baseline)")
          ->check(CLI::IsMember({"ppfc", "tracking"}));
      sub.add_option("--plant", o->plant,
                     "kinematic (the model itself) or mujoco (the arm's dynamics behind its "
                     "1 kHz joint controller; overrides plant.kind)")
          ->check(CLI::IsMember({"kinematic", "mujoco"}));
      sub.add_option("--out", o->out,
                     "Folder for log.csv, summary.json, scenario.json, "
                     "path.csv, SVG plots and view.html (the 3D page)");
      sub.add_flag("--no-external", o->no_external,
                   "Switch the external (layer-height) controller off");
      sub.add_option("--duration", o->duration, "Limit the simulated time [s]")
          ->check(ppfc::app::positive_finite());
      ppfc::app::add_robot_path_flags(sub, o->robot_path);
      ppfc::app::add_plugin_option(sub, o->plugins);
      sub.add_flag("--quiet", o->quiet, "No progress bar");
      sub.add_option("--progress-lines", o->progress_lines,
                     "Instead of the bar: a progress line with the time left every S wall "
                     "seconds (for logs)")
          ->check(ppfc::app::positive_finite());
      sub.add_flag("--no-timing", o->no_timing,
                   "Write solve times as 0: the same scenario then gives bit-identical outputs");
      return [o] { return run_simulate(*o); };
    }}};

}  // namespace
