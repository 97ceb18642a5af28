// gpsqp on general NLPs: the elastic fallback when the linearised constraints are
// inconsistent, local infeasibility, evaluation errors and invalid problems as statuses,
// budgets on a nonlinear problem, and the sparse path chosen automatically.
#include <gtest/gtest.h>

#include <cmath>

#include "ppfc/nlp/nlp.hpp"
#include "ppfc/nlp/solver.hpp"
#include "ppfc/solvers/gpsqp.hpp"
#include "ppfc/testing/qp_problem.hpp"

namespace {

using namespace ppfc;
using nlp::SolveStatus;
using nlp::Vector;
constexpr double kInf = nlp::kInfinity;

struct Quadratic2 {
  template <class T>
  T operator()(const Eigen::Matrix<T, 2, 1>& x) const {
    return (x[0] - 2.0) * (x[0] - 2.0) + (x[1] - 1.0) * (x[1] - 1.0);
  }
};
// g = x1^2 - 1: at x1 = 0 its linearisation 0 * d = 1 is inconsistent.
struct UnitX {
  template <class T>
  void operator()(const Eigen::Matrix<T, 2, 1>& x, Eigen::Matrix<T, 1, 1>& g) const {
    g[0] = x[0] * x[0] + 0.0 * x[1];
  }
};
// g = x1^2 + x2^2 <= -1: never satisfiable.
struct NegativeSquare {
  template <class T>
  void operator()(const Eigen::Matrix<T, 2, 1>& x, Eigen::Matrix<T, 1, 1>& g) const {
    g[0] = x[0] * x[0] + x[1] * x[1];
  }
};

template <class G>
std::unique_ptr<nlp::CompositeProblem> two_var_problem(double gl, double gu, Vector x0) {
  auto p = std::make_unique<nlp::CompositeProblem>();
  p->add_variables(
      nlp::VariableSet("x", Vector::Constant(2, -10.0), Vector::Constant(2, 10.0), std::move(x0)));
  p->add_cost(
      std::make_shared<nlp::AutoDiffCost<2, Quadratic2>>("f", std::vector<std::string>{"x"}));
  p->add_constraints(std::make_shared<nlp::AutoDiffConstraint<1, 2, G>>(
      "g", std::vector<std::string>{"x"}, Eigen::Matrix<double, 1, 1>(gl),
      Eigen::Matrix<double, 1, 1>(gu)));
  p->finalize();
  return p;
}

TEST(GpsqpNlp, ElasticModeWhenTheLinearisationIsInconsistent) {
  auto p = two_var_problem<UnitX>(1.0, 1.0, Vector::Zero(2));  // x1^2 = 1 from x1 = 0
  auto r = nlp::make_solver("gpsqp")->solve(*p);
  ASSERT_EQ(r.status, SolveStatus::kConverged) << r.message;
  EXPECT_GE(r.counters.elastic_qps, 1.0);
  EXPECT_NEAR(r.x[0], 1.0, 1e-8);
  EXPECT_NEAR(r.x[1], 1.0, 1e-8);
  EXPECT_NEAR(r.objective, 1.0, 1e-8);
  EXPECT_LT(r.kkt_residual, 1e-7);
}

TEST(GpsqpNlp, LocallyInfeasibleProblemIsReported) {
  Vector x0(2);
  x0 << 0.5, 0.5;
  auto p = two_var_problem<NegativeSquare>(-kInf, -1.0, x0);
  nlp::SolverOptions o;
  o.max_iterations = 200;
  auto r = nlp::make_solver("gpsqp", o)->solve(*p);
  EXPECT_EQ(r.status, SolveStatus::kInfeasible) << r.message;
}

struct NanAwayFromStart {
  template <class T>
  T operator()(const Eigen::Matrix<T, 1, 1>& x) const {
    using std::sqrt;
    return sqrt(x[0] - 0.5) + (x[0] - 3.0) * (x[0] - 3.0);
  }
};

TEST(GpsqpNlp, EvaluationErrorIsAStatusWithTheComponentName) {
  nlp::CompositeProblem p;
  p.add_variables(nlp::VariableSet("x", Vector::Constant(1, -1.0), Vector::Constant(1, 1.0),
                                   Vector::Constant(1, -0.5)));
  p.add_cost(std::make_shared<nlp::AutoDiffCost<1, NanAwayFromStart>>(
      "sqrt_term", std::vector<std::string>{"x"}));
  p.finalize();
  auto r = nlp::make_solver("gpsqp")->solve(p);
  EXPECT_EQ(r.status, SolveStatus::kEvaluationError);
  EXPECT_NE(r.message.find("sqrt_term"), std::string::npos) << r.message;
}

TEST(GpsqpNlp, InvalidProblemIsAStatus) {
  ppfc::testing::QpProblem qp(nlp::Matrix::Identity(2, 2), Vector::Zero(2), nlp::Matrix::Ones(1, 2),
                              Vector::Constant(1, 1.0), Vector::Constant(1, 0.0), Vector::Zero(2),
                              Vector::Ones(2), Vector::Zero(2));  // g_lower > g_upper
  auto r = nlp::make_solver("gpsqp")->solve(qp);
  EXPECT_EQ(r.status, SolveStatus::kInvalidProblem) << r.message;
  // A warm start of the wrong size.
  ppfc::testing::QpProblem ok(nlp::Matrix::Identity(2, 2), Vector::Zero(2), nlp::Matrix::Ones(1, 2),
                              Vector::Constant(1, 0.0), Vector::Constant(1, 1.0), Vector::Zero(2),
                              Vector::Ones(2), Vector::Zero(2));
  nlp::SolveResult res;
  res.x = Vector::Zero(3);
  auto s = nlp::make_solver("gpsqp");
  s->solve(ok, res, nlp::StartPoint::kPrimal);
  EXPECT_EQ(res.status, SolveStatus::kInvalidProblem) << res.message;
  // ... and the solver still works afterwards.
  s->solve(ok, res, nlp::StartPoint::kProblemInitial);
  EXPECT_EQ(res.status, SolveStatus::kConverged) << res.message;
}

TEST(GpsqpNlp, NonlinearProblemBudgets) {
  auto p = two_var_problem<UnitX>(1.0, 1.0, Vector::Zero(2));
  nlp::SolverOptions o;
  o.max_iterations = 1;
  auto r = nlp::make_solver("gpsqp", o)->solve(*p);
  EXPECT_EQ(r.status, SolveStatus::kMaxIterations) << r.message;
  EXPECT_EQ(r.iterations, 1);
  EXPECT_TRUE(r.x.allFinite());
  nlp::SolverOptions t;
  t.time_budget = 1e-12;
  r = nlp::make_solver("gpsqp", t)->solve(*p);
  EXPECT_EQ(r.status, SolveStatus::kTimeBudget) << r.message;
}

// A long banded QP (n = 2000, tridiagonal Hessian, sparse coupling rows, bounds): the
// automatic choice is CHOLMOD, and forcing dense gives the same answer.
TEST(GpsqpNlp, LongBandedQpUsesTheSparsePathAutomatically) {
  const int n = 600, m = 200;
  nlp::Matrix h = nlp::Matrix::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    h(i, i) = 4.0;
    if (i + 1 < n) h(i, i + 1) = h(i + 1, i) = -1.0;
  }
  nlp::Matrix a = nlp::Matrix::Zero(m, n);
  for (int r = 0; r < m; ++r) {
    a(r, 3 * r) = 1.0;
    a(r, 3 * r + 1) = 1.0;
    a(r, 3 * r + 2) = -0.5;
  }
  Vector q(n);
  for (int i = 0; i < n; ++i) q[i] = std::sin(0.05 * i) * 3.0;
  ppfc::testing::QpProblem qp(h, q, a, Vector::Constant(m, -0.3), Vector::Constant(m, 0.3),
                              Vector::Constant(n, -0.5), Vector::Constant(n, 0.6), Vector::Zero(n));
  auto rs = nlp::make_solver("gpsqp")->solve(qp);
  ASSERT_EQ(rs.status, SolveStatus::kConverged) << rs.message;
  EXPECT_EQ(rs.counters.sparse_linear_algebra, 1.0);
  EXPECT_EQ(rs.counters.constraint_blocks, m);
  nlp::SolverOptions o;
  o.backend["linear_solver"] = std::string("dense");
  auto rd = nlp::make_solver("gpsqp", o)->solve(qp);
  ASSERT_EQ(rd.status, SolveStatus::kConverged) << rd.message;
  EXPECT_EQ(rd.counters.sparse_linear_algebra, 0.0);
  EXPECT_LT((rs.x - rd.x).lpNorm<Eigen::Infinity>(), 1e-9);
  EXPECT_LT(rs.kkt_residual, 1e-8);
  RecordProperty("sparse_time_us", std::to_string(1e6 * rs.wall_time));
  RecordProperty("dense_time_us", std::to_string(1e6 * rd.wall_time));
  std::printf("n = %d: sparse %.2f ms, dense %.2f ms, %d QP iterations\n", n, 1e3 * rs.wall_time,
              1e3 * rd.wall_time, rs.counters.qp_iterations);
}

}  // namespace
