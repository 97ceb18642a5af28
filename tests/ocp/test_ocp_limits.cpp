// The OCP's viability rows and position slacks (problems/src/ocp/limits.hpp): derivatives
// against finite differences in both formulations, the plan from a fast approach that
// stops inside the range (checked with the discrete braking distance of the safety
// clamp, an independent formula), and the recovery from a state outside the feasible
// set with both solvers.
#include <gtest/gtest.h>

#include <random>
#include <sstream>

#include "ppfc/control/joint_limits.hpp"
#include "ppfc/control/ocp_driver.hpp"
#include "ppfc/nlp/derivative_checker.hpp"
#include "ppfc/nlp/solver.hpp"
#include "ppfc/testing/ocp_fixture.hpp"

namespace {

using namespace ppfc;
using Eigen::VectorXd;

constexpr int kJoint = 3;  // joint 4, whose upper limit (-0.0698 rad) binds here

problems::OcpOptions limit_options(problems::Formulation f, double penalty) {
  problems::OcpOptions o;
  o.formulation = f;
  o.braking_constraint = true;
  o.position_slack_penalty = penalty;
  return o;
}

// The path start, with joint 4 moved to `q4` and moving at `qd4`.
problems::OcpState state_at_limit(const problems::PpfcOcp& ocp, double q4, double qd4) {
  problems::OcpState s;
  const auto& path = ocp.path();
  s.q = ppfc::testing::solve_ik(ocp.chain(), path.point(0), path.axis(0));
  s.q[kJoint] = q4;
  s.qd = VectorXd::Zero(7);
  s.qd[kJoint] = qd4;
  s.u0 = VectorXd::Zero(7);
  return s;
}

std::string print(const nlp::DerivativeReport& r) {
  std::ostringstream os;
  r.print(os);
  return os.str();
}

class OcpLimits : public ::testing::TestWithParam<problems::Formulation> {};

// Jacobian of the limit rows (with their slack columns), gradient and exact Hessian of
// the penalty, at states and slacks on both sides of the limits.
TEST_P(OcpLimits, SlackRowsAndPenaltyMatchFiniteDifferences) {
  problems::PpfcOcp ocp(ppfc::testing::printing_panda(), ppfc::testing::cylinder_raster(),
                        limit_options(GetParam(), 1e3));
  auto& problem = ocp.problem();
  ASSERT_EQ(problem.num_variables(),
            ocp.num_inputs() * (GetParam() == problems::Formulation::kSparse ? 3 : 1) + 14);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(0.0, 0.02);
  const double qmax = ocp.chain().position_upper()[kJoint];
  for (double q4 : {qmax - 0.05, qmax + 0.01}) {
    const auto s = state_at_limit(ocp, q4, 0.5);
    VectorXd x = ppfc::testing::frozen_variables(ocp, s, VectorXd::Constant(ocp.num_inputs(), 0.1));
    for (int k = 0; k < 14; ++k) x[x.size() - 14 + k] += u(rng);
    // Only the penalty: the exact Hessian is checked too (the stage terms' exact
    // Hessians are another test's).
    for (auto& c : problem.costs()) c->set_active(c->name() == "position_limit_slack");
    nlp::DerivativeCheckOptions opt;
    opt.step = 1e-6;
    const auto report = nlp::check_derivatives(problem, x, opt);
    EXPECT_TRUE(report.passed()) << print(report);
    for (auto& c : problem.costs()) c->set_active(true);
    opt.check_hessian = false;
    const auto all = nlp::check_derivatives(problem, x, opt);
    EXPECT_TRUE(all.passed()) << print(all);
  }
}

// The terminal braking row of each joint against a direct simulation of eq. 1:
// q_hp + c q'_hp inside the position range, c = q'_max / (2 q''_max) + dt / 2.
TEST_P(OcpLimits, BrakingRowIsTheChordAtTheLastPredictedState) {
  problems::PpfcOcp ocp(ppfc::testing::printing_panda(), ppfc::testing::cylinder_raster(),
                        limit_options(GetParam(), 0.0));
  const auto s = state_at_limit(ocp, -0.5, 0.3);
  ocp.set_state(s);
  std::mt19937 rng(2);
  std::normal_distribution<double> g(0.0, 1.0);
  const VectorXd mu = VectorXd::NullaryExpr(ocp.num_inputs(), [&] { return 3.0 * g(rng); });
  VectorXd x;
  ocp.variables_from_mu(mu, x);
  auto& problem = ocp.problem();
  const auto& st = problem.structure();
  VectorXd rows(problem.num_constraints());
  problem.constraints(x, rows);
  const auto& chain = ocp.chain();
  const double dt = ocp.options().dt;
  const int hp = ocp.horizon(), n = 7;
  VectorXd q = s.q, qd = s.qd;
  for (int i = 0; i < hp; ++i) {
    q += dt * qd + 0.5 * dt * dt * mu.segment(i * n, n);
    qd += dt * mu.segment(i * n, n);
  }
  for (int a = 0; a < n; ++a) {
    const double c = chain.velocity_limits()[a] / (2 * chain.acceleration_limits()[a]) + dt / 2;
    // Condensed: per joint hp position, hp velocity rows, then the braking row; sparse:
    // the model rows, then one braking row per joint.
    const int r = GetParam() == problems::Formulation::kCondensed ? a * (2 * hp + 1) + 2 * hp
                                                                  : 2 * n * hp + a;
    EXPECT_NEAR(rows[r] - st.g_lower[r], q[a] + c * qd[a] - chain.position_lower()[a], 1e-12);
    EXPECT_NEAR(st.g_upper[r] - rows[r], chain.position_upper()[a] - q[a] - c * qd[a], 1e-12);
  }
}

// From a fast approach toward the limit both solvers plan a stop: every predicted state
// can still stop inside the range (the clamp's discrete braking distance), and so the
// clamp leaves the plan's first command alone.
TEST_P(OcpLimits, FastApproachIsPlannedToStopInsideTheRange) {
  for (const char* solver : {"gpsqp", "ipopt"}) {
    problems::PpfcOcp ocp(ppfc::testing::printing_panda(), ppfc::testing::cylinder_raster(),
                          limit_options(GetParam(), 0.0));
    const auto& c = ocp.chain();
    const double qmax = c.position_upper()[kJoint], amax = c.acceleration_limits()[kJoint];
    const double dt = ocp.options().dt;
    // 0.8 rad/s, 60 mrad from the limit: a plan that does not brake within the horizon
    // ends past the braking distance (0.026 rad) but inside the limit itself.
    const auto s = state_at_limit(ocp, qmax - 0.06, 0.8);
    ocp.set_state(s);
    nlp::SolverOptions so;
    so.hessian = nlp::HessianChoice::kGaussNewton;
    auto inner = nlp::make_solver(solver, so);
    control::OcpDriver driver(ocp);
    const auto sol = driver.solve(*inner, VectorXd::Zero(ocp.num_inputs()));
    ASSERT_TRUE(nlp::usable(sol.status)) << solver << ": " << sol.message;
    double q = s.q[kJoint], v = s.qd[kJoint];
    for (int i = 0; i < ocp.horizon(); ++i) {
      const double a = sol.mu[i * 7 + kJoint];
      q += dt * v + 0.5 * dt * dt * a;
      v += dt * a;
      EXPECT_LE(q + (v > 0 ? control::braking_distance(v, amax, dt) : 0.0), qmax + 1e-7)
          << solver << " step " << i + 1;
    }
    // The clamp accepts the plan's first command for joint 4.
    const double cmd = s.qd[kJoint] + dt * sol.mu[kJoint];
    const auto b =
        control::safe_command_bounds(s.q[kJoint], s.qd[kJoint], c.position_lower()[kJoint], qmax,
                                     c.velocity_limits()[kJoint], amax, dt);
    EXPECT_LE(cmd, b.upper + 1e-9) << solver;
  }
}

// Past the limit and still moving outward: the hard OCP has no feasible point; with the
// slacks both solvers return a plan that brakes at the acceleration limit and steers
// back, the slack measuring the unavoidable violation. With the letter's cost forms the
// velocity turns inward within the horizon. With ppfc's default forms (issue 15) the
// plan brakes as hard but ends the 80 ms horizon nearly at rest (+0.003 of +0.3 rad/s,
// measured 2026-12-17): it stops, and does not yet turn back (open in issue 14).
TEST_P(OcpLimits, StateOutsideTheFeasibleSetGetsAPlanThatSteersBack) {
  for (const bool letter_forms : {true, false}) {
    for (const char* solver : {"ipopt", "gpsqp"}) {
      SCOPED_TRACE(letter_forms ? "letter's cost forms" : "default cost forms");
      problems::OcpOptions hard_options = limit_options(GetParam(), 0.0);
      problems::OcpOptions soft_options = limit_options(GetParam(), 1e6);
      if (letter_forms) {
        for (problems::OcpOptions* o : {&hard_options, &soft_options}) {
          o->axis_term = problems::AxisTerm::kAlignment;
          o->velocity_term = problems::VelocityTerm::kJointVelocity;
        }
      }
      problems::PpfcOcp hard(ppfc::testing::printing_panda(), ppfc::testing::cylinder_raster(),
                             hard_options);
      problems::PpfcOcp soft(ppfc::testing::printing_panda(), ppfc::testing::cylinder_raster(),
                             soft_options);
      const auto& c = soft.chain();
      const double qmax = c.position_upper()[kJoint], amax = c.acceleration_limits()[kJoint];
      const auto s = state_at_limit(soft, qmax + 0.005, 0.3);
      nlp::SolverOptions so;
      so.hessian = nlp::HessianChoice::kGaussNewton;
      so.max_iterations = 200;
      hard.set_state(s);
      soft.set_state(s);
      auto inner_hard = nlp::make_solver(solver, so);
      auto inner_soft = nlp::make_solver(solver, so);
      control::OcpDriver dh(hard), ds(soft);
      const auto h = dh.solve(*inner_hard, VectorXd::Zero(hard.num_inputs()));
      EXPECT_FALSE(nlp::succeeded(h.status)) << solver << ": the hard OCP has no solution";
      const auto r = ds.solve(*inner_soft, VectorXd::Zero(soft.num_inputs()));
      // gpsqp on the sparse formulation stops at its iteration limit here (docs/ocp.md
      // "Limits that bind"); its best iterate must still be the right plan.
      const bool strict =
          GetParam() == problems::Formulation::kCondensed || std::string(solver) == "ipopt";
      ASSERT_TRUE(strict ? nlp::succeeded(r.status) : nlp::usable(r.status))
          << solver << ": " << r.message;
      // Braking as hard as allowed first, and the velocity turns back inward.
      EXPECT_NEAR(r.mu[kJoint], -amax, 1e-3 * amax) << solver;
      double v = s.qd[kJoint];
      for (int i = 0; i < soft.horizon(); ++i) v += soft.options().dt * r.mu[i * 7 + kJoint];
      if (letter_forms) {
        EXPECT_LT(v, 0.0) << solver;
      } else {
        EXPECT_LT(v, 0.05 * s.qd[kJoint]) << solver;  // at least stopped
      }
      // Velocity and acceleration stay hard.
      EXPECT_LE(r.mu.cwiseAbs().maxCoeff(), c.acceleration_limits().maxCoeff() + 1e-9);
      EXPECT_LE(r.constraint_violation, 1e-6) << solver;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Both, OcpLimits,
                         ::testing::Values(problems::Formulation::kCondensed,
                                           problems::Formulation::kSparse),
                         [](const ::testing::TestParamInfo<problems::Formulation>& p) {
                           return std::string(problems::to_string(p.param));
                         });

}  // namespace
