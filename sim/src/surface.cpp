#include "ppfc/sim/surface.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <utility>

#include "basic_surface.hpp"

namespace ppfc::sim {
namespace {

Eigen::Vector3d unit_or_throw(const Eigen::Vector3d& v, const char* what) {
  const double n = v.norm();
  if (!std::isfinite(n) || n < 1e-12) {
    throw SurfaceError(std::string(what) + " must be a finite non-zero vector");
  }
  return v / n;
}

void check_point(const Eigen::Vector3d& p, const char* what) {
  if (!p.allFinite()) throw SurfaceError(std::string(what) + " must be finite");
}

// Smallest root t >= 0 of A t^2 + B t + C = 0 (A > 0); false if none.
bool smallest_nonnegative_root(double A, double B, double C, double& t) {
  const double disc = B * B - 4.0 * A * C;
  if (!(disc >= 0.0)) return false;
  const double sq = std::sqrt(disc);
  const double q = -0.5 * (B + (B >= 0.0 ? sq : -sq));
  double t1 = 0.0;
  double t2 = 0.0;
  if (q == 0.0) {  // B == 0 and disc == 0, hence C == 0
    t1 = t2 = 0.0;
  } else {
    t1 = q / A;
    t2 = C / q;
  }
  if (t1 > t2) std::swap(t1, t2);
  if (t1 >= 0.0) {
    t = t1;
    return true;
  }
  if (t2 >= 0.0) {
    t = t2;
    return true;
  }
  return false;
}

}  // namespace

// ---------------------------------------------------------------------------- Plane
PlaneShape::PlaneShape(const Eigen::Vector3d& origin, const Eigen::Vector3d& normal,
                       const Eigen::Vector3d& u_direction)
    : origin_(origin), normal_(unit_or_throw(normal, "plane normal")) {
  check_point(origin, "plane origin");
  Eigen::Vector3d u = u_direction - u_direction.dot(normal_) * normal_;
  if (!u.allFinite() || u.norm() < 1e-6 * std::max(1.0, u_direction.norm())) {
    const Eigen::Vector3d alt = std::abs(normal_.x()) < 0.9 ? Eigen::Vector3d::UnitX().eval()
                                                            : Eigen::Vector3d::UnitY().eval();
    u = alt - alt.dot(normal_) * normal_;
  }
  e_u_ = u.normalized();
  e_v_ = normal_.cross(e_u_);
}

template <>
struct SurfaceGeometry<PlaneShape> {
  static Eigen::Vector3d point(const PlaneShape& s, double u, double v) {
    return s.origin_ + u * s.e_u_ + v * s.e_v_;
  }
  static Eigen::Vector3d normal(const PlaneShape& s, double /*u*/, double /*v*/) {
    return s.normal_;
  }
  static Eigen::Vector3d normal_at(const PlaneShape& s, const Eigen::Vector3d& /*p*/) {
    return s.normal_;
  }
  static double signed_distance(const PlaneShape& s, const Eigen::Vector3d& p) {
    return s.normal_.dot(p - s.origin_);
  }
  static bool intersect_ray(const PlaneShape& s, const Eigen::Vector3d& origin,
                            const Eigen::Vector3d& direction, double& t, Eigen::Vector3d& point,
                            Eigen::Vector3d& normal) {
    const double den = s.normal_.dot(direction);
    const double num = s.normal_.dot(s.origin_ - origin);
    if (std::abs(den) < 1e-300) return false;
    const double tt = num / den;
    if (!(tt >= 0.0) || !std::isfinite(tt)) return false;
    t = tt;
    point = origin + tt * direction;
    normal = s.normal_;
    return true;
  }
  static ParameterDomain domain(const PlaneShape& /*s*/) { return {}; }
};
template class BasicSurface<PlaneShape>;

// ------------------------------------------------------------------------- Cylinder
CylinderShape::CylinderShape(double radius, const Eigen::Vector3d& axis_point,
                             const Eigen::Vector3d& axis_direction,
                             const Eigen::Vector3d& reference_direction)
    : radius_(radius),
      c_(axis_point),
      a_(unit_or_throw(axis_direction, "cylinder axis direction")) {
  if (!(radius > 0.0) || !std::isfinite(radius)) {
    throw SurfaceError("cylinder radius must be finite and > 0, got " + std::to_string(radius));
  }
  check_point(axis_point, "cylinder axis point");
  const Eigen::Vector3d r = reference_direction - reference_direction.dot(a_) * a_;
  if (!r.allFinite() || r.norm() < 1e-6 * std::max(1.0, reference_direction.norm())) {
    throw SurfaceError("cylinder reference direction must not be parallel to the axis");
  }
  r_ = r.normalized();
  b_ = a_.cross(r_);
}

template <>
struct SurfaceGeometry<CylinderShape> {
  static Eigen::Vector3d point(const CylinderShape& s, double u, double v) {
    return s.c_ + v * s.a_ + s.radius_ * normal(s, u, v);
  }
  static Eigen::Vector3d normal(const CylinderShape& s, double u, double /*v*/) {
    const double phi = u / s.radius_;
    return std::cos(phi) * s.r_ + std::sin(phi) * s.b_;
  }
  static ParameterDomain domain(const CylinderShape& s) {
    const double half = std::numbers::pi * s.radius_;
    return {-half, half, -1e300, 1e300};
  }
  static Eigen::Vector3d normal_at(const CylinderShape& s, const Eigen::Vector3d& p) {
    const Eigen::Vector3d w = p - s.c_;
    const Eigen::Vector3d radial = w - w.dot(s.a_) * s.a_;
    const double n = radial.norm();
    if (n < 1e-300) return s.r_;  // on the axis: any radial direction; the reference one
    return radial / n;
  }
  static double signed_distance(const CylinderShape& s, const Eigen::Vector3d& p) {
    const Eigen::Vector3d w = p - s.c_;
    return (w - w.dot(s.a_) * s.a_).norm() - s.radius_;
  }
  static bool intersect_ray(const CylinderShape& s, const Eigen::Vector3d& origin,
                            const Eigen::Vector3d& direction, double& t, Eigen::Vector3d& point,
                            Eigen::Vector3d& normal) {
    const Eigen::Vector3d w = origin - s.c_;
    const Eigen::Vector3d wp = w - w.dot(s.a_) * s.a_;
    const Eigen::Vector3d dp = direction - direction.dot(s.a_) * s.a_;
    const double A = dp.squaredNorm();
    if (!(A > 1e-300)) return false;  // parallel to the axis (or zero direction)
    const double B = 2.0 * wp.dot(dp);
    const double C = wp.squaredNorm() - s.radius_ * s.radius_;
    double tt = 0.0;
    if (!smallest_nonnegative_root(A, B, C, tt)) return false;
    t = tt;
    point = origin + tt * direction;
    normal = normal_at(s, point);
    return true;
  }
};
template class BasicSurface<CylinderShape>;

// ------------------------------------------------------------------------ Ellipsoid
EllipsoidShape::EllipsoidShape(const Eigen::Vector3d& center, const Eigen::Vector3d& semi_axes,
                               const Eigen::Matrix3d& orientation)
    : c_(center), s_(semi_axes), R_(orientation) {
  check_point(center, "ellipsoid center");
  if (!semi_axes.allFinite() || !(semi_axes.minCoeff() > 0.0)) {
    throw SurfaceError("ellipsoid semi-axes must be finite and > 0");
  }
  if (!orientation.allFinite() ||
      (orientation.transpose() * orientation - Eigen::Matrix3d::Identity()).norm() > 1e-9 ||
      orientation.determinant() < 0.0) {
    throw SurfaceError("ellipsoid orientation must be a rotation matrix");
  }
}

template <>
struct SurfaceGeometry<EllipsoidShape> {
  static Eigen::Vector3d point(const EllipsoidShape& s, double u, double v) {
    const double r2 = u * u / (s.s_.x() * s.s_.x()) + v * v / (s.s_.y() * s.s_.y());
    if (r2 > 1.0) return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
    const double z = s.s_.z() * std::sqrt(1.0 - r2);
    return s.c_ + s.R_ * Eigen::Vector3d(u, v, z);
  }
  static Eigen::Vector3d normal(const EllipsoidShape& s, double u, double v) {
    return normal_at(s, point(s, u, v));
  }
  static ParameterDomain domain(const EllipsoidShape& s) {
    return {-s.s_.x() * (1 - 1e-9), s.s_.x() * (1 - 1e-9), -s.s_.y() * (1 - 1e-9),
            s.s_.y() * (1 - 1e-9)};
  }
  static Eigen::Vector3d normal_at(const EllipsoidShape& s, const Eigen::Vector3d& p) {
    const Eigen::Vector3d x = s.R_.transpose() * (p - s.c_);
    const Eigen::Vector3d g = x.cwiseQuotient(s.s_.cwiseProduct(s.s_));
    const double n = g.norm();
    if (n < 1e-300) return s.R_.col(2);  // at the centre
    return s.R_ * (g / n);
  }
  static double signed_distance(const EllipsoidShape& s, const Eigen::Vector3d& p) {
    const Eigen::Vector3d x = s.R_.transpose() * (p - s.c_);
    const double k0 = x.cwiseQuotient(s.s_).norm();
    const double k1 = x.cwiseQuotient(s.s_.cwiseProduct(s.s_)).norm();
    if (k1 < 1e-300) return -s.s_.minCoeff();
    return k0 * (k0 - 1.0) / k1;
  }
  static bool intersect_ray(const EllipsoidShape& s, const Eigen::Vector3d& origin,
                            const Eigen::Vector3d& direction, double& t, Eigen::Vector3d& point,
                            Eigen::Vector3d& normal) {
    const Eigen::Vector3d xs = (s.R_.transpose() * (origin - s.c_)).cwiseQuotient(s.s_);
    const Eigen::Vector3d ds = (s.R_.transpose() * direction).cwiseQuotient(s.s_);
    const double A = ds.squaredNorm();
    if (!(A > 1e-300)) return false;
    double tt = 0.0;
    if (!smallest_nonnegative_root(A, 2.0 * xs.dot(ds), xs.squaredNorm() - 1.0, tt)) return false;
    t = tt;
    point = origin + tt * direction;
    normal = normal_at(s, point);
    return true;
  }
};
template class BasicSurface<EllipsoidShape>;

// --------------------------------------------------------------- TransformedSurface
TransformedSurfaceShape::TransformedSurfaceShape(std::shared_ptr<const Surface> base,
                                                 const Eigen::Isometry3d& transform)
    : base_(std::move(base)), T_(transform) {
  if (!base_) throw SurfaceError("TransformedSurface needs a base surface");
  const Eigen::Matrix3d R = T_.linear();
  if (!T_.matrix().allFinite() || (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-9 ||
      R.determinant() < 0.0) {
    throw SurfaceError("TransformedSurface needs a rigid transform (rotation + translation)");
  }
  T_inv_ = T_.inverse(Eigen::Isometry);
}
template <>
struct SurfaceGeometry<TransformedSurfaceShape> {
  static Eigen::Vector3d point(const TransformedSurfaceShape& s, double u, double v) {
    return s.T_ * s.base_->point(u, v);
  }
  static Eigen::Vector3d normal(const TransformedSurfaceShape& s, double u, double v) {
    return s.T_.linear() * s.base_->normal(u, v);
  }
  static Eigen::Vector3d normal_at(const TransformedSurfaceShape& s, const Eigen::Vector3d& p) {
    return s.T_.linear() * s.base_->normal_at(s.T_inv_ * p);
  }
  static double signed_distance(const TransformedSurfaceShape& s, const Eigen::Vector3d& p) {
    return s.base_->signed_distance(s.T_inv_ * p);
  }
  static bool intersect_ray(const TransformedSurfaceShape& s, const Eigen::Vector3d& origin,
                            const Eigen::Vector3d& direction, double& t, Eigen::Vector3d& point,
                            Eigen::Vector3d& normal) {
    double tt = 0.0;
    Eigen::Vector3d p;
    Eigen::Vector3d n;
    if (!s.base_->intersect_ray(s.T_inv_ * origin, s.T_inv_.linear() * direction, tt, p, n))
      return false;
    t = tt;
    point = s.T_ * p;
    normal = s.T_.linear() * n;
    return true;
  }
  static ParameterDomain domain(const TransformedSurfaceShape& s) { return s.base_->domain(); }
};
template class BasicSurface<TransformedSurfaceShape>;

// ------------------------------------------------------------------- calibration
Eigen::Isometry3d calibration_error(double translation_mm, double rotation_deg,
                                    const Eigen::Vector3d& translation_direction,
                                    const Eigen::Vector3d& rotation_axis,
                                    const Eigen::Vector3d& pivot) {
  if (!std::isfinite(translation_mm) || !std::isfinite(rotation_deg) || !pivot.allFinite()) {
    throw SurfaceError("calibration error: magnitudes and pivot must be finite");
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  if (rotation_deg != 0.0) {
    const Eigen::Vector3d axis = unit_or_throw(rotation_axis, "calibration rotation axis");
    R = Eigen::AngleAxisd(rotation_deg * std::numbers::pi / 180.0, axis).toRotationMatrix();
  }
  Eigen::Vector3d d = Eigen::Vector3d::Zero();
  if (translation_mm != 0.0) {
    d = unit_or_throw(translation_direction, "calibration translation direction");
  }
  T.linear() = R;
  T.translation() = pivot - R * pivot + 1e-3 * translation_mm * d;
  return T;
}

CalibrationDirections random_calibration_directions(unsigned long long seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  auto draw = [&]() {
    for (;;) {
      Eigen::Vector3d v;
      for (int i = 0; i < 3; ++i) v[i] = normal(rng);
      if (v.norm() > 1e-6) return Eigen::Vector3d(v.normalized());
    }
  };
  CalibrationDirections out;
  out.translation_direction = draw();
  out.rotation_axis = draw();
  return out;
}

double angle_between_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / std::numbers::pi;
}

}  // namespace ppfc::sim
