#pragma once
// Raster (zig-zag) print paths on a surface (docs/scenario.md "path.raster").
//
// The printed area is the rectangle [u_c - W/2, u_c + W/2] x [v_c - L/2, v_c + L/2] of
// the surface parameters (metres; arc lengths for the plane and the cylinder, see
// surface.hpp), W = area_width along the raster lines, L = area_length across them.
// Lines are line_spacing apart (the last one exactly at the far edge: the spacing is
// L / ceil(L / line_spacing) <= line_spacing); along a line, points are equally spaced
// in 3-D arc length on the surface, at most point_spacing (1 + 1e-4) apart, both line ends
// included. Consecutive lines run in opposite directions (zig-zag), starting at
// start_corner. Each point lies `height` above the surface along its outward normal;
// its desired tool axis n_d is the INWARD normal (the tool points at the surface).
#include <Eigen/Core>

#include <string>
#include <vector>

#include "ppfc/problems/path.hpp"
#include "ppfc/sim/surface.hpp"

namespace ppfc::sim {

enum class StartCorner { kMinUMinV, kMaxUMinV, kMinUMaxV, kMaxUMaxV };
const char* to_string(StartCorner corner);                      // "min_u_min_v", ...
StartCorner start_corner_from_string(const std::string& name);  // throws invalid_argument

/// Which parameter the raster lines follow.
enum class LineDirection { kU, kV };
const char* to_string(LineDirection direction);                     // "u" | "v"
LineDirection line_direction_from_string(const std::string& name);  // throws invalid_argument

struct RasterOptions {
  double area_width = 0.028;     // [m] extent along the lines
  double area_length = 0.028;    // [m] extent across the lines
  double line_spacing = 0.002;   // [m] maximum distance between lines
  double point_spacing = 0.001;  // [m] maximum distance between points on a line
  double height = 0.0008;        // [m] print height above the surface (along the normal)
  double center_u = 0.0;         // [m] centre of the area in the surface parameters
  double center_v = 0.0;
  StartCorner start_corner = StartCorner::kMinUMinV;
  LineDirection lines_along = LineDirection::kU;

  /// Throws std::invalid_argument naming the first bad value (sizes, spacings > 0,
  /// height >= 0, all finite).
  void validate() const;
};

/// A raster before it becomes a Path: the points, their axes, their surface parameters
/// and the line each point belongs to.
struct Raster {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3d> axes;  // unit, inward normals
  std::vector<Eigen::Vector2d> uv;    // (u, v) of each point
  std::vector<int> line;              // 0-based line index of each point
  int num_lines = 0;
  double line_spacing = 0.0;  // actual spacing used
};

/// Builds the raster. Throws std::invalid_argument for bad options or an area outside
/// the surface's parameter domain.
[[nodiscard]] Raster generate_raster(const Surface& surface, const RasterOptions& options = {});
/// The raster as a ppfc::problems::Path (Path::from_points).
[[nodiscard]] problems::Path generate_raster_path(const Surface& surface,
                                                  const RasterOptions& options = {});

/// Surface area [m^2] of the rectangle of parameters the raster covers (numerical
/// integral of |p_u x p_v|; exact W L for the plane and the cylinder).
[[nodiscard]] double raster_area(const Surface& surface, const RasterOptions& options = {});
/// The point of the surface at the centre of the raster area (the default pivot of the
/// calibration error).
[[nodiscard]] Eigen::Vector3d raster_center(const Surface& surface,
                                            const RasterOptions& options = {});

/// The largest angle [deg] between any two desired axes of the path.
[[nodiscard]] double max_axis_variation_deg(const problems::Path& path);

}  // namespace ppfc::sim
