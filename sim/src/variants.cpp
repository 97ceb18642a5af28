#include "ppfc/sim/variants.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "basic_surface.hpp"
#include "ppfc/problems/variants.hpp"
#include "ppfc/sim/closed_loop.hpp"

namespace ppfc::sim {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

Eigen::Vector3d unit(const Eigen::Vector3d& v, const char* what) {
  const double n = v.norm();
  if (!std::isfinite(n) || n < 1e-12) {
    throw SurfaceError(std::string(what) + " must be a finite non-zero vector");
  }
  return v / n;
}

}  // namespace

// --------------------------------------------------------------------------- Fillet
FilletShape::FilletShape(const Eigen::Vector3d& origin, const Eigen::Vector3d& joint_direction,
                         const Eigen::Vector3d& bisector)
    : o_(origin), a_(unit(joint_direction, "fillet joint_direction")) {
  if (!origin.allFinite()) throw SurfaceError("fillet origin must be finite");
  const Eigen::Vector3d b = bisector - bisector.dot(a_) * a_;
  if (b.norm() < 1e-6 * std::max(1.0, bisector.norm())) {
    throw SurfaceError("fillet bisector must not be parallel to joint_direction");
  }
  b_ = b.normalized();
  const double q = 0.25 * std::numbers::pi;
  n1_ = problems::rotate(a_, q, b_);
  n2_ = problems::rotate(a_, -q, b_);
  t1_ = a_.cross(n1_);
  if (t1_.dot(b_) < 0.0) t1_ = -t1_;
  t2_ = a_.cross(n2_);
  if (t2_.dot(b_) < 0.0) t2_ = -t2_;
}

template <>
struct SurfaceGeometry<FilletShape> {
  static Eigen::Vector3d point(const FilletShape& s, double u, double v) {
    return s.o_ + u * s.a_ + (v >= 0.0 ? v * s.t1_ : -v * s.t2_);
  }
  static Eigen::Vector3d normal(const FilletShape& s, double /*u*/, double v) {
    return v >= 0.0 ? s.n1_ : s.n2_;
  }
  static Eigen::Vector3d normal_at(const FilletShape& s, const Eigen::Vector3d& p) {
    return s.n1_.dot(p - s.o_) <= s.n2_.dot(p - s.o_) ? s.n1_ : s.n2_;
  }
  static double signed_distance(const FilletShape& s, const Eigen::Vector3d& p) {
    return std::min(s.n1_.dot(p - s.o_), s.n2_.dot(p - s.o_));
  }
  static bool intersect_ray(const FilletShape& s, const Eigen::Vector3d& origin,
                            const Eigen::Vector3d& direction, double& t, Eigen::Vector3d& point,
                            Eigen::Vector3d& normal) {
    double best = std::numeric_limits<double>::infinity();
    Eigen::Vector3d best_normal = s.n1_;
    const Eigen::Vector3d* normals[2] = {&s.n1_, &s.n2_};
    for (int i = 0; i < 2; ++i) {
      const Eigen::Vector3d& ni = *normals[i];
      const Eigen::Vector3d& nj = *normals[1 - i];
      const double denom = ni.dot(direction);
      if (std::abs(denom) < 1e-15) continue;
      const double ti = -ni.dot(origin - s.o_) / denom;
      if (!(ti >= 0.0) || ti >= best) continue;
      const Eigen::Vector3d hit = origin + ti * direction;
      // On the boundary of the union of the two plates: outside (or on) the other one.
      if (nj.dot(hit - s.o_) < -1e-12 * std::max(1.0, (hit - s.o_).norm())) continue;
      best = ti;
      best_normal = ni;
    }
    if (!std::isfinite(best)) return false;
    t = best;
    point = origin + best * direction;
    normal = best_normal;
    return true;
  }
  static ParameterDomain domain(const FilletShape& /*s*/) { return {}; }
};
template class BasicSurface<FilletShape>;

void FilletPathOptions::validate() const {
  auto bad = [](const char* what) { throw std::invalid_argument(what); };
  if (!(std::isfinite(length) && length > 0.0)) bad("fillet path: length must be > 0");
  if (!std::isfinite(start)) bad("fillet path: start must be finite");
  if (!(std::isfinite(point_spacing) && point_spacing > 0.0)) {
    bad("fillet path: point_spacing must be > 0");
  }
  if (!(std::isfinite(height) && height >= 0.0)) bad("fillet path: height must be >= 0");
}

problems::Path generate_fillet_path(const Fillet& fillet, const FilletPathOptions& o) {
  o.validate();
  const int segments = std::max(1, static_cast<int>(std::ceil(o.length / o.point_spacing - 1e-9)));
  std::vector<Eigen::Vector3d> points, axes;
  for (int i = 0; i <= segments; ++i) {
    const double s = o.start + o.length * static_cast<double>(i) / segments;
    points.push_back(fillet.origin() + s * fillet.joint_direction() + o.height * fillet.bisector());
    axes.push_back(-fillet.bisector());
  }
  return problems::Path::from_points(std::move(points), std::move(axes));
}

// ---------------------------------------------------------------- contact force sensor
namespace {
SensorOptions wide_ray() {
  SensorOptions s;
  s.noise_std = 0.0;
  s.min_range = -1.0;
  s.max_range = 1.0;
  s.report_penetration = true;
  return s;
}
}  // namespace

ContactForceSensor::ContactForceSensor(const Surface& true_surface,
                                       const ContactForceOptions& options)
    : surface_(&true_surface),
      options_(options),
      ray_(true_surface, wide_ray()),
      rng_(options.seed) {
  if (!(std::isfinite(options.stiffness) && options.stiffness > 0.0)) {
    throw std::invalid_argument("contact force sensor: stiffness must be > 0");
  }
  if (!(std::isfinite(options.noise_std) && options.noise_std >= 0.0)) {
    throw std::invalid_argument("contact force sensor: noise must be >= 0");
  }
}

ContactReading ContactForceSensor::measure(double time, const Eigen::Vector3d& tool_point,
                                           const Eigen::Vector3d& tool_axis) {
  std::normal_distribution<double> gauss(0.0, 1.0);
  const double noise = gauss(rng_);
  ContactReading c;
  const SensorReading r = ray_.ideal(time, tool_point, tool_axis);
  double depth = 0.0;
  if (r.valid) {
    depth = std::max(0.0, -r.true_distance);
  } else if (surface_->signed_distance(tool_point) < 0.0) {
    depth = -surface_->signed_distance(tool_point);  // no hit along n: nearest distance
  }
  c.contact = depth > 0.0;
  c.penetration = depth;
  c.force_true = options_.stiffness * depth;
  c.force = c.force_true + options_.noise_std * noise;
  return c;
}

ContactReading ContactForceSensor::measure(bool contact, double penetration, double force) {
  std::normal_distribution<double> gauss(0.0, 1.0);
  const double noise = gauss(rng_);
  ContactReading c;
  c.contact = contact;
  c.penetration = penetration;
  c.force_true = force;
  c.force = force + options_.noise_std * noise;
  return c;
}

// --------------------------------------------------------------------- process metrics
void ProcessMonitor::add(double dt, bool in_statistics, const Eigen::Vector3d& axis,
                         const Eigen::Vector3d& e, const Eigen::Vector3d& n_d, double lateral_error,
                         double arc_length, const ContactReading* contact) {
  if (!in_statistics) return;
  stats_time_ += dt;
  if (targets_.torch) {
    const auto m = problems::measure_torch_angles(axis, e, n_d);
    work_err_.push_back(m.work * kRadToDeg - targets_.work_angle_deg);
    travel_err_.push_back(m.travel * kRadToDeg - targets_.travel_angle_deg);
  }
  if (targets_.weave) {
    lateral_.push_back(lateral_error);
    arc_.push_back(arc_length);
  }
  if (targets_.cone || targets_.force) {
    const double tilt = angle_between_deg(axis, n_d);
    tilt_.push_back(tilt);
    if (targets_.cone && tilt > targets_.cone_half_angle_deg) ++outside_cone_;
  }
  if (targets_.force && contact != nullptr) {
    if (contact->contact) contact_time_ += dt;
    force_err_.push_back(contact->force_true - targets_.desired_force);
  }
}

std::map<std::string, double> ProcessMonitor::metrics() const {
  std::map<std::string, double> m;
  if (targets_.torch) {
    const Statistic w = statistic(work_err_);
    const Statistic t = statistic(travel_err_);
    m["work_angle_desired_deg"] = targets_.work_angle_deg;
    m["work_angle_error_rms_deg"] = w.rms;
    m["work_angle_error_max_deg"] = w.max_abs;
    m["travel_angle_desired_deg"] = targets_.travel_angle_deg;
    m["travel_angle_error_rms_deg"] = t.rms;
    m["travel_angle_error_max_deg"] = t.max_abs;
  }
  if (targets_.weave) {
    // Least-squares fit lateral = a sin(2 pi s / lambda) + b cos(2 pi s / lambda) + c.
    const auto n = static_cast<Eigen::Index>(lateral_.size());
    double amplitude = 0.0, phase = 0.0, residual = 0.0;
    if (n >= 3) {
      Eigen::MatrixXd A(n, 3);
      Eigen::VectorXd y(n);
      const double k = 2.0 * std::numbers::pi / (1e-3 * targets_.weave_wavelength_mm);
      for (Eigen::Index i = 0; i < n; ++i) {
        const double s = arc_[static_cast<std::size_t>(i)];
        A(i, 0) = std::sin(k * s);
        A(i, 1) = std::cos(k * s);
        A(i, 2) = 1.0;
        y[i] = lateral_[static_cast<std::size_t>(i)];
      }
      const Eigen::Vector3d c = A.colPivHouseholderQr().solve(y);
      amplitude = 1e3 * std::hypot(c[0], c[1]);
      phase = std::atan2(c[1], c[0]) * kRadToDeg;
      residual = 1e3 * std::sqrt((A * c - y).squaredNorm() / static_cast<double>(n));
    }
    m["weave_amplitude_desired_mm"] = targets_.weave_amplitude_mm;
    m["weave_amplitude_mm"] = amplitude;
    m["weave_amplitude_ratio"] =
        targets_.weave_amplitude_mm > 0.0 ? amplitude / targets_.weave_amplitude_mm : 0.0;
    m["weave_phase_deg"] = phase;
    m["weave_fit_residual_rms_mm"] = residual;
  }
  if (targets_.cone || targets_.force) {
    const Statistic t = statistic(tilt_);
    m["tilt_mean_deg"] = t.mean;
    m["tilt_max_deg"] = t.max_abs;
    if (targets_.cone) {
      m["cone_half_angle_deg"] = targets_.cone_half_angle_deg;
      m["tilt_outside_cone_fraction"] =
          tilt_.empty() ? 0.0
                        : static_cast<double>(outside_cone_) / static_cast<double>(tilt_.size());
    }
  }
  if (targets_.force) {
    const Statistic f = statistic(force_err_);
    m["force_desired_N"] = targets_.desired_force;
    m["force_error_rms_N"] = f.rms;
    m["force_error_max_N"] = f.max_abs;
    m["force_error_mean_N"] = f.mean;
    m["contact_time_s"] = contact_time_;
    m["contact_fraction"] = stats_time_ > 0.0 ? contact_time_ / stats_time_ : 0.0;
  }
  return m;
}

}  // namespace ppfc::sim
