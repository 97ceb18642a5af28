#pragma once
// The 3D page of a closed-loop run (docs/view.md): `ppfc simulate --out DIR` and
// `ppfc view DIR` write DIR/view.html, one self-contained file (three.js, the page's
// script and the run's data inlined) that works offline: the true and nominal surfaces,
// the desired path, the executed tool path coloured by an error, tool-axis glyphs, the
// robot at a chosen time, the summary figures.
#include <cstddef>
#include <filesystem>
#include <stdexcept>

#include "ppfc/problems/cost_registry.hpp"
#include "ppfc/problems/variants.hpp"
#include "ppfc/sim/world.hpp"

namespace ppfc::view {

/// A run folder that cannot be shown; the message names the file and the problem.
class ViewError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ViewOptions {
  /// Periods on the page: a longer run shows every k-th period (k = ceil(periods /
  /// max_frames)), the page says so. 2500 keeps the default run's page near 1 MB.
  std::size_t max_frames = 2500;
  /// Samples per side of each surface's grid (ray casts around the path).
  int surface_samples = 72;
};

/// Writes dir/view.html from dir/scenario.json (the resolved scenario: robot, surfaces,
/// path), dir/log.csv (the periods) and dir/summary.json, and returns its name. The
/// scenario's cost terms are checked against `registry` (a plugin's terms need it).
/// Throws ViewError naming the missing or bad file.
std::filesystem::path write_view(
    const std::filesystem::path& dir,
    const problems::CostTermRegistry& registry = problems::builtin_term_registry(),
    const ViewOptions& options = {});

/// The same for the run just made (`ppfc simulate`): its scenario and the world it was
/// built from (chain, path, surfaces: nothing is loaded or rebuilt, which matters for a
/// scanned surface); reads summary.json and log.csv from dir.
std::filesystem::path write_view(const std::filesystem::path& dir, const sim::Scenario& scenario,
                                 const sim::World& world, const ViewOptions& options = {});

}  // namespace ppfc::view
