#pragma once
// The true surface as MuJoCo geometry (docs/simulation.md "The MuJoCo plant"): static
// geoms of the world body, in their own geom group, that the distance sensor's mj_ray
// and the tool's contact see.
//   - plane: a plane geom (infinite);
//   - cylinder: a cylinder geom, half-length kCylinderHalfLength (ppfc's is infinite);
//   - ellipsoid: an ellipsoid geom (the whole ellipsoid; ppfc's rays hit it too);
//   - fillet: two plane geoms, one per plate (the union of their half-spaces is the
//     solid, exactly as ppfc's);
//   - mesh: a mesh asset with the MeshSurface's vertices and triangles (MuJoCo stores
//     them in single precision: rays agree to ~1e-7 m; contacts use its convex hull);
//   - transformed: the base's geoms moved by the transform (the calibration error).
// Other surfaces (a point cloud) have none: mjcf_surface returns false.
#include <string>

#include "ppfc/sim/surface.hpp"

namespace ppfc::sim {

inline constexpr double kCylinderHalfLength = 1.0;  // [m] beyond the arm's reach
inline constexpr int kSurfaceGeomGroup = 3;         // mj_ray casts on this group only

struct MujocoSurfaceXml {
  std::string assets;  // inside <asset>
  std::string geoms;   // inside <worldbody>
};

/// The geoms of `surface` (named "surface_<k>"), with `geom_attributes` (contact
/// parameters) on each; false if the surface has no MuJoCo form.
[[nodiscard]] bool mjcf_surface(const Surface& surface, const std::string& geom_attributes,
                                MujocoSurfaceXml& out);

}  // namespace ppfc::sim
