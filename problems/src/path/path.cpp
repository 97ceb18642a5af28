// Path construction and validation, per-segment precomputation (method.md section 3)
// and the local geometry at a point with k frozen (eqs. 7, 10-11).
#include "ppfc/problems/path.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <utility>

namespace ppfc::problems {

Eigen::Vector3d rotate(const Eigen::Vector3d& axis, double angle, const Eigen::Vector3d& v) {
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  return c * v + s * axis.cross(v) + ((1.0 - c) * axis.dot(v)) * axis;
}

Eigen::Matrix3d rotation_matrix(const Eigen::Vector3d& axis, double angle) {
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  Eigen::Matrix3d k;
  k << 0.0, -axis.z(), axis.y(), axis.z(), 0.0, -axis.x(), -axis.y(), axis.x(), 0.0;
  return c * Eigen::Matrix3d::Identity() + s * k + (1.0 - c) * (axis * axis.transpose());
}

Eigen::Vector3d perpendicular_unit(const Eigen::Vector3d& v) {
  Eigen::Index smallest = 0;
  for (Eigen::Index i = 1; i < 3; ++i) {
    if (std::abs(v(i)) < std::abs(v(smallest))) smallest = i;
  }
  return v.cross(Eigen::Vector3d::Unit(smallest)).normalized();
}

namespace {

// Describes where point i came from, for error messages.
class Origin {
 public:
  Origin(std::string_view source, std::span<const std::size_t> lines)
      : source_(source), lines_(lines) {}

  [[nodiscard]] std::string point(std::size_t i) const {
    std::ostringstream os;
    os << source_;
    if (i < lines_.size()) os << ':' << lines_[i];
    os << ": point " << i;
    if (i < lines_.size()) os << " (line " << lines_[i] << ')';
    return os.str();
  }

  [[nodiscard]] std::string segment(std::size_t k) const {
    std::ostringstream os;
    os << source_;
    if (k + 1 < lines_.size()) os << ':' << lines_[k + 1];
    os << ": segment " << k << " from point " << k;
    if (k < lines_.size()) os << " (line " << lines_[k] << ')';
    os << " to point " << k + 1;
    if (k + 1 < lines_.size()) os << " (line " << lines_[k + 1] << ')';
    return os.str();
  }

  [[nodiscard]] std::string_view source() const { return source_; }

 private:
  std::string_view source_;
  std::span<const std::size_t> lines_;
};

[[noreturn]] void fail(const std::string& where, const std::string& what) {
  throw PathError(where + ": " + what);
}

std::string str(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

}  // namespace

namespace detail {

Path build_path(std::vector<Eigen::Vector3d> points, std::vector<Eigen::Vector3d> axes,
                const PathOptions& options, std::string_view source,
                std::span<const std::size_t> lines) {
  const Origin origin(source, lines);
  const std::string src(source);
  if (!(options.min_segment_length > 0.0) || !(options.min_axis_length > 0.0) ||
      !(options.antiparallel_tolerance > 0.0) || !(options.parallel_tolerance >= 0.0) ||
      !(options.min_mid_axis_projection > 0.0)) {
    fail(src,
         "invalid PathOptions (min_segment_length, min_axis_length, "
         "antiparallel_tolerance and min_mid_axis_projection must be > 0, "
         "parallel_tolerance >= 0)");
  }
  if (points.size() != axes.size()) {
    fail(src,
         std::to_string(points.size()) + " points but " + std::to_string(axes.size()) + " axes");
  }
  if (points.size() < 2) {
    fail(src, "a path needs at least 2 points, got " + std::to_string(points.size()));
  }

  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) fail(origin.point(i), "non-finite point coordinate");
    if (!axes[i].allFinite()) fail(origin.point(i), "non-finite axis component");
    const double len = axes[i].norm();
    if (!std::isfinite(len)) fail(origin.point(i), "axis length overflows");
    if (len < options.min_axis_length) {
      fail(origin.point(i), "axis length " + str(len) + " < min_axis_length " +
                                str(options.min_axis_length) + " (zero axis)");
    }
    axes[i] /= len;
  }

  Path path;
  path.segments_.resize(points.size() - 1);
  double arc = 0.0;
  for (std::size_t k = 0; k + 1 < points.size(); ++k) {
    Segment& seg = path.segments_[k];
    seg.p = points[k];
    seg.n = axes[k];
    seg.n_next = axes[k + 1];
    const Eigen::Vector3d d = points[k + 1] - points[k];
    seg.length = d.norm();
    if (!std::isfinite(seg.length)) fail(origin.segment(k), "segment length overflows");
    if (seg.length < options.min_segment_length) {
      fail(origin.segment(k), "segment length " + str(seg.length) + " m < min_segment_length " +
                                  str(options.min_segment_length) +
                                  " m (duplicate consecutive points?)");
    }
    seg.e = d / seg.length;

    const Eigen::Vector3d c = seg.n.cross(seg.n_next);
    const double s = c.norm();
    const double theta = std::atan2(s, seg.n.dot(seg.n_next));
    if (std::numbers::pi - theta < options.antiparallel_tolerance) {
      fail(origin.segment(k), "consecutive axes are antiparallel (angle " + str(theta) +
                                  " rad); the rotation between them is undefined");
    }
    if (theta < options.parallel_tolerance || s == 0.0) {
      seg.theta = 0.0;
      seg.r = perpendicular_unit(seg.n);
    } else {
      seg.theta = theta;
      seg.r = c / s;
    }

    const Eigen::Vector3d mid = rotate(seg.r, 0.5 * seg.theta, seg.n);
    const Eigen::Vector3d proj = mid - seg.e.dot(mid) * seg.e;
    const double proj_len = proj.norm();
    if (proj_len < options.min_mid_axis_projection) {
      fail(origin.segment(k), "the mid axis is along the segment direction (|projection| " +
                                  str(proj_len) + " < min_mid_axis_projection " +
                                  str(options.min_mid_axis_projection) +
                                  "); the local plane is undefined");
    }
    seg.n_mid = proj / proj_len;
    seg.w = seg.e.cross(seg.n_mid);
    seg.switch_normal = seg.e;
    seg.arc_start = arc;
    arc += seg.length;
  }
  path.length_ = arc;
  path.points_ = std::move(points);
  path.axes_ = std::move(axes);
  path.options_ = options;
  return path;
}

}  // namespace detail

const char* to_string(SegmentSwitching switching) {
  return switching == SegmentSwitching::kBisector ? "bisector" : "end_plane";
}

SegmentSwitching segment_switching_from_string(const std::string& name) {
  if (name == "end_plane") return SegmentSwitching::kEndPlane;
  if (name == "bisector") return SegmentSwitching::kBisector;
  throw std::invalid_argument("unknown segment switching \"" + name +
                              "\" (known: end_plane, bisector)");
}

void Path::set_segment_switching(SegmentSwitching switching) {
  switching_ = switching;
  for (std::size_t k = 0; k < segments_.size(); ++k) {
    Segment& seg = segments_[k];
    seg.switch_normal = seg.e;
    if (switching == SegmentSwitching::kBisector && k + 1 < segments_.size()) {
      const Eigen::Vector3d b = seg.e + segments_[k + 1].e;
      // |e_k + e_k+1| = 2 cos(turn / 2): below 0.1 the path turns back by > ~174 degrees
      // and the bisecting plane would be almost along the segment.
      if (b.norm() > 0.1) {
        // The plane also contains the corner's axis n_d,k+1: the tool's offset along its
        // axis (the external controller's DoF: the calibration error, the layer height)
        // must not move the switch. On a curved surface the chords dip below the tangent
        // plane, and 3 mm above a 3.8 mm chord on r = 50 mm shifted the switch 0.13 mm
        // past the corner: the tool overshot it and chattered (docs/path.md).
        const Eigen::Vector3d& n = seg.n_next;
        const Eigen::Vector3d bt = b - b.dot(n) * n;
        seg.switch_normal = bt.norm() > 0.1 ? bt.normalized() : b.normalized();
      }
    }
  }
}

Path Path::from_points(std::vector<Eigen::Vector3d> points, std::vector<Eigen::Vector3d> axes,
                       const PathOptions& options) {
  return detail::build_path(std::move(points), std::move(axes), options, "from_points", {});
}

double Path::arc_length(std::size_t k, double lambda) const {
  return segment(k).arc_start + lambda;
}

Eigen::Vector3d Path::desired_point(std::size_t k, double lambda) const {
  const Segment& seg = segment(k);
  return seg.p + lambda * seg.e;
}

double Path::progress(std::size_t k, const Eigen::Vector3d& p) const {
  const Segment& seg = segment(k);
  return seg.e.dot(p - seg.p);
}

namespace {

Eigen::Vector3d axis_at_gamma(const Segment& seg, double gamma) {
  if (!(gamma > 0.0)) return seg.n;  // also NaN: keep a unit vector
  if (gamma >= 1.0) return seg.n_next;
  return rotate(seg.r, gamma * seg.theta, seg.n);
}

}  // namespace

Eigen::Vector3d Path::desired_axis(std::size_t k, double lambda) const {
  const Segment& seg = segment(k);
  return axis_at_gamma(seg, lambda / seg.length);
}

Eigen::Vector3d Path::desired_axis_at(std::size_t k, const Eigen::Vector3d& p) const {
  return desired_axis(k, progress(k, p));
}

Eigen::Matrix3d Path::desired_axis_jacobian(std::size_t k, const Eigen::Vector3d& p) const {
  return local_geometry(k, p).dn_d_dp;
}

double Path::lateral_error(std::size_t k, const Eigen::Vector3d& p) const {
  const Segment& seg = segment(k);
  return seg.w.dot(p - seg.p);
}

LocalGeometry Path::local_geometry(std::size_t k, const Eigen::Vector3d& p,
                                   AxisInterpolation interpolation) const {
  const Segment& seg = segment(k);
  LocalGeometry g;
  g.k = k;
  const Eigen::Vector3d dp = p - seg.p;
  g.lambda = seg.e.dot(dp);
  g.gamma = g.lambda / seg.length;
  g.e = seg.e;
  g.lateral_error = seg.w.dot(dp);
  g.w = seg.w;
  if (interpolation == AxisInterpolation::kBlended && std::isfinite(g.gamma)) {
    g.gamma_clamped = false;
    detail::blended_axis(*this, k, p, g.n_d, g.dn_d_dp);
    return g;
  }
  if (interpolation == AxisInterpolation::kExtrapolated && std::isfinite(g.gamma)) {
    // Eq. 7 continued beyond [0, 1]: smooth in p, so a frozen-segment solve sees no kink.
    g.gamma_clamped = false;
    g.n_d = rotate(seg.r, g.gamma * seg.theta, seg.n);
  } else {
    g.gamma_clamped = !(g.gamma >= 0.0 && g.gamma <= 1.0);
    g.n_d = axis_at_gamma(seg, g.gamma);
  }
  if (g.gamma_clamped || seg.theta == 0.0) {
    g.dn_d_dp.setZero();
  } else {
    g.dn_d_dp.noalias() = (seg.theta / seg.length) * seg.r.cross(g.n_d) * seg.e.transpose();
  }
  return g;
}

}  // namespace ppfc::problems
