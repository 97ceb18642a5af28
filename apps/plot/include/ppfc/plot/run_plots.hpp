#pragma once
// The SVG plots of one closed-loop run (`ppfc simulate --out DIR`): desired vs executed
// path (top view) and the same with the lateral error magnified, errors and layer height
// over time zoomed on the settled run, a log histogram of solve times against the
// control period.
#include <filesystem>
#include <string>
#include <vector>

#include "ppfc/sim/closed_loop.hpp"
#include "ppfc/sim/scenario.hpp"

namespace ppfc::plot {

/// The robot as titles name it: "Franka Panda (embedded)" or the URDF file's stem.
std::string robot_label(const sim::RobotConfig& robot);

// Returns the files written; an empty list and a warning in `message` when gnuplot is
// unavailable or fails. solve_time.svg only when solve times were recorded.
std::vector<std::filesystem::path> write_run_plots(const std::vector<sim::PeriodRecord>& records,
                                                   const sim::World& world,
                                                   const sim::Scenario& scenario,
                                                   const sim::RunSummary& summary,
                                                   const std::filesystem::path& dir,
                                                   std::string& message);

}  // namespace ppfc::plot
