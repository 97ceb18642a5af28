#include "ppfc/sim/mujoco_surface.hpp"

#include <Eigen/Geometry>
#include <sstream>

#include "ppfc/sim/mesh_surface.hpp"
#include "ppfc/sim/variants.hpp"

namespace ppfc::sim {

namespace {

class Writer {
 public:
  Writer(const std::string& attributes, MujocoSurfaceXml& out)
      : attributes_(attributes), out_(out) {
    xml_.precision(17);  // MuJoCo's geometry equals ppfc's to rounding
  }

  // A geom of `type` whose local frame is T (world <- geom), `size` its MuJoCo size.
  void geom(const char* type, const Eigen::Isometry3d& t, const Eigen::Vector3d& size,
            const std::string& extra = "") {
    const Eigen::Quaterniond r(t.linear());
    const Eigen::Vector3d p = t.translation();
    xml_ << "<geom name=\"surface_" << count_++ << "\" type=\"" << type << "\" group=\""
         << kSurfaceGeomGroup << "\" pos=\"" << p.x() << ' ' << p.y() << ' ' << p.z()
         << "\" quat=\"" << r.w() << ' ' << r.x() << ' ' << r.y() << ' ' << r.z() << "\" size=\""
         << size.x() << ' ' << size.y() << ' ' << size.z() << "\" " << extra << ' ' << attributes_
         << "/>\n";
  }

  // A frame at `origin` whose z axis is `z` (the geom's normal or axis), moved by T.
  static Eigen::Isometry3d frame(const Eigen::Isometry3d& t, const Eigen::Vector3d& origin,
                                 const Eigen::Vector3d& z) {
    Eigen::Isometry3d local = Eigen::Isometry3d::Identity();
    local.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), z).matrix();
    local.translation() = origin;
    return t * local;
  }

  void mesh(const TriangleMesh& m, const Eigen::Isometry3d& t) {
    std::ostringstream a;
    a.precision(9);  // MuJoCo keeps floats
    const std::string name = "surface_mesh_" + std::to_string(count_);
    a << "<mesh name=\"" << name << "\" vertex=\"";
    for (const Eigen::Vector3d& v : m.vertices) {
      const Eigen::Vector3d w = t * v;
      a << w.x() << ' ' << w.y() << ' ' << w.z() << ' ';
    }
    a << "\" face=\"";
    for (const auto& f : m.triangles) a << f[0] << ' ' << f[1] << ' ' << f[2] << ' ';
    a << "\"/>\n";
    out_.assets += a.str();
    xml_ << "<geom name=\"surface_" << count_++ << "\" type=\"mesh\" mesh=\"" << name
         << "\" group=\"" << kSurfaceGeomGroup << "\" " << attributes_ << "/>\n";
  }

  bool add(const Surface& s, const Eigen::Isometry3d& t) {
    if (const auto* moved = dynamic_cast<const TransformedSurface*>(&s)) {
      return add(moved->base(), t * moved->transform());
    }
    if (const auto* plane = dynamic_cast<const Plane*>(&s)) {
      geom("plane", frame(t, plane->origin(), plane->unit_normal()), {0.0, 0.0, 1.0});
      return true;
    }
    if (const auto* c = dynamic_cast<const Cylinder*>(&s)) {
      geom("cylinder", frame(t, c->axis_point(), c->axis_direction()),
           {c->radius(), kCylinderHalfLength, 0.0});
      return true;
    }
    if (const auto* e = dynamic_cast<const Ellipsoid*>(&s)) {
      // The semi-axes along the columns of the orientation: normal(0, 0) is its z.
      Eigen::Isometry3d local = Eigen::Isometry3d::Identity();
      local.translation() = e->center();
      local.linear() = ellipsoid_orientation(*e);
      geom("ellipsoid", t * local, e->semi_axes());
      return true;
    }
    if (const auto* f = dynamic_cast<const Fillet*>(&s)) {
      // The plates' normals: normal(u, v) for v >= 0 (plate 1) and v < 0 (plate 2).
      geom("plane", frame(t, f->origin(), f->normal(0.0, 1.0)), {0.0, 0.0, 1.0});
      geom("plane", frame(t, f->origin(), f->normal(0.0, -1.0)), {0.0, 0.0, 1.0});
      return true;
    }
    if (const auto* m = dynamic_cast<const MeshSurface*>(&s)) {
      mesh(m->mesh(), t);
      return true;
    }
    return false;
  }

  void finish() { out_.geoms += xml_.str(); }

 private:
  // The rotation whose columns carry the semi-axes: recovered from the shape's frame
  // (point(u, v) = c + R (u, v, s_z sqrt(...)); the apex normal is R's z column).
  static Eigen::Matrix3d ellipsoid_orientation(const Ellipsoid& e) {
    const Eigen::Vector3d s = e.semi_axes();
    const Eigen::Vector3d c = e.center();
    Eigen::Matrix3d r;
    r.col(0) = (e.point(0.5 * s.x(), 0.0) - e.point(-0.5 * s.x(), 0.0)).normalized();
    r.col(1) = (e.point(0.0, 0.5 * s.y()) - e.point(0.0, -0.5 * s.y())).normalized();
    r.col(2) = (e.point(0.0, 0.0) - c).normalized();
    return r;
  }

  const std::string& attributes_;
  MujocoSurfaceXml& out_;
  std::ostringstream xml_;
  int count_ = 0;
};

}  // namespace

bool mjcf_surface(const Surface& surface, const std::string& geom_attributes,
                  MujocoSurfaceXml& out) {
  Writer w(geom_attributes, out);
  if (!w.add(surface, Eigen::Isometry3d::Identity())) return false;
  w.finish();
  return true;
}

}  // namespace ppfc::sim
