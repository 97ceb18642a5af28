#pragma once
// Surfaces from scans behind the Surface interface (docs/mesh.md): a triangle mesh
// (MeshSurface, Embree's BVH for rays and closest points) and a point cloud
// (PointCloudSurface, a nanoflann kd-tree and an implicit surface through the points).
//
// The (u, v) parametrisation of both is a projection onto a plane frame
// (ProjectionFrame: origin o, unit normal n towards the side the surface is seen from,
// e_u, e_v = n x e_u): point(u, v) is the first hit of the ray that starts above the
// surface at o + u e_u + v e_v + H n and runs along -n (H clears the bounding box), so
// (u, v) are the in-plane coordinates in metres of the point seen from the frame (the
// analytic ellipsoid's parametrisation, NOT arc length); normal(u, v) is the smoothed
// normal there. Where the ray misses (off the surface, a hole) point() is NaN. domain()
// is the bounding box's projection.
#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <string_view>
#include <vector>

#include "ppfc/sim/mesh.hpp"
#include "ppfc/sim/surface.hpp"

namespace ppfc::sim {

struct ProjectionFrame {
  Eigen::Vector3d origin{Eigen::Vector3d::Zero()};
  Eigen::Vector3d normal{Eigen::Vector3d::UnitZ()};       // towards the viewer (outward)
  Eigen::Vector3d u_direction{Eigen::Vector3d::UnitX()};  // projected into the plane: e_u
};

/// point()/normal()/domain() by projection (above); the shape's rays and normals do the rest.
class ProjectedSurface : public Surface {
 public:
  [[nodiscard]] Eigen::Vector3d point(double u, double v) const override;
  [[nodiscard]] Eigen::Vector3d normal(double u, double v) const override;
  [[nodiscard]] ParameterDomain domain() const override;
  [[nodiscard]] const Eigen::Vector3d& e_u() const { return e_u_; }
  [[nodiscard]] const Eigen::Vector3d& e_v() const { return e_v_; }
  [[nodiscard]] const Eigen::Vector3d& frame_normal() const { return n_; }
  [[nodiscard]] const Eigen::Vector3d& frame_origin() const { return o_; }
  /// (u, v) of a point (its projection onto the frame).
  [[nodiscard]] Eigen::Vector2d project(const Eigen::Vector3d& p) const;

 protected:
  /// Throws SurfaceError for a zero normal or a u direction along it; `lo`, `hi`: the
  /// bounding box of the surface.
  void set_frame(const ProjectionFrame& frame, const Eigen::Vector3d& lo,
                 const Eigen::Vector3d& hi);

 private:
  Eigen::Vector3d o_, n_, e_u_, e_v_;
  ParameterDomain domain_;
  double lift_ = 0.0;  // H
};

/// A triangle mesh (cleaned, mesh.hpp). Closest point: exact on the triangles (Embree's
/// point query, distances in double). Rays: Embree's BVH traversal (single precision,
/// mesh centred at its bounding box for accuracy) then t, the point and the barycentric
/// coordinates recomputed in double on the hit triangle. normal_at / hit normals: the
/// angle-weighted vertex normals interpolated barycentrically (smooth across edges).
/// signed_distance: |p - c| with the sign of (p - c) . n_s(c), c the closest point, n_s
/// the smoothed normal (exact for convex parts; on an open scan the sign is the side of
/// the nearest part). clone() shares the index (immutable, thread-safe queries).
class MeshSurface final : public ProjectedSurface {
 public:
  /// Default frame: origin at the bounding-box centre, normal +z, u along x.
  explicit MeshSurface(TriangleMesh mesh);
  MeshSurface(TriangleMesh mesh, const ProjectionFrame& frame);
  [[nodiscard]] std::string_view kind() const override { return "mesh"; }
  [[nodiscard]] Eigen::Vector3d normal_at(const Eigen::Vector3d& p) const override;
  [[nodiscard]] double signed_distance(const Eigen::Vector3d& p) const override;
  [[nodiscard]] bool intersect_ray(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                                   double& t, Eigen::Vector3d& point,
                                   Eigen::Vector3d& normal) const override;
  [[nodiscard]] std::unique_ptr<Surface> clone() const override;

  struct ClosestPoint {
    Eigen::Vector3d point;
    Eigen::Vector3d normal;  // smoothed
    double distance = 0.0;
    std::uint32_t triangle = 0;
  };
  [[nodiscard]] ClosestPoint closest_point(const Eigen::Vector3d& p) const;
  [[nodiscard]] const TriangleMesh& mesh() const;
  /// The longest edge [m] (bounds the chordal error of a mesh of a smooth surface).
  [[nodiscard]] double longest_edge() const;

  struct Index;  // Embree device and scene, vertex normals

 private:
  std::shared_ptr<const Index> index_;
};

inline constexpr int kMaxCloudNeighbours = 64;

struct PointCloudOptions {          // neighbour counts <= kMaxCloudNeighbours
  int normal_neighbours = 32;       // k of the PCA normal estimation
  int surface_neighbours = 64;      // neighbours of the implicit surface
  double smoothing_spacings = 4.5;  // sigma of the weights, in median spacings h
  /// The implicit surface exists where the nearest point is closer than this many median
  /// nearest-neighbour spacings (elsewhere: a hole or off the cloud).
  double support_spacings = 3.0;
};

/// A point cloud as the zero set of f(x) = sum_i w_i n_i . (x - p_i) / sum_i w_i over the
/// `surface_neighbours` nearest points, w_i = exp(-|x - p_i|^2 / sigma^2), sigma =
/// smoothing_spacings h (h = the median nearest-neighbour spacing): a smoothed, noise-averaging
/// surface (Hoppe-like). Normals: the file's, or PCA over `normal_neighbours` points oriented
/// consistently by propagation along a minimum spanning tree of the k-neighbour graph
/// (weights 1 - |n_i . n_j|, Hoppe et al. 1992), seeded at the point furthest along the
/// frame normal, oriented towards it. Each connected part of the graph is seeded the
/// same way. normal_at: the weighted mean normal; signed_distance: f (an approximation
/// near the cloud; beyond the support the signed distance to the nearest point); rays:
/// sphere tracing on f with a bisection on the sign change. Refuses fewer than
/// kMinCloudPoints points.
class PointCloudSurface final : public ProjectedSurface {
 public:
  explicit PointCloudSurface(PointCloud cloud, const ProjectionFrame& frame = {},
                             const PointCloudOptions& options = {});
  [[nodiscard]] std::string_view kind() const override { return "point_cloud"; }
  [[nodiscard]] Eigen::Vector3d normal_at(const Eigen::Vector3d& p) const override;
  [[nodiscard]] double signed_distance(const Eigen::Vector3d& p) const override;
  [[nodiscard]] bool intersect_ray(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                                   double& t, Eigen::Vector3d& point,
                                   Eigen::Vector3d& normal) const override;
  [[nodiscard]] std::unique_ptr<Surface> clone() const override;
  /// The median nearest-neighbour spacing h [m].
  [[nodiscard]] double spacing() const;
  [[nodiscard]] const PointCloud& cloud() const;

  struct Index;

 private:
  std::shared_ptr<const Index> index_;
};

/// Estimated, consistently oriented normals (the PCA + spanning-tree orientation above).
[[nodiscard]] std::vector<Eigen::Vector3d> estimate_normals(
    const std::vector<Eigen::Vector3d>& points, int neighbours, const Eigen::Vector3d& view);

}  // namespace ppfc::sim
