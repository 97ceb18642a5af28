#pragma once
// The path planner (docs/mesh.md "Planning"): a 2-D pattern over a region of a
// surface's (u, v) parameters -- for a scanned surface the coordinates in its projection
// frame (mesh_surface.hpp) -- projected onto the surface, resampled by 3-D arc length,
// each point `height` above the surface along the smoothed normal, the desired axis the
// inward normal.
//
// Patterns over the region [c_u - W/2, c_u + W/2] x [c_v - L/2, c_v + L/2]:
//   raster  the zig-zag of raster.hpp (lines along `lines_along`, `spacing` apart);
//   spiral  the Archimedean spiral r = spacing theta / (2 pi) from the centre out to
//           min(W, L)/2 (one continuous stroke, rings `spacing` apart);
//   contour concentric rectangles from the boundary inward, `spacing` apart, each
//           run counter-clockwise from its (min u, min v) corner, joined by a step to
//           the next one's corner (corners kept exactly).
// Points of a stroke are equally spaced in 3-D arc length, at most point_spacing apart.
// Errors (std::invalid_argument): bad options, a region that leaves the surface or
// crosses a hole (no surface under some (u, v): named), a point cloud whose spacing is
// coarser than point_spacing.
#include <memory>
#include <string>

#include "ppfc/problems/path.hpp"
#include "ppfc/sim/mesh_surface.hpp"
#include "ppfc/sim/raster.hpp"

namespace ppfc::sim {

enum class PlanPattern { kRaster, kSpiral, kContour };
const char* to_string(PlanPattern pattern);                     // "raster" | "spiral" | "contour"
PlanPattern plan_pattern_from_string(const std::string& name);  // throws invalid_argument

struct PlanOptions {
  PlanPattern pattern = PlanPattern::kRaster;
  double center_u = 0.0, center_v = 0.0;  // [m] region centre in the (u, v) parameters
  double width = 0.028;                   // [m] W, extent along u
  double length = 0.028;                  // [m] L, extent along v
  double spacing = 0.002;                 // [m] between lines / rings / contours
  double point_spacing = 0.001;           // [m] largest distance between points
  double height = 0.0008;                 // [m] above the surface along its normal
  // raster only (raster.hpp): which parameter the lines follow and where they start.
  LineDirection lines_along = LineDirection::kU;
  StartCorner start_corner = StartCorner::kMinUMinV;
  // A region given as a mesh patch (a piece cut from the scan, loaded in the same
  // projection frame): when set, the raster covers the part of the (u, v) plane under the
  // patch instead of the rectangle (centre and W, L are ignored). Lines `spacing` apart
  // across the patch's extent, centred in it; each line runs over the one interval of
  // the patch under it, to the patch's outline (found by bisection to 1e-7 m), in
  // alternate directions from the start corner's side (a line under less than 1 % of a
  // point spacing of patch, a graze of the outline, is dropped). Turns are right angles
  // as on the rectangle: the step to the next line runs at the shorter line's end, and
  // the longer one gives up the difference there. Raster only; a line that crosses
  // the patch in two or more pieces (a patch not convex along the lines) is refused,
  // naming the line.
  std::shared_ptr<const Surface> region_patch;
  void validate() const;  // throws std::invalid_argument
};

/// The planned points (Raster's fields: points, inward axes, (u, v), stroke index).
[[nodiscard]] Raster plan_pattern(const Surface& surface, const PlanOptions& options);
[[nodiscard]] problems::Path plan_path(const Surface& surface, const PlanOptions& options);

/// A scanned surface from a file: .stl/.obj -> MeshSurface; .xyz -> PointCloudSurface;
/// .ply -> a mesh if it has faces, else a point cloud. `scale` multiplies coordinates.
[[nodiscard]] std::shared_ptr<const ProjectedSurface> load_scanned_surface(
    const std::string& file, const ProjectionFrame& frame, double scale = 1.0);

}  // namespace ppfc::sim
