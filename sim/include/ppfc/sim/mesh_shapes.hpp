#pragma once
// Meshes and scans the project makes itself (tests, benchmarks, the forearm scenario;
// docs/mesh.md): every vertex lies exactly on the analytic surface, so a mesh's error
// is its chordal error only.
#include <Eigen/Core>

#include <cstdint>

#include "ppfc/sim/mesh.hpp"

namespace ppfc::sim {

/// An open tube (no caps): radius R about the axis through `center` along unit `axis`,
/// `length` long, `around` x `along` quads split in two triangles. Chordal error
/// R (1 - cos(pi / around)).
[[nodiscard]] TriangleMesh make_cylinder_mesh(double radius, const Eigen::Vector3d& center,
                                              const Eigen::Vector3d& axis, double length,
                                              int around, int along);
/// A closed sphere from a cube whose faces are split into n x n quads, projected onto
/// the sphere (no poles; 12 n^2 triangles).
[[nodiscard]] TriangleMesh make_sphere_mesh(const Eigen::Vector3d& center, double radius, int n);

/// The forearm-like tube (docs/mesh.md): axis along y through `center`, elliptic
/// section with semi-axes (a, b) = (0.045, 0.035) m along (x, z) tapering linearly by
/// 15 % from y = -L/2 to +L/2 (L = 0.2 m), and two Gaussian bulges of the radius (a
/// muscle on top, +6 %, and a smaller one on the side, +4 %). `around` x `along` quads.
[[nodiscard]] TriangleMesh make_forearm_mesh(const Eigen::Vector3d& center, int around = 512,
                                             int along = 320);

/// A partial scan of `mesh` seen from above (+z): rays straight down on a grid of
/// `spacing` over the x-y rectangle [x0, x1] x [y0, y1]; each hit moved by isotropic
/// Gaussian noise of standard deviation `noise` (seeded std::mt19937_64). No normals.
[[nodiscard]] PointCloud scan_from_above(const TriangleMesh& mesh, double x0, double x1, double y0,
                                         double y1, double spacing, double noise,
                                         std::uint64_t seed);

}  // namespace ppfc::sim
