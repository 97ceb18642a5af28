#include "ppfc/sim/raster.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ppfc::sim {

const char* to_string(StartCorner corner) {
  switch (corner) {
    case StartCorner::kMinUMinV:
      return "min_u_min_v";
    case StartCorner::kMaxUMinV:
      return "max_u_min_v";
    case StartCorner::kMinUMaxV:
      return "min_u_max_v";
    case StartCorner::kMaxUMaxV:
      return "max_u_max_v";
  }
  return "?";
}

StartCorner start_corner_from_string(const std::string& name) {
  for (auto c : {StartCorner::kMinUMinV, StartCorner::kMaxUMinV, StartCorner::kMinUMaxV,
                 StartCorner::kMaxUMaxV}) {
    if (name == to_string(c)) return c;
  }
  throw std::invalid_argument("unknown start corner \"" + name +
                              "\" (known: min_u_min_v, max_u_min_v, min_u_max_v, max_u_max_v)");
}

const char* to_string(LineDirection direction) {
  return direction == LineDirection::kU ? "u" : "v";
}

LineDirection line_direction_from_string(const std::string& name) {
  if (name == "u") return LineDirection::kU;
  if (name == "v") return LineDirection::kV;
  throw std::invalid_argument("unknown line direction \"" + name + "\" (known: u, v)");
}

void RasterOptions::validate() const {
  auto positive = [](double x, const char* name) {
    if (!std::isfinite(x) || !(x > 0.0)) {
      throw std::invalid_argument(std::string(name) + " must be finite and > 0, got " +
                                  std::to_string(x));
    }
  };
  positive(area_width, "area_width");
  positive(area_length, "area_length");
  positive(line_spacing, "line_spacing");
  positive(point_spacing, "point_spacing");
  if (!std::isfinite(height) || height < 0.0) {
    throw std::invalid_argument("height must be finite and >= 0, got " + std::to_string(height));
  }
  if (!std::isfinite(center_u) || !std::isfinite(center_v)) {
    throw std::invalid_argument("center_u and center_v must be finite");
  }
}

namespace {

constexpr double kSpacingTolerance = 1e-4;  // of a point spacing: 0.1 um per mm

// (u, v) from (along-line, across-line) coordinates.
Eigen::Vector2d to_uv(const RasterOptions& o, double along, double across) {
  return o.lines_along == LineDirection::kU ? Eigen::Vector2d(along, across)
                                            : Eigen::Vector2d(across, along);
}

void check_domain(const Surface& surface, const RasterOptions& o) {
  const ParameterDomain d = surface.domain();
  const double hu = 0.5 * (o.lines_along == LineDirection::kU ? o.area_width : o.area_length);
  const double hv = 0.5 * (o.lines_along == LineDirection::kU ? o.area_length : o.area_width);
  const double corners[4][2] = {{o.center_u - hu, o.center_v - hv},
                                {o.center_u + hu, o.center_v - hv},
                                {o.center_u - hu, o.center_v + hv},
                                {o.center_u + hu, o.center_v + hv}};
  for (const auto& c : corners) {
    if (!d.contains(c[0], c[1])) {
      throw std::invalid_argument("the raster area leaves the " + std::string(surface.kind()) +
                                  "'s parameter domain (corner u = " + std::to_string(c[0]) +
                                  ", v = " + std::to_string(c[1]) + ")");
    }
  }
  // Ellipsoid-like domains are not rectangles: check the corners' points are finite.
  for (const auto& c : corners) {
    if (!surface.point(c[0], c[1]).allFinite()) {
      throw std::invalid_argument("the surface is undefined at a corner of the raster area");
    }
  }
}

}  // namespace

Raster generate_raster(const Surface& surface, const RasterOptions& o) {
  o.validate();
  check_domain(surface, o);
  const double W = o.area_width;
  const double L = o.area_length;
  const double c_along = o.lines_along == LineDirection::kU ? o.center_u : o.center_v;
  const double c_across = o.lines_along == LineDirection::kU ? o.center_v : o.center_u;
  const int gaps = std::max(1, static_cast<int>(std::ceil(L / o.line_spacing - 1e-9)));
  Raster r;
  r.num_lines = gaps + 1;
  r.line_spacing = L / gaps;

  const bool along_from_max =
      o.lines_along == LineDirection::kU
          ? (o.start_corner == StartCorner::kMaxUMinV || o.start_corner == StartCorner::kMaxUMaxV)
          : (o.start_corner == StartCorner::kMinUMaxV || o.start_corner == StartCorner::kMaxUMaxV);
  const bool across_from_max =
      o.lines_along == LineDirection::kU
          ? (o.start_corner == StartCorner::kMinUMaxV || o.start_corner == StartCorner::kMaxUMaxV)
          : (o.start_corner == StartCorner::kMaxUMinV || o.start_corner == StartCorner::kMaxUMaxV);

  // Dense sampling of a line for the arc-length resampling.
  constexpr int kOversample = 64;
  for (int l = 0; l < r.num_lines; ++l) {
    const double s_across = -0.5 * L + l * r.line_spacing;
    const double across = c_across + (across_from_max ? -s_across : s_across);
    const bool reversed = ((l % 2) == 1) != along_from_max;
    // Parameter along the line from a0 to a1.
    const double a0 = c_along + (reversed ? 0.5 * W : -0.5 * W);
    const double a1 = c_along + (reversed ? -0.5 * W : 0.5 * W);
    const int coarse = std::max(1, static_cast<int>(std::ceil(W / o.point_spacing - 1e-9)));
    const int dense = coarse * kOversample;
    std::vector<double> arc(static_cast<std::size_t>(dense) + 1, 0.0);
    Eigen::Vector2d uv_prev = to_uv(o, a0, across);
    Eigen::Vector3d p_prev = surface.point(uv_prev.x(), uv_prev.y());
    for (int i = 1; i <= dense; ++i) {
      const double a = a0 + (a1 - a0) * i / dense;
      const Eigen::Vector2d uv = to_uv(o, a, across);
      const Eigen::Vector3d p = surface.point(uv.x(), uv.y());
      arc[static_cast<std::size_t>(i)] = arc[static_cast<std::size_t>(i) - 1] + (p - p_prev).norm();
      p_prev = p;
    }
    const double total = arc.back();
    // A line whose length is a whole number of point spacings (the default 28 mm at
    // 1 mm) keeps that count when a mesh measures it 1e-5 longer (kSpacingTolerance).
    const int m =
        std::max(1, static_cast<int>(std::ceil(total / o.point_spacing - kSpacingTolerance)));
    std::size_t j = 0;
    for (int s = 0; s <= m; ++s) {
      double a = 0.0;
      if (s == 0) {
        a = a0;
      } else if (s == m) {
        a = a1;
      } else {
        const double target = total * s / m;
        while (j + 1 < arc.size() && arc[j + 1] < target) ++j;
        const double seg = arc[j + 1] - arc[j];
        const double f = seg > 0.0 ? (target - arc[j]) / seg : 0.0;
        a = a0 + (a1 - a0) * (static_cast<double>(j) + f) / dense;
      }
      const Eigen::Vector2d uv = to_uv(o, a, across);
      const Eigen::Vector3d n = surface.normal(uv.x(), uv.y());
      r.points.push_back(surface.point(uv.x(), uv.y()) + o.height * n);
      r.axes.push_back(-n);
      r.uv.push_back(uv);
      r.line.push_back(l);
    }
  }
  return r;
}

problems::Path generate_raster_path(const Surface& surface, const RasterOptions& options) {
  Raster r = generate_raster(surface, options);
  return problems::Path::from_points(std::move(r.points), std::move(r.axes));
}

double raster_area(const Surface& surface, const RasterOptions& o) {
  o.validate();
  check_domain(surface, o);
  const double hu = 0.5 * (o.lines_along == LineDirection::kU ? o.area_width : o.area_length);
  const double hv = 0.5 * (o.lines_along == LineDirection::kU ? o.area_length : o.area_width);
  // Midpoint rule on a 200 x 200 grid, central differences for the tangents.
  constexpr int kN = 200;
  const double du = 2.0 * hu / kN;
  const double dv = 2.0 * hv / kN;
  const double h = 1e-6 * std::min(du, dv);
  double area = 0.0;
  for (int i = 0; i < kN; ++i) {
    for (int k = 0; k < kN; ++k) {
      const double u = o.center_u - hu + (i + 0.5) * du;
      const double v = o.center_v - hv + (k + 0.5) * dv;
      const Eigen::Vector3d pu = (surface.point(u + h, v) - surface.point(u - h, v)) / (2 * h);
      const Eigen::Vector3d pv = (surface.point(u, v + h) - surface.point(u, v - h)) / (2 * h);
      area += pu.cross(pv).norm() * du * dv;
    }
  }
  return area;
}

Eigen::Vector3d raster_center(const Surface& surface, const RasterOptions& options) {
  return surface.point(options.center_u, options.center_v);
}

double max_axis_variation_deg(const problems::Path& path) {
  double worst = 0.0;
  const auto& axes = path.axes();
  for (std::size_t i = 0; i < axes.size(); ++i) {
    for (std::size_t j = i + 1; j < axes.size(); ++j) {
      worst = std::max(worst, angle_between_deg(axes[i], axes[j]));
    }
  }
  return worst;
}

}  // namespace ppfc::sim
