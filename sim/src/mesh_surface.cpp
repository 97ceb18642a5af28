// MeshSurface (ppfc/sim/mesh_surface.hpp) on Embree 3: the BVH finds the candidate
// triangles (single precision), the geometry on them is recomputed in double.
#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "ppfc/sim/mesh_surface.hpp"

namespace ppfc::sim {

// ---------------------------------------------------------------- ProjectedSurface
void ProjectedSurface::set_frame(const ProjectionFrame& f, const Eigen::Vector3d& lo,
                                 const Eigen::Vector3d& hi) {
  const double nn = f.normal.norm();
  if (!f.normal.allFinite() || !f.origin.allFinite() || nn < 1e-12) {
    throw SurfaceError("projection frame: the origin and a non-zero normal must be finite");
  }
  n_ = f.normal / nn;
  const Eigen::Vector3d u = f.u_direction - f.u_direction.dot(n_) * n_;
  if (!u.allFinite() || u.norm() < 1e-6 * std::max(1.0, f.u_direction.norm())) {
    throw SurfaceError("projection frame: u_direction must not be parallel to the normal");
  }
  o_ = f.origin;
  e_u_ = u.normalized();
  e_v_ = n_.cross(e_u_);
  domain_ = {1e300, -1e300, 1e300, -1e300};
  double top = -1e300;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d corner((c & 1) ? hi.x() : lo.x(), (c & 2) ? hi.y() : lo.y(),
                                 (c & 4) ? hi.z() : lo.z());
    const Eigen::Vector2d uv = project(corner);
    domain_.u_min = std::min(domain_.u_min, uv.x());
    domain_.u_max = std::max(domain_.u_max, uv.x());
    domain_.v_min = std::min(domain_.v_min, uv.y());
    domain_.v_max = std::max(domain_.v_max, uv.y());
    top = std::max(top, n_.dot(corner - o_));
  }
  lift_ = top + 1e-3 + 1e-3 * (hi - lo).norm();
}

Eigen::Vector2d ProjectedSurface::project(const Eigen::Vector3d& p) const {
  return {e_u_.dot(p - o_), e_v_.dot(p - o_)};
}

Eigen::Vector3d ProjectedSurface::point(double u, double v) const {
  double t = 0.0;
  Eigen::Vector3d p, n;
  if (!intersect_ray(o_ + u * e_u_ + v * e_v_ + lift_ * n_, -n_, t, p, n)) {
    return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  }
  return p;
}

Eigen::Vector3d ProjectedSurface::normal(double u, double v) const {
  double t = 0.0;
  Eigen::Vector3d p, n;
  if (!intersect_ray(o_ + u * e_u_ + v * e_v_ + lift_ * n_, -n_, t, p, n)) {
    return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  }
  return n;
}

ParameterDomain ProjectedSurface::domain() const {
  return domain_;
}

// --------------------------------------------------------------------- MeshSurface
struct MeshSurface::Index {
  TriangleMesh mesh;
  std::vector<Eigen::Vector3d> vertex_normals;
  Eigen::Vector3d center;  // Embree's coordinates are relative to it (float accuracy)
  Eigen::Vector3d lo, hi;
  double longest_edge = 0.0;
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;

  explicit Index(TriangleMesh m);
  ~Index() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
  Index(const Index&) = delete;
  Index& operator=(const Index&) = delete;
  Index(Index&&) = delete;
  Index& operator=(Index&&) = delete;

  [[nodiscard]] Eigen::Vector3d smooth_normal(std::uint32_t tri, const Eigen::Vector3d& p) const;
};

namespace {

void check_device(RTCDevice device, const char* what) {
  const RTCError e = rtcGetDeviceError(device);
  if (e != RTC_ERROR_NONE) {
    throw SurfaceError(std::string("Embree: ") + what + " failed (error " +
                       std::to_string(static_cast<int>(e)) + ")");
  }
}

// Barycentric coordinates of the point of triangle (a, b, c) closest to p (Ericson,
// Real-Time Collision Detection 5.1.5), in double.
Eigen::Vector3d closest_barycentric(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                    const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return {1, 0, 0};
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return {0, 1, 0};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double v = d1 / (d1 - d3);
    return {1 - v, v, 0};
  }
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return {0, 0, 1};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double w = d2 / (d2 - d6);
    return {1 - w, 0, w};
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {0, 1 - w, w};
  }
  const double denom = 1.0 / (va + vb + vc);
  const double v = vb * denom, w = vc * denom;
  return {1 - v - w, v, w};
}

struct PointQueryState {
  const MeshSurface::Index* index;
  Eigen::Vector3d p;  // world coordinates, double
  double best = std::numeric_limits<double>::infinity();
  Eigen::Vector3d closest;
  std::uint32_t triangle = 0;
};

bool point_query_callback(RTCPointQueryFunctionArguments* args) {
  auto* s = static_cast<PointQueryState*>(args->userPtr);
  const auto& T = s->index->mesh.triangles[args->primID];
  const auto& V = s->index->mesh.vertices;
  const Eigen::Vector3d b = closest_barycentric(s->p, V[T[0]], V[T[1]], V[T[2]]);
  const Eigen::Vector3d c = b[0] * V[T[0]] + b[1] * V[T[1]] + b[2] * V[T[2]];
  const double d = (s->p - c).norm();
  if (d >= s->best) return false;
  s->best = d;
  s->closest = c;
  s->triangle = args->primID;
  // Shrink the search sphere, a little generous for the BVH's single precision.
  args->query->radius = static_cast<float>(d * (1 + 1e-5) + 1e-7);
  return true;
}

}  // namespace

MeshSurface::Index::Index(TriangleMesh m) : mesh(std::move(m)) {
  const auto& V = mesh.vertices;
  lo = hi = V[mesh.triangles.front()[0]];
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      lo = lo.cwiseMin(V[t[static_cast<std::size_t>(k)]]);
      hi = hi.cwiseMax(V[t[static_cast<std::size_t>(k)]]);
    }
  }
  center = 0.5 * (lo + hi);
  // Angle-weighted vertex normals (Thuermer & Wuethrich): independent of how a face
  // fan is split into triangles.
  vertex_normals.assign(V.size(), Eigen::Vector3d::Zero());
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d n = (V[t[1]] - V[t[0]]).cross(V[t[2]] - V[t[0]]).normalized();
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d& p = V[t[static_cast<std::size_t>(k)]];
      const Eigen::Vector3d e1 = V[t[static_cast<std::size_t>((k + 1) % 3)]] - p;
      const Eigen::Vector3d e2 = V[t[static_cast<std::size_t>((k + 2) % 3)]] - p;
      vertex_normals[t[static_cast<std::size_t>(k)]] +=
          std::atan2(e1.cross(e2).norm(), e1.dot(e2)) * n;
      longest_edge = std::max(longest_edge, e1.norm());
    }
  }
  for (auto& n : vertex_normals) {
    if (n.norm() > 0) n.normalize();
  }
  device = rtcNewDevice(nullptr);
  if (!device) throw SurfaceError("Embree: cannot create a device");
  scene = rtcNewScene(device);
  rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_MEDIUM);
  // Watertight traversal: without it a ray through a shared edge can slip between the
  // two triangles (a scan grid aligned with the mesh rows hit the far side).
  rtcSetSceneFlags(scene, RTC_SCENE_FLAG_ROBUST);
  RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(
      geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), V.size()));
  auto* ib = static_cast<std::uint32_t*>(
      rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                              3 * sizeof(std::uint32_t), mesh.triangles.size()));
  check_device(device, "allocating the mesh buffers");
  for (std::size_t i = 0; i < V.size(); ++i) {
    for (int k = 0; k < 3; ++k)
      vb[3 * i + static_cast<std::size_t>(k)] = static_cast<float>(V[i][k] - center[k]);
  }
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    for (int k = 0; k < 3; ++k)
      ib[3 * i + static_cast<std::size_t>(k)] = mesh.triangles[i][static_cast<std::size_t>(k)];
  }
  rtcCommitGeometry(geom);
  rtcAttachGeometry(scene, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(scene);
  check_device(device, "building the BVH");
}

Eigen::Vector3d MeshSurface::Index::smooth_normal(std::uint32_t tri,
                                                  const Eigen::Vector3d& p) const {
  const auto& T = mesh.triangles[tri];
  const auto& V = mesh.vertices;
  const Eigen::Vector3d b = closest_barycentric(p, V[T[0]], V[T[1]], V[T[2]]);
  const Eigen::Vector3d n =
      b[0] * vertex_normals[T[0]] + b[1] * vertex_normals[T[1]] + b[2] * vertex_normals[T[2]];
  const double len = n.norm();
  if (len > 1e-12) return n / len;
  return (V[T[1]] - V[T[0]]).cross(V[T[2]] - V[T[0]]).normalized();
}

MeshSurface::MeshSurface(TriangleMesh mesh)
    : index_(std::make_shared<const Index>(std::move(mesh))) {
  set_frame({index_->center, Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX()}, index_->lo,
            index_->hi);
}

MeshSurface::MeshSurface(TriangleMesh mesh, const ProjectionFrame& frame)
    : index_(std::make_shared<const Index>(std::move(mesh))) {
  set_frame(frame, index_->lo, index_->hi);
}

std::unique_ptr<Surface> MeshSurface::clone() const {
  return std::make_unique<MeshSurface>(*this);
}
const TriangleMesh& MeshSurface::mesh() const {
  return index_->mesh;
}
double MeshSurface::longest_edge() const {
  return index_->longest_edge;
}

MeshSurface::ClosestPoint MeshSurface::closest_point(const Eigen::Vector3d& p) const {
  PointQueryState s{index_.get(), p, std::numeric_limits<double>::infinity(), p, 0};
  const Eigen::Vector3d q = p - index_->center;
  RTCPointQuery query;
  query.x = static_cast<float>(q.x());
  query.y = static_cast<float>(q.y());
  query.z = static_cast<float>(q.z());
  query.radius = std::numeric_limits<float>::infinity();
  query.time = 0.0f;
  RTCPointQueryContext context;
  rtcInitPointQueryContext(&context);
  rtcPointQuery(index_->scene, &query, &context, point_query_callback, &s);
  ClosestPoint c;
  c.point = s.closest;
  c.distance = s.best;
  c.triangle = s.triangle;
  c.normal = index_->smooth_normal(s.triangle, s.closest);
  return c;
}

Eigen::Vector3d MeshSurface::normal_at(const Eigen::Vector3d& p) const {
  return closest_point(p).normal;
}

double MeshSurface::signed_distance(const Eigen::Vector3d& p) const {
  const ClosestPoint c = closest_point(p);
  return (p - c.point).dot(c.normal) < 0.0 ? -c.distance : c.distance;
}

bool MeshSurface::intersect_ray(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                                double& t, Eigen::Vector3d& point, Eigen::Vector3d& normal) const {
  if (!origin.allFinite() || !direction.allFinite() || !(direction.squaredNorm() > 1e-300))
    return false;
  const Eigen::Vector3d o = origin - index_->center;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh;
  rh.ray.org_x = static_cast<float>(o.x());
  rh.ray.org_y = static_cast<float>(o.y());
  rh.ray.org_z = static_cast<float>(o.z());
  rh.ray.dir_x = static_cast<float>(direction.x());
  rh.ray.dir_y = static_cast<float>(direction.y());
  rh.ray.dir_z = static_cast<float>(direction.z());
  rh.ray.tnear = 0.0f;
  rh.ray.tfar = std::numeric_limits<float>::infinity();
  rh.ray.time = 0.0f;
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(index_->scene, &context, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
  // t on the plane of the hit triangle, in double (the float t is off by ~1e-7 |o|).
  const auto& T = index_->mesh.triangles[rh.hit.primID];
  const auto& V = index_->mesh.vertices;
  const Eigen::Vector3d fn = (V[T[1]] - V[T[0]]).cross(V[T[2]] - V[T[0]]);
  const double den = fn.dot(direction);
  double tt =
      std::abs(den) > 1e-300 ? fn.dot(V[T[0]] - origin) / den : static_cast<double>(rh.ray.tfar);
  if (!std::isfinite(tt)) tt = rh.ray.tfar;
  t = std::max(0.0, tt);
  point = origin + t * direction;
  normal = index_->smooth_normal(rh.hit.primID, point);
  return true;
}

}  // namespace ppfc::sim
