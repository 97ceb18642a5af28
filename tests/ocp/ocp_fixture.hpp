#pragma once
// A small bio-printing-like setup for OCP tests: the embedded Panda with a 10 cm print
// head, a raster path at print height over a horizontal cylinder ("forearm") whose
// normals vary by 40 degrees, and a start configuration on the path found by damped
// least-squares inverse kinematics. Kept independent of the simulation code on purpose.
#include <Eigen/Dense>

#include <cmath>
#include <vector>

#include "ppfc/kinematics/kinematics.hpp"
#include "ppfc/problems/ocp.hpp"
#include "ppfc/problems/path.hpp"

namespace ppfc::testing {

inline kinematics::Chain printing_panda() {
  auto chain = kinematics::panda_chain();
  chain.set_tool(0.0, 0.0, 0.10, 0.0, 0.0, 0.0);
  return chain;
}

// Raster over a cylinder of radius R along y, centred at (xc, ., zc); lines along the
// circumference (angle -phi..phi), `lines` of them spaced `spacing` apart in y.
inline problems::Path cylinder_raster(int lines = 4, double spacing = 0.002,
                                      double point_step = 0.001, double R = 0.04,
                                      double phi = 20.0 * M_PI / 180.0, double xc = 0.40,
                                      double zc = 0.36, double height = 0.0008) {
  std::vector<Eigen::Vector3d> pts, axes;
  for (int l = 0; l < lines; ++l) {
    const double y = (l - 0.5 * (lines - 1)) * spacing;
    const int m = static_cast<int>(std::ceil(2 * phi * R / point_step));
    for (int s = 0; s <= m; ++s) {
      double a = -phi + 2 * phi * s / m;
      if (l % 2 == 1) a = -a;  // zig-zag
      const Eigen::Vector3d normal(std::sin(a), 0.0, std::cos(a));
      pts.emplace_back(Eigen::Vector3d(xc, y, zc) + (R + height) * normal);
      axes.push_back(-normal);  // the tool axis points into the surface
    }
  }
  return problems::Path::from_points(pts, axes);
}

// q with the tool at `p` and its axis along `n` (5 DoF), from a nominal elbow-up posture.
inline Eigen::VectorXd solve_ik(const kinematics::Chain& chain, const Eigen::Vector3d& p,
                                const Eigen::Vector3d& n) {
  Eigen::VectorXd q(7);
  q << 0.0, 0.0, 0.0, -2.2, 0.0, 2.2, 0.785;
  kinematics::ChainData d(chain);
  for (int it = 0; it < 200; ++it) {
    kinematics::compute_jacobian(chain, d, q);
    Eigen::Matrix<double, 6, 1> e;
    e.head<3>() = p - d.position;
    e.tail<3>() = d.axis.cross(n);  // rotation that aligns the axis
    if (e.norm() < 1e-12) break;
    const Eigen::MatrixXd J = d.jacobian;
    const Eigen::MatrixXd JJt = J * J.transpose() + 1e-6 * Eigen::MatrixXd::Identity(6, 6);
    q += J.transpose() * JJt.ldlt().solve(e);
    q = q.cwiseMax(chain.position_lower()).cwiseMin(chain.position_upper());
  }
  return q;
}

}  // namespace ppfc::testing
