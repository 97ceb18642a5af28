// gpsqp on convex QPs: random QPs against Ipopt and an exact KKT check, degenerate
// active sets, infeasibility, bound-only and equality-only QPs, dense vs sparse paths,
// warm starts, budgets, options and the block detection.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "ppfc/nlp/solver.hpp"
#include "ppfc/solvers/gpsqp.hpp"
#include "ppfc/testing/qp_problem.hpp"

namespace {

using namespace ppfc;
using nlp::Index;
using nlp::Matrix;
using nlp::SolveStatus;
using nlp::Vector;
constexpr double kInf = nlp::kInfinity;

struct RandomQpSpec {
  int n = 10;
  int m_ineq = 8;
  int m_eq = 2;
  bool bounds = true;
  unsigned seed = 1;
  double density = 1.0;  // of A
};

ppfc::testing::QpProblem random_qp(const RandomQpSpec& spec) {
  std::mt19937 rng(spec.seed);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const int n = spec.n;
  const int m = spec.m_ineq + spec.m_eq;
  Matrix mm(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) mm(i, j) = normal(rng);
  Matrix p = mm * mm.transpose() / n + Matrix::Identity(n, n);
  Vector q(n);
  for (int i = 0; i < n; ++i) q[i] = 3.0 * normal(rng);
  Matrix a = Matrix::Zero(m, n);
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < n; ++j) {
      if (uni(rng) < spec.density) a(i, j) = normal(rng);
    }
    if (a.row(i).squaredNorm() == 0.0) a(i, i % n) = 1.0;
  }
  Vector xf(n);
  for (int i = 0; i < n; ++i) xf[i] = normal(rng);
  const Vector af = a * xf;
  Vector gl(m), gu(m);
  for (int i = 0; i < spec.m_ineq; ++i) {
    const double r = uni(rng);
    if (r < 0.33) {
      gl[i] = af[i] - uni(rng);
      gu[i] = kInf;
    } else if (r < 0.66) {
      gl[i] = -kInf;
      gu[i] = af[i] + uni(rng);
    } else {
      gl[i] = af[i] - uni(rng);
      gu[i] = af[i] + uni(rng);
    }
  }
  for (int i = spec.m_ineq; i < m; ++i) gl[i] = gu[i] = af[i];
  Vector xl = Vector::Constant(n, -kInf), xu = Vector::Constant(n, kInf);
  if (spec.bounds) {
    for (int i = 0; i < n; ++i) {
      xl[i] = xf[i] - uni(rng);
      xu[i] = xf[i] + uni(rng);
    }
  }
  return ppfc::testing::QpProblem(p, q, a, gl, gu, xl, xu, Vector::Zero(n));
}

// Exact KKT check of a QP result (conventions of problem.hpp).
void expect_kkt(ppfc::testing::QpProblem& qp, const nlp::SolveResult& r, double tol = 1e-7) {
  const auto& s = qp.structure();
  const Matrix& a = qp.constraint_matrix();
  Vector grad = qp.hessian() * r.x + qp.linear_term();
  const Vector res = grad + a.transpose() * r.lambda - r.z_lower + r.z_upper;
  EXPECT_LT(res.lpNorm<Eigen::Infinity>(), tol);
  EXPECT_LT(r.constraint_violation, tol);
  EXPECT_NEAR(r.kkt_residual, res.lpNorm<Eigen::Infinity>(), 1e-9);
  const Vector g = a * r.x;
  for (Index i = 0; i < s.num_constraints; ++i) {
    EXPECT_GE(g[i], s.g_lower[i] - tol);
    EXPECT_LE(g[i], s.g_upper[i] + tol);
    if (r.lambda[i] > tol) {
      EXPECT_NEAR(g[i], s.g_upper[i], tol) << "row " << i;
    }
    if (r.lambda[i] < -tol) {
      EXPECT_NEAR(g[i], s.g_lower[i], tol) << "row " << i;
    }
  }
  for (Index j = 0; j < s.num_variables; ++j) {
    EXPECT_GE(r.z_lower[j], 0.0);
    EXPECT_GE(r.z_upper[j], 0.0);
    if (r.z_lower[j] > tol) {
      EXPECT_NEAR(r.x[j], s.x_lower[j], tol);
    }
    if (r.z_upper[j] > tol) {
      EXPECT_NEAR(r.x[j], s.x_upper[j], tol);
    }
  }
}

nlp::SolverOptions with_backend(const std::string& name, const std::string& value) {
  nlp::SolverOptions o;
  o.backend[name] = value;
  return o;
}

TEST(GpsqpQp, RandomQpsMatchIpoptAndSatisfyKkt) {
  for (unsigned seed = 1; seed <= 20; ++seed) {
    RandomQpSpec spec;
    spec.seed = seed;
    spec.n = 6 + static_cast<int>(seed % 7);
    spec.m_ineq = 3 + static_cast<int>(seed % 9);
    spec.m_eq = static_cast<int>(seed % 3);
    spec.density = seed % 2 == 0 ? 1.0 : 0.5;
    auto qp = random_qp(spec);
    auto r = solvers::make_gpsqp_solver()->solve(qp);
    ASSERT_EQ(r.status, SolveStatus::kConverged) << "seed " << seed << ": " << r.message;
    expect_kkt(qp, r);
    auto ri = nlp::make_solver("ipopt")->solve(qp);
    ASSERT_TRUE(nlp::succeeded(ri.status)) << ri.message;
    EXPECT_NEAR(r.objective, ri.objective, 1e-6 * std::max(1.0, std::abs(ri.objective)))
        << "seed " << seed;
    EXPECT_LT((r.x - ri.x).lpNorm<Eigen::Infinity>(), 1e-5) << "seed " << seed;
    EXPECT_GT(r.counters.qp_iterations, 0.0);
    // Result fields agree with the generic evaluation.
    nlp::SolveResult copy = r;
    nlp::evaluate_result(qp, copy);
    EXPECT_NEAR(copy.objective, r.objective, 1e-12 * std::max(1.0, std::abs(r.objective)));
    EXPECT_NEAR(copy.kkt_residual, r.kkt_residual, 1e-10);
    EXPECT_NEAR(copy.constraint_violation, r.constraint_violation, 1e-12);
  }
}

TEST(GpsqpQp, QpSolvedInOneSqpIteration) {
  RandomQpSpec spec;
  spec.seed = 7;
  auto qp = random_qp(spec);
  auto r = solvers::make_gpsqp_solver()->solve(qp);
  ASSERT_EQ(r.status, SolveStatus::kConverged) << r.message;
  EXPECT_EQ(r.iterations, 1);
}

TEST(GpsqpQp, BoundOnlyQp) {
  RandomQpSpec spec;
  spec.m_ineq = 0;
  spec.m_eq = 0;
  spec.n = 15;
  auto qp = random_qp(spec);
  auto r = solvers::make_gpsqp_solver()->solve(qp);
  ASSERT_EQ(r.status, SolveStatus::kConverged) << r.message;
  expect_kkt(qp, r);
  auto ri = nlp::make_solver("ipopt")->solve(qp);
  EXPECT_NEAR(r.objective, ri.objective, 1e-6 * std::max(1.0, std::abs(ri.objective)));
}

TEST(GpsqpQp, EqualityOnlyQp) {
  RandomQpSpec spec;
  spec.m_ineq = 0;
  spec.m_eq = 4;
  spec.bounds = false;
  auto qp = random_qp(spec);
  auto r = solvers::make_gpsqp_solver()->solve(qp);
  ASSERT_EQ(r.status, SolveStatus::kConverged) << r.message;
  expect_kkt(qp, r);
  // Closed form from the KKT system.
  const Index n = qp.num_variables(), m = qp.num_constraints();
  Matrix k = Matrix::Zero(n + m, n + m);
  k.topLeftCorner(n, n) = qp.hessian();
  k.topRightCorner(n, m) = qp.constraint_matrix().transpose();
  k.bottomLeftCorner(m, n) = qp.constraint_matrix();
  Vector rhs(n + m);
  rhs << -qp.linear_term(), qp.structure().g_lower;
  const Vector sol = k.fullPivLu().solve(rhs);
  EXPECT_LT((r.x - sol.head(n)).lpNorm<Eigen::Infinity>(), 1e-9);
  EXPECT_LT((r.lambda - sol.tail(m)).lpNorm<Eigen::Infinity>(), 1e-8);
}

TEST(GpsqpQp, UnconstrainedQp) {
  RandomQpSpec spec;
  spec.m_ineq = 0;
  spec.m_eq = 0;
  spec.bounds = false;
  auto qp = random_qp(spec);
  auto r = solvers::make_gpsqp_solver()->solve(qp);
  ASSERT_EQ(r.status, SolveStatus::kConverged) << r.message;
  const Vector x = -qp.hessian().llt().solve(qp.linear_term());
  EXPECT_LT((r.x - x).lpNorm<Eigen::Infinity>(), 1e-10);
}

// min |x - (2, 2)|^2  s.t. x1 + x2 <= 2 written three times, x1 <= 1 (active at the
// solution (1, 1) with multiplier 0: degenerate), x2 <= 1 (likewise), x >= 0.
ppfc::testing::QpProblem degenerate_qp() {
  Matrix p = 2.0 * Matrix::Identity(2, 2);
  Vector q(2);
  q << -4.0, -4.0;
  Matrix a(5, 2);
  a << 1, 1, 1, 1, 2, 2, 1, 0, 0, 1;
  Vector gl = Vector::Constant(5, -kInf);
  Vector gu(5);
  gu << 2, 2, 4, 1, 1;
  return ppfc::testing::QpProblem(p, q, a, gl, gu, Vector::Zero(2), Vector::Constant(2, kInf),
                                  Vector::Zero(2));
}

TEST(GpsqpQp, DegenerateDuplicatedAndZeroMultiplierConstraints) {
  auto qp = degenerate_qp();
  for (const char* cauchy : {"auto", "never", "always"}) {
    auto r = solvers::make_gpsqp_solver(with_backend("cauchy_step", cauchy))->solve(qp);
    ASSERT_EQ(r.status, SolveStatus::kConverged) << cauchy << ": " << r.message;
    EXPECT_NEAR(r.x[0], 1.0, 1e-10);
    EXPECT_NEAR(r.x[1], 1.0, 1e-10);
    EXPECT_NEAR(r.objective, -6.0, 1e-10);
    expect_kkt(qp, r);
  }
}

// A vertex where many constraints meet (highly degenerate LP-like corner).
TEST(GpsqpQp, DegenerateVertexManyActiveConstraints) {
  const int n = 4, m = 12;
  std::mt19937 rng(3);
  std::normal_distribution<double> normal;
  Matrix a(m, n);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < n; ++j) a(i, j) = normal(rng);
  // Every row passes through x = 0: a x <= 0 for rows oriented so that x* = 0 is optimal.
  Vector q = Vector::Zero(n);
  for (int i = 0; i < m; ++i) q -= std::abs(normal(rng)) * a.row(i).transpose();
  ppfc::testing::QpProblem qp(Matrix::Identity(n, n), -q * 0 + q, a, Vector::Constant(m, -kInf),
                              Vector::Zero(m), Vector::Constant(n, -kInf),
                              Vector::Constant(n, kInf), Vector::Zero(n));
  auto r = solvers::make_gpsqp_solver()->solve(qp);
  ASSERT_EQ(r.status, SolveStatus::kConverged) << r.message;
  expect_kkt(qp, r);
  auto ri = nlp::make_solver("ipopt")->solve(qp);
  EXPECT_NEAR(r.objective, ri.objective, 1e-6);
}

TEST(GpsqpQp, InfeasibleQpIsReported) {
  // x1 + x2 >= 3 and x in [0, 1]^2.
  Matrix a(1, 2);
  a << 1, 1;
  ppfc::testing::QpProblem qp(Matrix::Identity(2, 2), Vector::Zero(2), a, Vector::Constant(1, 3.0),
                              Vector::Constant(1, kInf), Vector::Zero(2), Vector::Ones(2),
                              Vector::Zero(2));
  auto r = solvers::make_gpsqp_solver()->solve(qp);
  EXPECT_EQ(r.status, SolveStatus::kInfeasible) << r.message;
  // Inconsistent equalities.
  Matrix a2(2, 2);
  a2 << 1, 1, 2, 2;
  Vector b(2);
  b << 1, 3;
  ppfc::testing::QpProblem qp2(Matrix::Identity(2, 2), Vector::Zero(2), a2, b, b,
                               Vector::Constant(2, -kInf), Vector::Constant(2, kInf),
                               Vector::Zero(2));
  auto r2 = solvers::make_gpsqp_solver()->solve(qp2);
  EXPECT_EQ(r2.status, SolveStatus::kInfeasible) << r2.message;
}

TEST(GpsqpQp, DenseAndSparsePathsAgree) {
  RandomQpSpec spec;
  spec.n = 40;
  spec.m_ineq = 30;
  spec.m_eq = 5;
  spec.density = 0.1;
  spec.seed = 11;
  auto qp = random_qp(spec);
  auto rd = solvers::make_gpsqp_solver(with_backend("linear_solver", "dense"))->solve(qp);
  auto rs = solvers::make_gpsqp_solver(with_backend("linear_solver", "sparse"))->solve(qp);
  ASSERT_EQ(rd.status, SolveStatus::kConverged) << rd.message;
  ASSERT_EQ(rs.status, SolveStatus::kConverged) << rs.message;
  EXPECT_EQ(rd.counters.sparse_linear_algebra, 0.0);
  EXPECT_EQ(rs.counters.sparse_linear_algebra, 1.0);
  EXPECT_LT((rd.x - rs.x).lpNorm<Eigen::Infinity>(), 1e-9);
  EXPECT_NEAR(rd.objective, rs.objective, 1e-10 * std::max(1.0, std::abs(rd.objective)));
  expect_kkt(qp, rs);
}

TEST(GpsqpQp, WarmStartFromOwnSolutionIsCheap) {
  RandomQpSpec spec;
  spec.n = 20;
  spec.m_ineq = 25;
  spec.seed = 5;
  auto qp = random_qp(spec);
  solvers::GpsqpSolver solver;
  nlp::SolveResult r;
  solver.solve(qp, r, nlp::StartPoint::kProblemInitial);
  ASSERT_EQ(r.status, SolveStatus::kConverged) << r.message;
  const double cold_qp = r.counters.qp_iterations;
  const Vector x = r.x;
  solver.solve(qp, r, nlp::StartPoint::kPrimalDual);
  ASSERT_EQ(r.status, SolveStatus::kConverged) << r.message;
  EXPECT_LT((r.x - x).lpNorm<Eigen::Infinity>(), 1e-10);
  EXPECT_LE(r.counters.qp_iterations, 2.0);
  EXPECT_LT(r.counters.qp_iterations, cold_qp);
  EXPECT_EQ(r.counters.active_set_changes, 0.0);
}

TEST(GpsqpQp, InfeasibleStartIsProjectedFirst) {
  RandomQpSpec spec;
  spec.seed = 9;
  auto qp = random_qp(spec);
  qp.mutable_structure().x_initial = Vector::Constant(qp.num_variables(), 50.0);
  auto r = solvers::make_gpsqp_solver()->solve(qp);
  ASSERT_EQ(r.status, SolveStatus::kConverged) << r.message;
  EXPECT_GE(r.counters.projections, 1.0);
  expect_kkt(qp, r);
}

TEST(GpsqpQp, BudgetsReturnFeasibleIterate) {
  RandomQpSpec spec;
  spec.n = 30;
  spec.m_ineq = 40;
  spec.m_eq = 3;
  spec.seed = 4;
  auto qp = random_qp(spec);
  qp.mutable_structure().x_initial = Vector::Constant(qp.num_variables(), 5.0);
  {
    nlp::SolverOptions o;
    o.max_iterations = 0;
    auto r = solvers::make_gpsqp_solver(o)->solve(qp);
    EXPECT_EQ(r.status, SolveStatus::kMaxIterations) << r.message;
    EXPECT_LT(r.constraint_violation, 1e-8);  // the projected start
    EXPECT_TRUE(nlp::usable(r.status));
  }
  {
    nlp::SolverOptions o;
    o.backend["max_qp_iterations"] = 2;
    o.max_iterations = 1;
    auto r = solvers::make_gpsqp_solver(o)->solve(qp);
    EXPECT_EQ(r.status, SolveStatus::kMaxIterations) << r.message;
    EXPECT_LT(r.constraint_violation, 1e-8);
  }
  {
    nlp::SolverOptions o;
    o.time_budget = 1e-9;
    auto r = solvers::make_gpsqp_solver(o)->solve(qp);
    EXPECT_EQ(r.status, SolveStatus::kTimeBudget) << r.message;
    EXPECT_LT(r.constraint_violation, 1e-8);
  }
}

TEST(GpsqpQp, BadOptionsAreReported) {
  RandomQpSpec spec;
  auto qp = random_qp(spec);
  for (auto [name, value] : std::vector<std::pair<std::string, std::string>>{
           {"linear_solver", "ma57"}, {"no_such_option", "1"}, {"cauchy_step", "sometimes"}}) {
    const auto solver = solvers::make_gpsqp_solver(with_backend(name, value));
    EXPECT_NE(solver->option_problems().find(name), std::string::npos) << name;
    auto r = solver->solve(qp);
    EXPECT_EQ(r.status, SolveStatus::kInvalidOption) << name;
    EXPECT_EQ(r.message, solver->option_problems());
  }
  nlp::SolverOptions o;
  o.backend["sparse_threshold"] = 1.5;  // not an integer
  EXPECT_EQ(solvers::make_gpsqp_solver(o)->solve(qp).status, SolveStatus::kInvalidOption);
  nlp::SolverOptions o2;
  o2.tolerance = -1.0;
  EXPECT_EQ(solvers::make_gpsqp_solver(o2)->solve(qp).status, SolveStatus::kInvalidOption);
  nlp::SolverOptions o3;
  o3.hessian = nlp::HessianChoice::kQuasiNewton;
  o3.backend["linear_solver"] = std::string("sparse");
  EXPECT_EQ(solvers::make_gpsqp_solver(o3)->solve(qp).status, SolveStatus::kInvalidOption);
}

TEST(GpsqpQp, QuasiNewtonSolvesQp) {
  RandomQpSpec spec;
  spec.seed = 13;
  auto qp = random_qp(spec);
  nlp::SolverOptions o;
  o.hessian = nlp::HessianChoice::kQuasiNewton;
  o.max_iterations = 200;
  auto r = solvers::make_gpsqp_solver(o)->solve(qp);
  ASSERT_TRUE(nlp::succeeded(r.status)) << r.message;
  auto ri = nlp::make_solver("ipopt")->solve(qp);
  EXPECT_NEAR(r.objective, ri.objective, 1e-6 * std::max(1.0, std::abs(ri.objective)));
}

TEST(GpsqpQp, BlockDetection) {
  // 3 blocks: rows {0,1} on vars {0,3}, row 2 on var {1}, row 3 on vars {2,4}; var 5 free.
  nlp::SparsityPattern p;
  p.rows = 4;
  p.cols = 6;
  p.add(0, 0);
  p.add(1, 3);
  p.add(0, 3);
  p.add(2, 1);
  p.add(3, 2);
  p.add(3, 4);
  auto b = solvers::find_constraint_blocks(p);
  EXPECT_EQ(b.count, 3);
  EXPECT_EQ(b.row_block[0], b.row_block[1]);
  EXPECT_NE(b.row_block[0], b.row_block[2]);
  EXPECT_EQ(b.variable_block[5], -1);
  EXPECT_EQ(b.variable_block[0], b.variable_block[3]);
  EXPECT_EQ(b.variable_block[2], b.row_block[3]);
}

}  // namespace

// The letter's QP method (qp_method gradient_projection, N&W 16.7 / 18.6) on the random
// QPs, bound-only, equality-only and degenerate ones: the same optimum as the active-set
// method and Ipopt, and KKT with its own multipliers.
TEST(GpsqpQp, GradientProjectionMatchesTheActiveSetMethodAndIpopt) {
  const auto gp = with_backend("qp_method", "gradient_projection");
  std::vector<ppfc::testing::QpProblem> qps;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    RandomQpSpec spec;
    spec.seed = seed;
    spec.n = 6 + static_cast<int>(seed % 7);
    spec.m_ineq = 3 + static_cast<int>(seed % 9);
    spec.m_eq = static_cast<int>(seed % 3);
    spec.density = seed % 2 == 0 ? 1.0 : 0.5;
    qps.push_back(random_qp(spec));
  }
  RandomQpSpec bounds_only;
  bounds_only.m_ineq = 0;
  bounds_only.m_eq = 0;
  bounds_only.n = 15;
  qps.push_back(random_qp(bounds_only));
  RandomQpSpec equalities_only;
  equalities_only.m_ineq = 0;
  equalities_only.m_eq = 4;
  equalities_only.bounds = false;
  qps.push_back(random_qp(equalities_only));
  int moved = 0;
  for (std::size_t i = 0; i < qps.size(); ++i) {
    auto& qp = qps[i];
    const auto r = solvers::make_gpsqp_solver(gp)->solve(qp);
    ASSERT_EQ(r.status, SolveStatus::kConverged) << "qp " << i << ": " << r.message;
    expect_kkt(qp, r);
    const auto ra = solvers::make_gpsqp_solver()->solve(qp);
    const auto ri = nlp::make_solver("ipopt")->solve(qp);
    EXPECT_NEAR(r.objective, ra.objective, 1e-8 * std::max(1.0, std::abs(ra.objective))) << i;
    EXPECT_NEAR(r.objective, ri.objective, 1e-6 * std::max(1.0, std::abs(ri.objective))) << i;
    EXPECT_LT((r.x - ra.x).lpNorm<Eigen::Infinity>(), 1e-6) << "qp " << i;
    moved += r.counters.cauchy_steps > 0 ? 1 : 0;
  }
  // The method, not a fallback: Cauchy points were taken on most of them.
  EXPECT_GE(moved, static_cast<int>(qps.size()) / 2);
}

// The degenerate QP above (duplicated rows, zero multipliers at x* = (1, 1)).
TEST(GpsqpQp, GradientProjectionOnDegenerateConstraints) {
  auto qp = degenerate_qp();
  auto r = solvers::make_gpsqp_solver(with_backend("qp_method", "gradient_projection"))->solve(qp);
  ASSERT_EQ(r.status, SolveStatus::kConverged) << r.message;
  EXPECT_NEAR(r.x[0], 1.0, 1e-10);
  EXPECT_NEAR(r.x[1], 1.0, 1e-10);
  expect_kkt(qp, r);
  auto bad = solvers::make_gpsqp_solver(with_backend("qp_method", "projected"))->solve(qp);
  EXPECT_EQ(bad.status, SolveStatus::kInvalidOption);
  EXPECT_NE(bad.message.find("qp_method"), std::string::npos) << bad.message;
}
