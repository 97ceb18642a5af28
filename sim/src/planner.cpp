// The path planner (ppfc/sim/planner.hpp).
#include "ppfc/sim/planner.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

namespace ppfc::sim {

const char* to_string(PlanPattern pattern) {
  switch (pattern) {
    case PlanPattern::kRaster:
      return "raster";
    case PlanPattern::kSpiral:
      return "spiral";
    case PlanPattern::kContour:
      return "contour";
  }
  return "?";
}

PlanPattern plan_pattern_from_string(const std::string& name) {
  for (auto p : {PlanPattern::kRaster, PlanPattern::kSpiral, PlanPattern::kContour}) {
    if (name == to_string(p)) return p;
  }
  throw std::invalid_argument("unknown pattern \"" + name + "\" (known: raster, spiral, contour)");
}

void PlanOptions::validate() const {
  auto positive = [](double x, const char* name) {
    if (!std::isfinite(x) || !(x > 0.0)) {
      throw std::invalid_argument(std::string(name) + " must be finite and > 0, got " +
                                  std::to_string(x));
    }
  };
  positive(width, "width");
  positive(length, "length");
  positive(spacing, "spacing");
  positive(point_spacing, "point_spacing");
  if (!std::isfinite(height) || height < 0.0)
    throw std::invalid_argument("height must be finite and >= 0");
  if (!std::isfinite(center_u) || !std::isfinite(center_v)) {
    throw std::invalid_argument("the region centre must be finite");
  }
  // ~1e6 points at most (the scenario's limit on generated paths).
  if (width * length / (spacing * point_spacing) > 1e6 || (width + length) / point_spacing > 1e6) {
    throw std::invalid_argument("the pattern would have more than 1e6 points");
  }
}

namespace {

[[noreturn]] void off_surface(double u, double v) {
  throw std::invalid_argument(
      "the region leaves the surface or crosses a hole: no surface under u = " +
      std::to_string(u * 1e3) + " mm, v = " + std::to_string(v * 1e3) + " mm");
}

// Appends the stroke through the (u, v) corners `poly` (a polyline, sampled densely),
// resampled at equal 3-D arc length; `skip_first` drops a point the previous stroke
// ended on.
void append_stroke(const Surface& s, const std::vector<Eigen::Vector2d>& poly, const PlanOptions& o,
                   int stroke, bool skip_first, Raster& out) {
  constexpr int kOversample = 16;
  std::vector<Eigen::Vector2d> uv{poly.front()};
  for (std::size_t k = 1; k < poly.size(); ++k) {
    const double len2d = (poly[k] - poly[k - 1]).norm();
    const int n = std::max(1, static_cast<int>(std::ceil(len2d / o.point_spacing * kOversample)));
    for (int i = 1; i <= n; ++i) uv.push_back(poly[k - 1] + (poly[k] - poly[k - 1]) * i / n);
  }
  std::vector<double> arc(uv.size(), 0.0);
  Eigen::Vector3d prev = s.point(uv[0].x(), uv[0].y());
  if (!prev.allFinite()) off_surface(uv[0].x(), uv[0].y());
  for (std::size_t i = 1; i < uv.size(); ++i) {
    const Eigen::Vector3d p = s.point(uv[i].x(), uv[i].y());
    if (!p.allFinite()) off_surface(uv[i].x(), uv[i].y());
    arc[i] = arc[i - 1] + (p - prev).norm();
    prev = p;
  }
  const int m = std::max(
      1, static_cast<int>(std::ceil(arc.back() / o.point_spacing - 1e-4)));  // as raster.cpp
  std::size_t j = 0;
  for (int k = skip_first ? 1 : 0; k <= m; ++k) {
    const double target = arc.back() * k / m;
    while (j + 2 < arc.size() && arc[j + 1] < target) ++j;
    const double seg = arc[j + 1] - arc[j];
    const double f = k == m ? 1.0 : seg > 0.0 ? std::clamp((target - arc[j]) / seg, 0.0, 1.0) : 0.0;
    const Eigen::Vector2d q = k == m ? uv.back() : Eigen::Vector2d(uv[j] + f * (uv[j + 1] - uv[j]));
    const Eigen::Vector3d n = s.normal(q.x(), q.y());
    const Eigen::Vector3d p = s.point(q.x(), q.y());
    if (!p.allFinite() || !n.allFinite()) off_surface(q.x(), q.y());
    out.points.push_back(p + o.height * n);
    out.axes.push_back(-n);
    out.uv.push_back(q);
    out.line.push_back(stroke);
  }
}

Raster spiral(const Surface& s, const PlanOptions& o) {
  const double r_max = 0.5 * std::min(o.width, o.length);
  const double b = o.spacing / (2 * std::numbers::pi);
  const double theta_max = r_max / b;
  std::vector<Eigen::Vector2d> poly;
  // Corners every ~point_spacing / 4 of 2-D arc (ds = sqrt(r^2 + b^2) dtheta).
  for (double th = 0.0;;) {
    const double r = std::min(b * th, r_max);
    poly.emplace_back(o.center_u + r * std::cos(th), o.center_v + r * std::sin(th));
    if (th >= theta_max) break;
    th = std::min(theta_max, th + 0.25 * o.point_spacing / std::hypot(b * th, b));
  }
  Raster out;
  append_stroke(s, poly, o, 0, false, out);
  out.num_lines = 1;
  out.line_spacing = o.spacing;
  return out;
}

Raster contour(const Surface& s, const PlanOptions& o) {
  Raster out;
  int k = 0;
  for (;; ++k) {
    const double hw = 0.5 * o.width - k * o.spacing, hl = 0.5 * o.length - k * o.spacing;
    if (!(hw > 0.0) || !(hl > 0.0)) break;
    const double u0 = o.center_u - hw, u1 = o.center_u + hw, v0 = o.center_v - hl,
                 v1 = o.center_v + hl;
    // Counter-clockwise, closed; the first point of a ring joins the previous ring's end.
    const std::vector<std::vector<Eigen::Vector2d>> sides = {
        {{u0, v0}, {u1, v0}}, {{u1, v0}, {u1, v1}}, {{u1, v1}, {u0, v1}}, {{u0, v1}, {u0, v0}}};
    for (std::size_t i = 0; i < sides.size(); ++i) append_stroke(s, sides[i], o, k, i > 0, out);
  }
  out.num_lines = k;
  out.line_spacing = o.spacing;
  return out;
}

// The zig-zag raster over the part of the (u, v) plane under `o.region_patch`.
Raster patch_raster(const Surface& s, const PlanOptions& o) {
  const Surface& patch = *o.region_patch;
  const ParameterDomain d = patch.domain();
  const bool along_u = o.lines_along == LineDirection::kU;
  const double a_lo = along_u ? d.u_min : d.v_min, a_hi = along_u ? d.u_max : d.v_max;
  const double c_lo = along_u ? d.v_min : d.u_min, c_hi = along_u ? d.v_max : d.u_max;
  if (!(std::isfinite(a_lo) && std::isfinite(a_hi) && std::isfinite(c_lo) && std::isfinite(c_hi))) {
    throw std::invalid_argument("the region patch has no bounded (u, v) extent");
  }
  const auto uv = [&](double along, double across) {
    return along_u ? Eigen::Vector2d(along, across) : Eigen::Vector2d(across, along);
  };
  const auto covered = [&](double along, double across) {
    const Eigen::Vector2d q = uv(along, across);
    return patch.point(q.x(), q.y()).allFinite();
  };
  // The outline between an uncovered `out` and a covered `in` sample.
  const auto edge = [&](double out, double in, double across) {
    while (std::abs(in - out) > 1e-7) {
      const double mid = 0.5 * (in + out);
      (covered(mid, across) ? in : out) = mid;
    }
    return in;
  };
  const double extent = c_hi - c_lo;
  const int gaps = static_cast<int>(std::floor(extent / o.spacing));
  const double first = c_lo + 0.5 * (extent - gaps * o.spacing);
  const double step = 0.25 * o.point_spacing;
  const int samples = static_cast<int>(std::ceil((a_hi - a_lo) / step)) + 1;
  // The start corner: the side of the first line (across) and where it starts (along).
  const bool min_u =
      o.start_corner == StartCorner::kMinUMinV || o.start_corner == StartCorner::kMinUMaxV;
  const bool min_v =
      o.start_corner == StartCorner::kMinUMinV || o.start_corner == StartCorner::kMaxUMinV;
  const bool reverse_lines = along_u ? !min_v : !min_u;
  bool forward = along_u ? min_u : min_v;
  struct Line {
    double across, lo, hi;
  };
  std::vector<Line> lines;
  for (int l = 0; l <= gaps; ++l) {
    const double across = reverse_lines ? first + (gaps - l) * o.spacing : first + l * o.spacing;
    double lo = NAN, hi = NAN;
    bool inside = false;
    for (int i = 0; i < samples; ++i) {
      const double a = std::min(a_hi, a_lo + i * step);
      const bool c = covered(a, across);
      if (c && !inside) {
        if (std::isfinite(lo)) {
          throw std::invalid_argument(
              "the region patch is not convex along the raster lines: the line at " +
              std::string(along_u ? "v" : "u") + " = " + std::to_string(across * 1e3) +
              " mm crosses it in two or more pieces (plan the pieces separately)");
        }
        lo = i == 0 ? a : edge(a - step, a, across);
      }
      if (!c && inside) hi = edge(a, a - step, across);
      inside = c;
    }
    if (!std::isfinite(lo)) continue;  // the extent's rim: no patch under this line
    if (inside) hi = a_hi;
    // A line that only grazes the outline (shorter than 1 % of a point spacing, e.g. a
    // tangent at the extent's rim) is dropped, not printed as two coincident points.
    if (hi - lo > 0.01 * o.point_spacing) lines.push_back({across, lo, hi});
  }
  if (lines.empty()) throw std::invalid_argument("no raster line crosses the region patch");
  // Turns at right angles, as on the rectangle: the step to the next line runs across at
  // the shorter line's end, and the longer line gives up the difference there (with a
  // diagonal step, 135-degree corners, the loop on the forearm stalled at the first one:
  // docs/mesh.md).
  std::vector<Line> cut = lines;
  bool forward_l = forward;
  for (std::size_t l = 0; l + 1 < lines.size(); ++l, forward_l = !forward_l) {
    double& end_l = forward_l ? cut[l].hi : cut[l].lo;
    double& start_next = forward_l ? cut[l + 1].hi : cut[l + 1].lo;
    const double turn =
        forward_l ? std::min(lines[l].hi, lines[l + 1].hi) : std::max(lines[l].lo, lines[l + 1].lo);
    if (turn < std::max(lines[l].lo, lines[l + 1].lo) ||
        turn > std::min(lines[l].hi, lines[l + 1].hi)) {
      throw std::invalid_argument("the region patch: consecutive raster lines at " +
                                  std::to_string(lines[l].across * 1e3) + " and " +
                                  std::to_string(lines[l + 1].across * 1e3) +
                                  " mm do not overlap (spacing too coarse for the patch)");
    }
    end_l = turn;
    start_next = turn;
  }
  Raster out;
  for (const Line& line : cut) {
    if (!(line.hi - line.lo > 0.01 * o.point_spacing)) {
      throw std::invalid_argument("the region patch: the raster line at " +
                                  std::to_string(line.across * 1e3) +
                                  " mm is shorter than its neighbours' overlap allows");
    }
    const Eigen::Vector2d from = uv(forward ? line.lo : line.hi, line.across),
                          to = uv(forward ? line.hi : line.lo, line.across);
    append_stroke(s, {from, to}, o, out.num_lines, false, out);
    ++out.num_lines;
    forward = !forward;
  }
  out.line_spacing = o.spacing;
  return out;
}

}  // namespace

Raster plan_pattern(const Surface& surface, const PlanOptions& o) {
  o.validate();
  if (const auto* cloud = dynamic_cast<const PointCloudSurface*>(&surface)) {
    if (cloud->spacing() > o.point_spacing) {
      throw std::invalid_argument(
          "the point cloud is too sparse for the requested point spacing: its spacing is " +
          std::to_string(cloud->spacing() * 1e3) + " mm > " +
          std::to_string(o.point_spacing * 1e3) + " mm");
    }
  }
  if (o.region_patch) {
    if (o.pattern != PlanPattern::kRaster) {
      throw std::invalid_argument(std::string("a region given as a mesh patch takes the raster "
                                              "pattern only, not ") +
                                  to_string(o.pattern));
    }
    return patch_raster(surface, o);
  }
  switch (o.pattern) {
    case PlanPattern::kSpiral:
      return spiral(surface, o);
    case PlanPattern::kContour:
      return contour(surface, o);
    case PlanPattern::kRaster:
      break;
  }
  RasterOptions r;
  r.area_width = o.lines_along == LineDirection::kU ? o.width : o.length;
  r.area_length = o.lines_along == LineDirection::kU ? o.length : o.width;
  r.lines_along = o.lines_along;
  r.start_corner = o.start_corner;
  r.line_spacing = o.spacing;
  r.point_spacing = o.point_spacing;
  r.height = o.height;
  r.center_u = o.center_u;
  r.center_v = o.center_v;
  Raster out = generate_raster(surface, r);
  for (std::size_t i = 0; i < out.points.size(); ++i) {
    if (!out.points[i].allFinite() || !out.axes[i].allFinite())
      off_surface(out.uv[i].x(), out.uv[i].y());
  }
  return out;
}

problems::Path plan_path(const Surface& surface, const PlanOptions& options) {
  Raster r = plan_pattern(surface, options);
  return problems::Path::from_points(std::move(r.points), std::move(r.axes));
}

std::shared_ptr<const ProjectedSurface> load_scanned_surface(const std::string& file,
                                                             const ProjectionFrame& frame,
                                                             double scale) {
  std::string ext = std::filesystem::path(file).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  bool mesh = ext == ".stl" || ext == ".obj";
  if (ext == ".ply") {
    // A mesh if the header announces faces.
    std::ifstream in(file, std::ios::binary);
    std::string header(4096, '\0');
    in.read(header.data(), static_cast<std::streamsize>(header.size()));
    header.resize(static_cast<std::size_t>(in.gcount()));
    const auto face = header.find("element face ");
    mesh = face != std::string::npos && face < header.find("end_header") &&
           std::strtoull(header.c_str() + face + 13, nullptr, 10) > 0;
  }
  if (mesh) return std::make_shared<MeshSurface>(read_mesh(file, scale), frame);
  return std::make_shared<PointCloudSurface>(read_point_cloud(file, scale), frame);
}

}  // namespace ppfc::sim
