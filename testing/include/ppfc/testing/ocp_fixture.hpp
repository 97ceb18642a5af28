#pragma once
// A small bio-printing-like setup for OCP tests and benchmarks: the embedded Panda with a
// 10 cm print head, a raster path at print height over a horizontal cylinder ("forearm")
// whose normals vary by 40 degrees, and a start configuration on the path found by damped
// least-squares inverse kinematics. Kept independent of the simulation code on purpose.
#include <Eigen/Dense>

#include <cmath>
#include <memory>

#include "ppfc/kinematics/kinematics.hpp"
#include "ppfc/problems/ocp.hpp"
#include "ppfc/problems/path.hpp"

namespace ppfc::testing {

kinematics::Chain printing_panda();

// Raster over a cylinder of radius R along y, centred at (xc, ., zc); lines along the
// circumference (angle -phi..phi), `lines` of them spaced `spacing` apart in y.
problems::Path cylinder_raster(int lines = 4, double spacing = 0.002, double point_step = 0.001,
                               double R = 0.04, double phi = 20.0 * M_PI / 180.0, double xc = 0.40,
                               double zc = 0.36, double height = 0.0008);

// q with the tool at `p` and its axis along `n` (5 DoF), from a nominal elbow-up posture.
Eigen::VectorXd solve_ik(const kinematics::Chain& chain, const Eigen::Vector3d& p,
                         const Eigen::Vector3d& n);

// The OCP's variables for the inputs `mu` at `state`, with the segments that mu tracks
// frozen: the point at which the derivative tests and benchmarks evaluate the problem.
Eigen::VectorXd frozen_variables(problems::PpfcOcp& ocp, const problems::OcpState& state,
                                 const Eigen::VectorXd& mu);

// The evaluation benchmarks' setting: `ocp` at `state`, x0 = its frozen variables for
// inputs drawn from N(0, 0.2^2) (std::mt19937 seeded 1), and x1 = x0 with its first entry
// moved by 1e-3, so that alternating the two serves nothing from a cache.
struct OcpEvaluationPoint {
  std::unique_ptr<problems::PpfcOcp> ocp;
  Eigen::VectorXd x0, x1;
  Eigen::VectorXd grad;  // sized like x0, for the gradient

  OcpEvaluationPoint(std::unique_ptr<problems::PpfcOcp> ocp, const problems::OcpState& state);
};

}  // namespace ppfc::testing
