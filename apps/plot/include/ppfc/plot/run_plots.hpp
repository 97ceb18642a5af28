#pragma once
// The SVG plots of one closed-loop run (`ppfc simulate --out DIR`): desired vs executed
// path, errors and layer height over time, solve-time histogram.
#include <filesystem>
#include <string>
#include <vector>

#include "ppfc/sim/closed_loop.hpp"

namespace ppfc::plot {

// Returns the files written; an empty list and a warning in `message` when gnuplot is
// unavailable or fails.
std::vector<std::filesystem::path> write_run_plots(const std::vector<sim::PeriodRecord>& records,
                                                   const sim::World& world,
                                                   const sim::RunSummary& summary,
                                                   const std::filesystem::path& dir,
                                                   std::string& message);

}  // namespace ppfc::plot
