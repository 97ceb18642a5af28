// Evaluations of an Opti problem (expression cost, least-squares residuals, linear and
// nonlinear expression constraints, a parameter) allocate nothing after it is built, at
// new points and after a parameter changed; neither do the PPFC path terms through the
// layer (an external kinematics node) at new states and segments.
#include <gtest/gtest.h>

#include "ppfc/nlp/opti.hpp"
#include "ppfc/problems/expr_axis_terms.hpp"
#include "ppfc/problems/expr_path_terms.hpp"
#include "ppfc/testing/allocation_counter.hpp"  // this executable's allocator: counted
#include "ppfc/testing/ocp_fixture.hpp"

using namespace ppfc::nlp;

TEST(ExprNoAllocation, EvaluationsAllocateNothing) {
  Opti opti;
  const ExprVector x = opti.variable("x", 4, -5.0, 5.0, Vector::Constant(4, 0.5));
  const Expr p = opti.scalar_parameter("p", 2.0);
  opti.minimize(square(x[0] - p) + 10.0 * square(x[1] - x[0] * x[0]) + exp(0.1 * x[2]) * x[3] +
                pow(1.5 + tanh(x[3]), x[2]));
  opti.subject_to(x[0] + x[1] + x[2] <= 3.0);
  opti.subject_to(x[0] * sin(x[1]) + atan2(x[2], 2.0 + x[3] * x[3]) >= -1.0);
  opti.subject_to((0.5 <= sqrt(1.0 + square(x[3])) * abs(x[0])) <= 4.0);
  CompositeProblem& problem = opti.problem();
  const ProblemStructure& s = problem.structure();
  Vector grad(s.num_variables), g(s.num_constraints), jac(s.jacobian.nnz());
  Vector hess(s.hessian_exact.nnz()), gn(s.hessian_gauss_newton.nnz());
  const Vector lambda = Vector::Constant(s.num_constraints, 0.3);
  Vector xv = s.x_initial;
  double f = 0;
  auto evaluate_all = [&] {
    f += problem.objective(xv);
    problem.gradient(xv, grad);
    problem.constraints(xv, g);
    problem.jacobian_values(xv, jac);
    problem.hessian_values(HessianMode::kExact, xv, 1.0, lambda, hess);
    problem.hessian_values(HessianMode::kGaussNewton, xv, 1.0, lambda, gn);
  };
  evaluate_all();  // first use
  for (int k = 0; k < 3; ++k) {
    xv[k] += 0.1;
    const auto count = ppfc::testing::count_allocations(evaluate_all);
    EXPECT_EQ(count.operator_new, 0) << "new point " << k;
    EXPECT_EQ(count.malloc, 0) << "new point " << k;
  }
  const double before = problem.objective(xv);
  const auto count = ppfc::testing::count_allocations([&] {
    opti.set_value(p, 1.0);
    evaluate_all();
  });
  EXPECT_EQ(count.operator_new + count.malloc, 0);
  EXPECT_NE(problem.objective(xv), before);  // the parameter reached the tapes
}

TEST(ExprNoAllocation, PathTermsWithTheExternalKinematicsAllocateNothing) {
  const ppfc::kinematics::Chain chain = ppfc::testing::printing_panda();
  const ppfc::problems::Path path = ppfc::testing::cylinder_raster();
  ppfc::problems::ExprPathTerms terms(chain);
  const int n = chain.num_joints();
  const ppfc::problems::Segment& s = path.segment(0);
  Eigen::VectorXd q = ppfc::testing::solve_ik(chain, s.p, s.n),
                  qd = Eigen::VectorXd::Constant(n, 0.1);
  Eigen::Vector3d r;
  Eigen::MatrixXd dq(3, n), dqd(3, n);
  auto evaluate = [&](std::size_t k) {
    terms.set_segment(path.segment(k), 0.012);
    terms.calc(q, qd, r);
    terms.calc_diff(q, qd, dq, dqd);
  };
  evaluate(0);  // first use
  for (std::size_t k = 1; k < 4; ++k) {
    q[0] += 0.01;
    qd[1] -= 0.02;
    const auto count = ppfc::testing::count_allocations([&] { evaluate(k); });
    EXPECT_EQ(count.operator_new + count.malloc, 0) << "segment " << k;
  }
  EXPECT_NE(dqd.row(2).norm(), 0.0);
}

TEST(ExprNoAllocation, BlendedAxisCrossAllocatesNothing) {
  const ppfc::kinematics::Chain chain = ppfc::testing::printing_panda();
  const ppfc::problems::Path path = ppfc::testing::cylinder_raster();
  ppfc::problems::ExprBlendedAxisCross term(chain);
  const int n = chain.num_joints();
  const ppfc::problems::Segment& s = path.segment(1);
  // Near the start corner of segment 1: inside its blend window.
  Eigen::VectorXd q = ppfc::testing::solve_ik(chain, s.p + 0.05 * s.length * s.e, s.n);
  Eigen::Vector3d r;
  Eigen::MatrixXd dq(3, n);
  auto evaluate = [&](std::size_t k) {
    term.set_segment(path, k);
    term.calc(q, r);
    term.calc_diff(q, dq);
  };
  evaluate(1);  // first use
  for (std::size_t k = 0; k < 4; ++k) {
    q[0] += 1e-4;
    const auto count = ppfc::testing::count_allocations([&] { evaluate(k); });
    EXPECT_EQ(count.operator_new + count.malloc, 0) << "segment " << k;
  }
  EXPECT_GT(dq.norm(), 0.0);
}
