#include "ppfc/testing/ocp_fixture.hpp"

#include <random>
#include <utility>
#include <vector>

namespace ppfc::testing {

kinematics::Chain printing_panda() {
  auto chain = kinematics::panda_chain();
  chain.set_tool(0.0, 0.0, 0.10, 0.0, 0.0, 0.0);
  return chain;
}

problems::Path cylinder_raster(int lines, double spacing, double point_step, double R, double phi,
                               double xc, double zc, double height) {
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

Eigen::VectorXd solve_ik(const kinematics::Chain& chain, const Eigen::Vector3d& p,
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

Eigen::VectorXd frozen_variables(problems::PpfcOcp& ocp, const problems::OcpState& state,
                                 const Eigen::VectorXd& mu) {
  ocp.set_state(state);
  std::vector<std::size_t> segments;
  ocp.track(mu, segments);
  ocp.freeze_segments(segments);
  Eigen::VectorXd x;
  ocp.variables_from_mu(mu, x);
  return x;
}

OcpEvaluationPoint::OcpEvaluationPoint(std::unique_ptr<problems::PpfcOcp> ocp_in,
                                       const problems::OcpState& state)
    : ocp(std::move(ocp_in)) {
  std::mt19937 rng(1);
  std::normal_distribution<double> g(0.0, 0.2);
  const Eigen::VectorXd mu =
      Eigen::VectorXd::NullaryExpr(ocp->num_inputs(), [&] { return g(rng); });
  x0 = frozen_variables(*ocp, state, mu);
  x1 = x0;
  x1[0] += 1e-3;
  grad.setZero(x0.size());
}

}  // namespace ppfc::testing
