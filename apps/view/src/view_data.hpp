#pragma once
// The data of view.html (internal to ppfc_view): what the page's script draws, as JSON.
#include <nlohmann/json.hpp>

#include "ppfc/sim/scenario.hpp"
#include "ppfc/sim/world.hpp"
#include "ppfc/view/view.hpp"
#include "run_files.hpp"

namespace ppfc::view {

/// Lengths in mm relative to `origin` (the path's centroid), angles in degrees, times in
/// s; NaN (no reading) becomes null. Keys: meta, summary, origin, path, frames (t, p, n,
/// lateral, axis, height, every `stride`-th period), robot (joint-frame points per frame),
/// surfaces (nominal, true: grids of ray-cast points, null where a ray missed).
nlohmann::json view_data(const sim::Scenario& scenario, const sim::World& world, const RunLog& log,
                         const nlohmann::json& summary, const ViewOptions& options);

/// The log columns view_data reads, for a chain of `num_joints` joints.
std::vector<std::string> view_columns(int num_joints);

}  // namespace ppfc::view
