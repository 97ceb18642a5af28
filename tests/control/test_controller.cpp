// The closed-loop controller's blocks (Fig. 4 b-d) and its degraded modes, on a small
// printing setup with an ideal velocity-controlled robot integrated at 1 kHz.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "ppfc/control/controller.hpp"
#include "ppfc/control/external.hpp"
#include "ppfc/testing/ocp_fixture.hpp"

namespace {

using namespace ppfc;
using Eigen::Vector3d;
using Eigen::VectorXd;

// Distance along the ray p + t n to the cylinder of the fixture (radius R about the y
// axis through (xc, ., zc)) shifted by `offset`: the "true" surface of the test.
double ray_to_cylinder(const Vector3d& p, const Vector3d& n, const Vector3d& offset,
                       double R = 0.04, double xc = 0.40, double zc = 0.36) {
  const Eigen::Vector2d o(p.x() - xc - offset.x(), p.z() - zc - offset.z());
  const Eigen::Vector2d d(n.x(), n.z());
  const double a = d.squaredNorm(), b = 2 * o.dot(d), c = o.squaredNorm() - R * R;
  const double disc = b * b - 4 * a * c;
  if (disc < 0) return std::nan("");
  return (-b - std::sqrt(disc)) / (2 * a);
}

struct Loop {
  std::shared_ptr<problems::PpfcOcp> ocp;
  std::unique_ptr<control::PpfcController> controller;
  VectorXd q, qd;
  double t = 0;
  Vector3d offset = Vector3d(0, 0, 0.002);  // the true surface is 2 mm higher

  explicit Loop(bool external = true, int lines = 2, control::ControllerOptions co = {}) {
    auto chain = ppfc::testing::printing_panda();
    auto path = ppfc::testing::cylinder_raster(lines);
    problems::OcpOptions o;
    ocp = std::make_shared<problems::PpfcOcp>(chain, path, o);
    std::unique_ptr<control::ExternalController> ext;
    if (external) ext = std::make_unique<control::LayerHeightController>(4.0, 0.0008, 0.01);
    nlp::SolverOptions so;
    so.hessian = nlp::HessianChoice::kGaussNewton;
    controller = std::make_unique<control::PpfcController>(ocp, nlp::make_solver("ipopt", so),
                                                           std::move(ext), co);
    q = ppfc::testing::solve_ik(chain, path.point(0), path.axis(0));
    qd = VectorXd::Zero(7);
  }

  control::Measurement measure() {
    control::Measurement m;
    m.time = t;
    m.q = q;
    m.qd = qd;
    kinematics::ChainData d(ocp->chain());
    kinematics::compute_pose(ocp->chain(), d, q);
    const double h = ray_to_cylinder(d.position, d.axis, offset);
    m.process.reading_valid = std::isfinite(h);
    m.process.reading = h;
    return m;
  }

  // One control period; the robot tracks the velocity command exactly.
  const VectorXd& step() {
    const VectorXd& cmd = controller->update(measure());
    const double dt = ocp->options().dt;
    const int sub = 10;
    for (int s = 0; s < sub; ++s) q += (dt / sub) * cmd;
    qd = cmd;
    t += dt;
    return cmd;
  }
};

TEST(PpfcController, ProjectionRemovesToolVelocityAlongTheAxis) {
  Loop loop(/*external=*/false);
  for (int k = 0; k < 30; ++k) {
    const VectorXd q = loop.q;
    const VectorXd cmd = loop.step();
    kinematics::ChainData d(loop.ocp->chain());
    kinematics::compute_jacobian(loop.ocp->chain(), d, q);
    const double along_n = d.axis.dot(d.jacobian.topRows<3>() * cmd);
    EXPECT_NEAR(along_n, 0.0, 1e-12) << "period " << k;
  }
}

TEST(PpfcController, ExternalControllerMovesOnlyAlongTheAxis) {
  auto chain = ppfc::testing::printing_panda();
  control::LayerHeightController ext(4.0, 0.0008);
  control::ExternalInput in;
  in.reading_valid = true;
  in.reading = 0.0028;  // 2 mm too far
  const double vn = ext.normal_velocity(in);
  EXPECT_NEAR(vn, 4.0 * 0.002, 1e-15);
  const auto path = ppfc::testing::cylinder_raster();
  const VectorXd q = ppfc::testing::solve_ik(chain, path.point(0), path.axis(0));
  kinematics::ChainData d(chain);
  kinematics::compute_jacobian(chain, d, q);
  control::DampedLeastSquares dls(6, 7, 1e-3);
  Eigen::Matrix<double, 6, 1> twist;
  twist << vn * d.axis, Vector3d::Zero();
  VectorXd qd(7);
  dls.solve(d.jacobian, twist, qd);
  const Eigen::Matrix<double, 6, 1> achieved = d.jacobian * qd;
  EXPECT_LT((achieved.head<3>() - vn * d.axis).norm(), 1e-4 * std::abs(vn));
  EXPECT_LT(achieved.tail<3>().norm(), 1e-4 * std::abs(vn));
  // Invalid reading: hold.
  in.reading_valid = false;
  EXPECT_EQ(ext.normal_velocity(in), 0.0);
}

TEST(PpfcController, FollowsThePathAndCorrectsTheHeightError) {
  Loop loop;
  double worst_lateral = 0, worst_height = 0;
  for (int k = 0; k < 300; ++k) {
    loop.step();
    const auto& st = loop.controller->status();
    ASSERT_FALSE(st.solve_failed) << st.message;
    if (k > 150) {
      const auto& path = loop.ocp->path();
      kinematics::ChainData d(loop.ocp->chain());
      kinematics::compute_pose(loop.ocp->chain(), d, loop.q);
      worst_lateral =
          std::max(worst_lateral, std::abs(path.lateral_error(st.tracked.k, d.position)));
      worst_height = std::max(worst_height,
                              std::abs(ray_to_cylinder(d.position, d.axis, loop.offset) - 0.0008));
    }
  }
  EXPECT_LT(worst_lateral, 1e-4);
  EXPECT_LT(worst_height, 1e-4);
  EXPECT_GT(loop.controller->status().tracked.arc_length, 0.01);
}

TEST(PpfcController, SurvivesInjectedSolverFailuresByReuseThenDeceleration) {
  Loop loop;
  for (int k = 0; k < 50; ++k) loop.step();
  int failures_left = 3;
  loop.controller->set_solution_hook([&](control::OcpSolution& s) {
    if (failures_left > 0) {
      --failures_left;
      s.status = nlp::SolveStatus::kNumericalFailure;
    }
  });
  for (int k = 0; k < 3; ++k) {
    loop.step();
    EXPECT_EQ(loop.controller->status().mode, control::ControlMode::kReuse);
  }
  loop.step();
  EXPECT_EQ(loop.controller->status().mode, control::ControlMode::kNormal);
  // A long outage: after hp - 1 reused periods the controller brakes.
  loop.controller->set_solution_hook(
      [](control::OcpSolution& s) { s.status = nlp::SolveStatus::kNumericalFailure; });
  bool braked = false;
  for (int k = 0; k < 200; ++k) {
    loop.step();
    braked = braked || loop.controller->status().mode == control::ControlMode::kDecelerate;
  }
  EXPECT_TRUE(braked);
  EXPECT_LT(loop.qd.lpNorm<Eigen::Infinity>(), 1e-3);  // at rest
  const auto& c = loop.ocp->chain();
  EXPECT_TRUE((loop.q.array() >= c.position_lower().array()).all());
  EXPECT_TRUE((loop.q.array() <= c.position_upper().array()).all());
}

// Beyond the documented lateral error bound the controller brakes to rest with every
// joint scaled alike (the tool keeps its direction) and finishes as "left_path".
TEST(PpfcController, LeavingTheLateralBoundIsASafeStopNotACompletion) {
  control::ControllerOptions co;
  co.max_lateral_error = 2e-4;
  Loop loop(/*external=*/false, 2, co);
  loop.q[0] += 0.003;  // about 1.5 mm off the path sideways
  loop.qd = VectorXd::Zero(7);
  loop.step();
  EXPECT_EQ(loop.controller->stop_reason(), "left_path");
  loop.qd = VectorXd::Constant(7, 0.05);  // moving when the stop begins
  int periods = 0;
  double previous_speed = 1e300;
  while (!loop.controller->finished() && periods < 200) {
    const VectorXd& cmd = loop.step();
    EXPECT_EQ(loop.controller->status().mode, control::ControlMode::kSafeStop);
    // The tool slows down all the way (block (c) still removes the velocity along n).
    kinematics::ChainData d(loop.ocp->chain());
    kinematics::compute_jacobian(loop.ocp->chain(), d, loop.q);
    const double speed = (d.jacobian.topRows<3>() * cmd).norm();
    EXPECT_LE(speed, previous_speed + 1e-12) << "period " << periods;
    previous_speed = speed;
    ++periods;
  }
  EXPECT_TRUE(loop.controller->finished());
  EXPECT_EQ(loop.controller->stop_reason(), "left_path");
  EXPECT_LT(loop.qd.lpNorm<Eigen::Infinity>(), 1e-4);
}

TEST(JointLimits, CommandNeverCrossesALimitWithinOnePeriod) {
  const auto chain = ppfc::testing::printing_panda();
  VectorXd q = 0.5 * (chain.position_lower() + chain.position_upper());
  q[3] = chain.position_upper()[3] - 1e-3;
  VectorXd qd = VectorXd::Constant(7, 10.0);
  const int limited = control::limit_to_joint_limits(chain, q, VectorXd::Zero(7), 0.01, qd);
  EXPECT_EQ(limited, 7);
  EXPECT_LE(q[3] + 0.01 * qd[3], chain.position_upper()[3] + 1e-15);
  for (int a = 0; a < 7; ++a) EXPECT_LE(qd[a], chain.velocity_limits()[a]);
}

}  // namespace

namespace {

control::ExternalInput reading(double h, bool stale = false, double age = 0.0) {
  control::ExternalInput in;
  in.reading_valid = true;
  in.reading = h;
  in.reading_stale = stale;
  in.reading_age = age;
  return in;
}

}  // namespace

TEST(ReadingGuard, StaleReadingsAreUsedUntilTooOldThenHold) {
  control::ReadingGuard guard;
  guard.max_reading_age = 0.05;
  control::LayerHeightController ext(4.0, 0.0008, 1.0, guard);
  EXPECT_NEAR(ext.normal_velocity(reading(0.0010)), 4.0 * 0.0002, 1e-15);
  EXPECT_TRUE(ext.event().empty());
  EXPECT_NEAR(ext.normal_velocity(reading(0.0010, true, 0.04)), 4.0 * 0.0002, 1e-15);
  EXPECT_EQ(ext.normal_velocity(reading(0.0010, true, 0.06)), 0.0);
  EXPECT_EQ(ext.event(), "hold: stale reading");
  EXPECT_EQ(ext.normal_velocity(reading(std::nan(""), false)), 0.0);
  EXPECT_EQ(ext.event(), "hold: invalid reading");
}

TEST(ReadingGuard, AnIsolatedJumpIsRejectedAPersistentOneAccepted) {
  control::ReadingGuard guard;
  guard.outlier_gate = 0.001;
  guard.reanchor_after = 3;
  control::LayerHeightController ext(4.0, 0.0008, 1.0, guard);
  EXPECT_GT(ext.normal_velocity(reading(0.0009)), 0.0);
  // One outlier: rejected, the next normal reading is used.
  EXPECT_EQ(ext.normal_velocity(reading(0.0035)), 0.0);
  EXPECT_EQ(ext.event(), "hold: outlier reading rejected");
  EXPECT_NEAR(ext.normal_velocity(reading(0.0009)), 4.0 * 0.0001, 1e-15);
  // A step of the surface: the third consecutive reading at the new level is accepted.
  EXPECT_EQ(ext.normal_velocity(reading(0.0030)), 0.0);
  EXPECT_EQ(ext.normal_velocity(reading(0.0030)), 0.0);
  EXPECT_NEAR(ext.normal_velocity(reading(0.0030)), 4.0 * 0.0022, 1e-15);
  EXPECT_TRUE(ext.event().empty());
  EXPECT_NEAR(ext.normal_velocity(reading(0.0029)), 4.0 * 0.0021, 1e-15);
  // Bad guard values are refused by name.
  guard.max_reading_age = 0.0;
  EXPECT_THROW(control::LayerHeightController(4.0, 0.0008, 1.0, guard), std::invalid_argument);
}

namespace {

// The decoupled DoF as an integrator: the surface falls away from the tool at `rate`
// [m/s] while the tool moves toward it at v_n. Returns h - h_d after `seconds`.
double ramp_error(control::LayerHeightController& ext, double rate, double seconds,
                  double dt = 0.01) {
  double h = 0.0008;
  for (double t = 0.0; t < seconds; t += dt) {
    control::ExternalInput in = reading(h);
    in.dt = dt;
    h += dt * (rate - ext.normal_velocity(in));
  }
  return h - 0.0008;
}

}  // namespace

// Eq. 22 on a sloped surface lags by rate / k_h (the type-1 loop's ramp error, the
// campaign's worst height figure, docs/simulation.md "Layer height on sloped
// surfaces"); the integral term removes it, and its bound stops windup.
TEST(LayerHeightIntegral, RemovesTheRampLagThatTheProportionalLawKeeps) {
  const double rate = 4e-4, k_h = 5.0;
  control::LayerHeightController p(k_h, 0.0008);
  EXPECT_NEAR(ramp_error(p, rate, 5.0), rate / k_h, 1e-3 * rate / k_h);
  // k_i = k_h^2 / 4: critically damped, time constant 2 / k_h.
  control::LayerHeightController pi(k_h, 0.0008, std::numeric_limits<double>::infinity(), {},
                                    k_h * k_h / 4.0);
  EXPECT_LT(std::abs(ramp_error(pi, rate, 10.0)), 1e-3 * rate / k_h);
  // Bounded: the integral term never exceeds integral_limit, so a ramp faster than the
  // bound (the tool held, a sensor bias) keeps a proportional error, not a runaway.
  control::LayerHeightController bounded(k_h, 0.0008, std::numeric_limits<double>::infinity(), {},
                                         k_h * k_h / 4.0, 1e-4);
  EXPECT_NEAR(ramp_error(bounded, rate, 20.0), (rate - 1e-4) / k_h, 1e-3 * rate / k_h);
  // Reset clears it: the first output is the proportional one again.
  pi.reset();
  control::ExternalInput in = reading(0.0009);
  in.dt = 0.01;
  EXPECT_NEAR(pi.normal_velocity(in), k_h * 1e-4 + k_h * k_h / 4.0 * 1e-4 * 0.01, 1e-15);
  EXPECT_THROW(control::LayerHeightController(k_h, 0.0008, 1.0, {}, -1.0), std::invalid_argument);
  EXPECT_THROW(control::LayerHeightController(k_h, 0.0008, 1.0, {}, 1.0, 0.0),
               std::invalid_argument);
}
