#pragma once
// Surfaces of the simulated world (docs/method.md section 8, docs/scenario.md): the
// skin the print head works on. Each shape has
//   - a parametrisation point(u, v) / normal(u, v) (metres; documented per shape),
//   - an analytic ray intersection (first hit with t >= 0),
//   - a signed distance (> 0 outside, exact or a documented approximation),
//   - an outward unit normal anywhere near the surface (normal_at(p)).
// TransformedSurface moves any surface by a rigid transform; calibration_error() builds
// the transform that turns the nominal surface (the one the path was generated from)
// into the TRUE surface the sensor sees.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>

namespace ppfc::sim {

/// Thrown for invalid surface parameters (non-positive radius, zero direction, ...).
class SurfaceError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// The rectangle of (u, v) on which point(u, v) is defined (may be infinite).
struct ParameterDomain {
  double u_min = -1e300;
  double u_max = 1e300;
  double v_min = -1e300;
  double v_max = 1e300;
  [[nodiscard]] bool contains(double u, double v) const {
    return u >= u_min && u <= u_max && v >= v_min && v <= v_max;
  }
};

class Surface {
 public:
  virtual ~Surface() = default;
  Surface() = default;
  Surface(const Surface&) = default;
  Surface& operator=(const Surface&) = default;
  Surface(Surface&&) = default;
  Surface& operator=(Surface&&) = default;

  /// "plane", "cylinder", "ellipsoid" or "transformed".
  [[nodiscard]] virtual std::string_view kind() const = 0;
  /// The point of parameters (u, v) (see each shape for their meaning).
  [[nodiscard]] virtual Eigen::Vector3d point(double u, double v) const = 0;
  /// The outward unit normal at point(u, v).
  [[nodiscard]] virtual Eigen::Vector3d normal(double u, double v) const = 0;
  /// Where (u, v) is valid; point()/normal() outside it are undefined.
  [[nodiscard]] virtual ParameterDomain domain() const = 0;
  /// The outward unit normal of the level set through p (the surface normal for p on
  /// the surface; the gradient direction of the signed distance elsewhere).
  [[nodiscard]] virtual Eigen::Vector3d normal_at(const Eigen::Vector3d& p) const = 0;
  /// Signed distance of p (> 0 outside, < 0 inside); see each shape for exactness.
  [[nodiscard]] virtual double signed_distance(const Eigen::Vector3d& p) const = 0;
  /// First intersection of the ray origin + t direction, t >= 0 (direction need not be
  /// unit; t is in units of |direction|). On a hit, sets t, the point and the outward
  /// unit normal there and returns true; otherwise leaves them unchanged.
  [[nodiscard]] virtual bool intersect_ray(const Eigen::Vector3d& origin,
                                           const Eigen::Vector3d& direction, double& t,
                                           Eigen::Vector3d& point,
                                           Eigen::Vector3d& normal) const = 0;
  [[nodiscard]] virtual std::unique_ptr<Surface> clone() const = 0;
};

/// The geometry of a shape (its point, normals, domain, distance and ray intersection),
/// specialised in the source file that implements the shape.
template <class Shape>
struct SurfaceGeometry;

/// The Surface of every shape: `Shape` holds the parameters, their accessors and its
/// `kKind`, SurfaceGeometry<Shape> the geometry. Each shape is instantiated once, in its
/// source file (extern template below).
template <class Shape>
class BasicSurface final : public Surface, public Shape {
 public:
  using Shape::Shape;
  [[nodiscard]] std::string_view kind() const override { return Shape::kKind; }
  [[nodiscard]] Eigen::Vector3d point(double u, double v) const override;
  [[nodiscard]] Eigen::Vector3d normal(double u, double v) const override;
  [[nodiscard]] ParameterDomain domain() const override;
  [[nodiscard]] Eigen::Vector3d normal_at(const Eigen::Vector3d& p) const override;
  [[nodiscard]] double signed_distance(const Eigen::Vector3d& p) const override;
  [[nodiscard]] bool intersect_ray(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                                   double& t, Eigen::Vector3d& point,
                                   Eigen::Vector3d& normal) const override;
  [[nodiscard]] std::unique_ptr<Surface> clone() const override {
    return std::make_unique<BasicSurface>(*this);
  }
};

/// The plane through `origin` with unit normal `normal` (outward = the side it points
/// to). Parameters: point(u, v) = origin + u e_u + v e_v with (e_u, e_v, normal) right
/// handed, e_u = the unit projection of `u_direction` onto the plane (default x; y if x
/// is (nearly) along the normal). u, v are arc lengths in metres. Exact distance.
class PlaneShape {
 public:
  static constexpr std::string_view kKind = "plane";
  PlaneShape(const Eigen::Vector3d& origin, const Eigen::Vector3d& normal,
             const Eigen::Vector3d& u_direction = Eigen::Vector3d::UnitX());

  [[nodiscard]] const Eigen::Vector3d& origin() const { return origin_; }
  [[nodiscard]] const Eigen::Vector3d& unit_normal() const { return normal_; }
  [[nodiscard]] const Eigen::Vector3d& e_u() const { return e_u_; }
  [[nodiscard]] const Eigen::Vector3d& e_v() const { return e_v_; }

 private:
  friend struct SurfaceGeometry<PlaneShape>;
  Eigen::Vector3d origin_, normal_, e_u_, e_v_;
};
using Plane = BasicSurface<PlaneShape>;
extern template class BasicSurface<PlaneShape>;

/// An infinite circular cylinder ("forearm"): radius R, axis through `axis_point` with
/// unit direction a = `axis_direction`; `reference_direction` r (projected
/// perpendicular to a) is the direction of u = 0 (default +z: the top of a horizontal
/// arm). With b = a x r: point(u, v) = c + v a + R (cos(u/R) r + sin(u/R) b), so u is
/// the arc length around the circumference and v the position along the axis (both
/// metres, an isometric parametrisation). Outside = away from the axis; exact distance.
class CylinderShape {
 public:
  static constexpr std::string_view kKind = "cylinder";
  CylinderShape(double radius, const Eigen::Vector3d& axis_point,
                const Eigen::Vector3d& axis_direction,
                const Eigen::Vector3d& reference_direction = Eigen::Vector3d::UnitZ());

  [[nodiscard]] double radius() const { return radius_; }
  [[nodiscard]] const Eigen::Vector3d& axis_point() const { return c_; }
  [[nodiscard]] const Eigen::Vector3d& axis_direction() const { return a_; }

 private:
  friend struct SurfaceGeometry<CylinderShape>;
  double radius_;
  Eigen::Vector3d c_, a_, r_, b_;
};
using Cylinder = BasicSurface<CylinderShape>;
extern template class BasicSurface<CylinderShape>;

/// An ellipsoid (skin-like patch): centre c, semi-axes (s_x, s_y, s_z) along the columns
/// of `orientation` (a rotation; identity by default). The patch is the upper half
/// (local z > 0) as a height field over the local x-y plane:
///   point(u, v) = c + R (u, v, s_z sqrt(1 - u^2/s_x^2 - v^2/s_y^2)),
/// so (u, v) are the local x, y coordinates in metres (NOT arc length; the raster
/// resamples its lines by arc length, see raster.hpp). Domain: u^2/s_x^2 + v^2/s_y^2 < 1
/// (reported as the bounding rectangle shrunk by 1e-9; point() is NaN outside the
/// ellipse). Outside = outside the ellipsoid.
/// signed_distance is the first-order approximation k0 (k0 - 1) / k1 with
/// k0 = |x / s|, k1 = |x / s^2| (x local): exact on the surface, correct in sign
/// everywhere, with a relative error O(d / min s) near it; exact for a sphere.
class EllipsoidShape {
 public:
  static constexpr std::string_view kKind = "ellipsoid";
  EllipsoidShape(const Eigen::Vector3d& center, const Eigen::Vector3d& semi_axes,
                 const Eigen::Matrix3d& orientation = Eigen::Matrix3d::Identity());

  [[nodiscard]] const Eigen::Vector3d& center() const { return c_; }
  [[nodiscard]] const Eigen::Vector3d& semi_axes() const { return s_; }

 private:
  friend struct SurfaceGeometry<EllipsoidShape>;
  Eigen::Vector3d c_, s_;
  Eigen::Matrix3d R_;
};
using Ellipsoid = BasicSurface<EllipsoidShape>;
extern template class BasicSurface<EllipsoidShape>;

/// `base` moved by the rigid transform T (world <- base frame): point = T base.point,
/// normals rotated, rays and distances mapped through T^-1 (distances are preserved).
class TransformedSurfaceShape {
 public:
  static constexpr std::string_view kKind = "transformed";
  TransformedSurfaceShape(std::shared_ptr<const Surface> base, const Eigen::Isometry3d& transform);

  [[nodiscard]] const Surface& base() const { return *base_; }
  [[nodiscard]] const Eigen::Isometry3d& transform() const { return T_; }

 private:
  friend struct SurfaceGeometry<TransformedSurfaceShape>;
  std::shared_ptr<const Surface> base_;
  Eigen::Isometry3d T_;
  Eigen::Isometry3d T_inv_;
};
using TransformedSurface = BasicSurface<TransformedSurfaceShape>;
extern template class BasicSurface<TransformedSurfaceShape>;

/// The rigid camera-to-robot calibration error (docs/scenario.md "calibration"): a
/// rotation of `rotation_deg` degrees about the unit axis `rotation_axis` through the
/// point `pivot`, followed by a translation of `translation_mm` millimetres along the
/// unit `translation_direction`:
///   T x = pivot + R (x - pivot) + translation_mm 1e-3 d.
/// The true surface is TransformedSurface(nominal, T). Directions are normalised; zero
/// directions throw SurfaceError (unless the corresponding magnitude is 0).
[[nodiscard]] Eigen::Isometry3d calibration_error(double translation_mm, double rotation_deg,
                                                  const Eigen::Vector3d& translation_direction,
                                                  const Eigen::Vector3d& rotation_axis,
                                                  const Eigen::Vector3d& pivot);
/// Two unit directions drawn uniformly on the sphere from a seeded std::mt19937_64
/// (first: translation direction, second: rotation axis), for randomised calibration
/// errors ("random_directions" in the scenario). Deterministic for a given seed.
struct CalibrationDirections {
  Eigen::Vector3d translation_direction;
  Eigen::Vector3d rotation_axis;
};
[[nodiscard]] CalibrationDirections random_calibration_directions(unsigned long long seed);

/// Angle in degrees between two (not necessarily unit) vectors, robust near 0 and 180.
[[nodiscard]] double angle_between_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

}  // namespace ppfc::sim
