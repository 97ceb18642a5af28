// Real-time iterations (controller.mode rti, docs/gpsqp.md section 14) on the printing
// OCP: the first iterate is one SQP iteration of the converged solver from the same
// point, the state measured after the preparation enters the step, and the feedback
// allocates nothing. Replaces the global allocation functions: its own executable.
#include <gtest/gtest.h>

#include "ppfc/control/controller.hpp"
#include "ppfc/control/ocp_driver.hpp"
#include "ppfc/testing/allocation_counter.hpp"
#include "ppfc/testing/ocp_fixture.hpp"

namespace {

using namespace ppfc;
using Eigen::VectorXd;

struct PrintingOcp {
  std::shared_ptr<problems::PpfcOcp> ocp;
  problems::OcpState state;

  PrintingOcp() {
    auto chain = ppfc::testing::printing_panda();
    auto path = ppfc::testing::cylinder_raster(2);
    ocp = std::make_shared<problems::PpfcOcp>(chain, path, problems::OcpOptions{});
    state.q = ppfc::testing::solve_ik(chain, path.point(0), path.axis(0));
    state.qd = VectorXd::Zero(7);
    state.u0 = VectorXd::Zero(7);
    ocp->set_state(state);
  }
};

nlp::SolverOptions gauss_newton(int max_iterations = 50) {
  nlp::SolverOptions so;
  so.hessian = nlp::HessianChoice::kGaussNewton;
  so.tolerance = 1e-10;
  so.max_iterations = max_iterations;
  return so;
}

TEST(RealTimeIteration, FirstIterateIsOneSqpIterationOfTheConvergedSolver) {
  PrintingOcp su;
  auto& problem = su.ocp->problem();
  // A moving start (the tool at rest must accelerate) from mu = 0: a long first step.
  const VectorXd x0 =
      ppfc::testing::frozen_variables(*su.ocp, su.state, VectorXd::Zero(su.ocp->num_inputs()));
  auto sqp = nlp::make_solver("gpsqp", gauss_newton(1));
  nlp::SolveResult one;
  one.x = x0;
  sqp->solve(problem, one, nlp::StartPoint::kPrimal);
  ASSERT_EQ(one.iterations, 1);
  ASSERT_EQ(one.counters.line_search_backtracks, 0);  // a full step: RTI's step

  auto rti = nlp::make_solver("gpsqp", gauss_newton());
  ASSERT_TRUE(rti->offers_real_time_iterations());
  nlp::SolveResult r;
  r.x = x0;
  rti->prepare(problem, r, nlp::StartPoint::kPrimal);
  ASSERT_TRUE(nlp::usable(r.status)) << r.message;
  rti->feedback(problem, r);
  ASSERT_TRUE(nlp::usable(r.status)) << r.message;
  EXPECT_EQ(r.iterations, 1);
  EXPECT_GT((one.x - x0).lpNorm<Eigen::Infinity>(), 1e-3);
  EXPECT_LE((r.x - one.x).lpNorm<Eigen::Infinity>(), 1e-12);
  EXPECT_LE((r.lambda - one.lambda).lpNorm<Eigen::Infinity>(),
            1e-9 * (1.0 + one.lambda.lpNorm<Eigen::Infinity>()));
}

TEST(RealTimeIteration, TheFeedbackUsesTheStateMeasuredAfterThePreparation) {
  // Prepared at one state, fed back at another (1e-3 rad/s faster per joint): the step
  // is the converged solver's first step at the second state from the same point up to
  // the Hessian (prepared at the first state, and the Gauss-Newton matrix depends on q'),
  // so close to it, and far from the step at the first state.
  PrintingOcp su;
  auto& problem = su.ocp->problem();
  const VectorXd mu0 = VectorXd::Zero(su.ocp->num_inputs());
  const VectorXd x0 = ppfc::testing::frozen_variables(*su.ocp, su.state, mu0);
  problems::OcpState moved = su.state;
  moved.qd.setConstant(1e-3);  // rad/s

  auto rti = nlp::make_solver("gpsqp", gauss_newton());
  nlp::SolveResult prepared_only;
  prepared_only.x = x0;
  rti->prepare(problem, prepared_only, nlp::StartPoint::kPrimal);
  rti->feedback(problem, prepared_only);  // same state
  nlp::SolveResult r;
  r.x = x0;
  rti->prepare(problem, r, nlp::StartPoint::kPrimal);
  su.ocp->set_state(moved);
  rti->feedback(problem, r);
  ASSERT_TRUE(nlp::usable(r.status)) << r.message;

  auto sqp = nlp::make_solver("gpsqp", gauss_newton(1));
  nlp::SolveResult one;
  one.x = x0;
  sqp->solve(problem, one, nlp::StartPoint::kPrimal);  // at the moved state
  ASSERT_EQ(one.counters.line_search_backtracks, 0) << (one.x - x0).lpNorm<Eigen::Infinity>();
  const double to_moved = (r.x - one.x).lpNorm<Eigen::Infinity>();
  const double to_prepared = (r.x - prepared_only.x).lpNorm<Eigen::Infinity>();
  EXPECT_GT(to_prepared, 1e-2);
  // Measured: 0.012 against 0.164. A feedback that ignored the new state would give 1.
  EXPECT_LT(to_moved, 0.15 * to_prepared);
}

TEST(RealTimeIteration, IpoptRefusesRealTimeIterations) {
  PrintingOcp su;
  auto ipopt = nlp::make_solver("ipopt", gauss_newton());
  EXPECT_FALSE(ipopt->offers_real_time_iterations());
  nlp::SolveResult r;
  r.x = ppfc::testing::frozen_variables(*su.ocp, su.state, VectorXd::Zero(su.ocp->num_inputs()));
  ipopt->prepare(su.ocp->problem(), r, nlp::StartPoint::kPrimal);
  EXPECT_EQ(r.status, nlp::SolveStatus::kInvalidOption);
  EXPECT_NE(r.message.find("real-time"), std::string::npos) << r.message;
  control::ControllerOptions rti;
  rti.solve_mode = control::SolveMode::kRealTime;
  EXPECT_THROW(control::PpfcController(su.ocp, nlp::make_solver("ipopt"), nullptr, rti),
               std::invalid_argument);
}

TEST(RealTimeIteration, TheFeedbackAllocatesNothing) {
  PrintingOcp su;
  control::OcpDriver driver(*su.ocp);
  auto solver = nlp::make_solver("gpsqp", gauss_newton());
  control::OcpSolution sol;
  VectorXd mu = VectorXd::Zero(su.ocp->num_inputs());
  problems::OcpState measured = su.state;
  const int n = su.ocp->num_joints();
  long allocations = 0;
  for (int period = 0; period < 12; ++period) {
    driver.prepare(*solver, mu);
    ASSERT_TRUE(driver.prepared());
    // The measurement differs from the prediction: the robot moved on with u_1.
    measured.qd += su.ocp->options().dt * mu.head(n) + VectorXd::Constant(n, 1e-3);
    measured.q += su.ocp->options().dt * measured.qd;
    su.ocp->set_state(measured);
    const auto count = ppfc::testing::count_allocations([&] { driver.feedback(*solver, sol); });
    ASSERT_TRUE(nlp::usable(sol.status)) << sol.message;
    ASSERT_EQ(sol.inner_iterations, 1);
    if (period >= 2) allocations += count.operator_new + count.malloc;
    mu.head((su.ocp->horizon() - 1) * n) = sol.mu.tail((su.ocp->horizon() - 1) * n);
  }
  EXPECT_EQ(allocations, 0);
}

}  // namespace
