#pragma once
// BasicSurface's members, forwarding to SurfaceGeometry<Shape>: included by the source
// file of each shape, which specialises SurfaceGeometry<Shape> and then instantiates
// BasicSurface<Shape> (the header's extern template).
#include "ppfc/sim/surface.hpp"

namespace ppfc::sim {

template <class Shape>
Eigen::Vector3d BasicSurface<Shape>::point(double u, double v) const {
  return SurfaceGeometry<Shape>::point(*this, u, v);
}
template <class Shape>
Eigen::Vector3d BasicSurface<Shape>::normal(double u, double v) const {
  return SurfaceGeometry<Shape>::normal(*this, u, v);
}
template <class Shape>
ParameterDomain BasicSurface<Shape>::domain() const {
  return SurfaceGeometry<Shape>::domain(*this);
}
template <class Shape>
Eigen::Vector3d BasicSurface<Shape>::normal_at(const Eigen::Vector3d& p) const {
  return SurfaceGeometry<Shape>::normal_at(*this, p);
}
template <class Shape>
double BasicSurface<Shape>::signed_distance(const Eigen::Vector3d& p) const {
  return SurfaceGeometry<Shape>::signed_distance(*this, p);
}
template <class Shape>
bool BasicSurface<Shape>::intersect_ray(const Eigen::Vector3d& origin,
                                        const Eigen::Vector3d& direction, double& t,
                                        Eigen::Vector3d& point, Eigen::Vector3d& normal) const {
  return SurfaceGeometry<Shape>::intersect_ray(*this, origin, direction, t, point, normal);
}

}  // namespace ppfc::sim
