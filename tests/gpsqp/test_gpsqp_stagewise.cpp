// gpsqp's structured path (docs/gpsqp.md section 15) against the dense path: random
// stage-wise QPs with active bounds and rows (one SQP iteration each: exact Hessian) and
// the PPFC OCP's sparse formulation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "ppfc/nlp/solver.hpp"
#include "ppfc/problems/ocp.hpp"
#include "ppfc/solvers/gpsqp.hpp"
#include "ppfc/testing/ocp_fixture.hpp"
#include "ppfc/testing/qp_problem.hpp"

namespace {

using namespace ppfc;
using nlp::Index;
using nlp::Matrix;
using nlp::Vector;

// min sum_k |x_k|^2_Q + |u_k|^2_R + w |u_k - u_{k-1}|^2 + c'z  s.t. x_k = A x_{k-1} + B u_k
// (x_{-1} = x0), |u| <= umax, |x| <= xmax, one row per stage 1'x_k <= s_k. Variables
// ordered all u first, then all x (as the OCP), so stages are not contiguous. Q is only
// positive semidefinite (rank 1), as a Gauss-Newton Hessian in the states. With `global`:
// one slack sigma >= 0 shared by every stage row (1'x_k - sigma <= s_k, cost sigma +
// sigma^2 / 2), as the OCP's position slacks: a global variable.
std::unique_ptr<ppfc::testing::QpProblem> random_stage_qp(int stages, std::mt19937& rng,
                                                          bool global = false) {
  const int nx = 3, nu = 2;
  std::normal_distribution<double> g(0.0, 1.0);
  auto rnd = [&](int r, int c) {
    return Matrix(Matrix::NullaryExpr(r, c, [&] { return g(rng); }));
  };
  const Matrix a = 0.8 * Matrix::Identity(nx, nx) + 0.1 * rnd(nx, nx), b = rnd(nx, nu);
  const Vector x0 = 0.5 * rnd(nx, 1);
  const Index ns = (nx + nu) * stages, n = ns + (global ? 1 : 0);
  auto iu = [&](int k) { return nu * k; };
  auto ix = [&](int k) { return nu * stages + nx * k; };
  Matrix p = Matrix::Zero(n, n);
  for (int k = 0; k < stages; ++k) {
    const Vector v = rnd(nx, 1);
    p.block(ix(k), ix(k), nx, nx) = v * v.transpose();
    const Matrix r = rnd(nu, nu);
    p.block(iu(k), iu(k), nu, nu) = r * r.transpose() + 0.1 * Matrix::Identity(nu, nu);
    if (k > 0) {  // input rate
      p.block(iu(k), iu(k), nu, nu) += Matrix::Identity(nu, nu);
      p.block(iu(k - 1), iu(k - 1), nu, nu) += Matrix::Identity(nu, nu);
      p.block(iu(k), iu(k - 1), nu, nu) -= Matrix::Identity(nu, nu);
      p.block(iu(k - 1), iu(k), nu, nu) -= Matrix::Identity(nu, nu);
    }
  }
  const Index m = (nx + 1) * stages;
  Matrix ac = Matrix::Zero(m, n);
  Vector gl = Vector::Zero(m), gu = Vector::Zero(m);
  for (int k = 0; k < stages; ++k) {
    const Index r = (nx + 1) * k;
    ac.block(r, ix(k), nx, nx) = Matrix::Identity(nx, nx);
    ac.block(r, iu(k), nx, nu) = -b;
    if (k > 0) ac.block(r, ix(k - 1), nx, nx) = -a;
    if (k == 0) gl.segment(r, nx) = a * x0;
    gu.segment(r, nx) = gl.segment(r, nx);
    ac.block(r + nx, ix(k), 1, nx).setOnes();
    if (global) ac(r + nx, ns) = -1.0;
    gl[r + nx] = -nlp::kInfinity;
    gu[r + nx] = 0.8 + 0.3 * g(rng);
  }
  Vector xl(n), xu(n);
  xl.head(nu * stages).setConstant(-0.4);
  xu.head(nu * stages).setConstant(0.4);
  xl.segment(nu * stages, nx * stages).setConstant(-1.5);
  xu.segment(nu * stages, nx * stages).setConstant(1.5);
  if (global) {
    xl[ns] = 0.0;
    xu[ns] = nlp::kInfinity;
    p(ns, ns) = 1.0;
  }
  // A feasible start: simulate u = 0 (clipped) and let the first gpsqp projection fix it.
  Vector z0 = Vector::Zero(n), x = x0;
  for (int k = 0; k < stages; ++k) {
    x = a * x;
    z0.segment(ix(k), nx) = x;
  }
  Vector q = 3.0 * rnd(static_cast<int>(n), 1);
  if (global) q[ns] = 1.0;
  auto qp = std::make_unique<ppfc::testing::QpProblem>(p, q, ac, gl, gu, xl, xu, z0);
  std::vector<std::vector<Index>> vars(static_cast<std::size_t>(stages));
  for (int k = 0; k < stages; ++k) {
    for (int j = 0; j < nu; ++j) vars[static_cast<std::size_t>(k)].push_back(iu(k) + j);
    for (int j = 0; j < nx; ++j) vars[static_cast<std::size_t>(k)].push_back(ix(k) + j);
  }
  qp->set_stages(std::move(vars), global ? std::vector<Index>{ns} : std::vector<Index>{});
  return qp;
}

nlp::SolveResult solve(nlp::Problem& problem, const char* linear_solver, int max_iterations = 50) {
  nlp::SolverOptions so;
  so.tolerance = 1e-10;
  so.max_iterations = max_iterations;
  so.hessian = nlp::HessianChoice::kExact;
  so.backend["linear_solver"] = std::string(linear_solver);
  nlp::SolveResult r;
  nlp::make_solver("gpsqp", so)->solve(problem, r, nlp::StartPoint::kProblemInitial);
  return r;
}

int active_bounds(const nlp::ProblemStructure& s, const Vector& x) {
  int count = 0;
  for (Index j = 0; j < s.num_variables; ++j) {
    count += std::min(x[j] - s.x_lower[j], s.x_upper[j] - x[j]) < 1e-9 ? 1 : 0;
  }
  return count;
}

// The most active constraints (bounds and inequality rows, with a nonzero multiplier)
// of any stage at the dense path's solution (stages: 2 inputs then 3 states, as built).
int max_stage_activity(const ppfc::testing::QpProblem& qp, const nlp::SolveResult& r) {
  const auto& s = qp.structure();
  const int nu = 2, nx = 3;
  const auto stages = static_cast<int>(s.num_variables / (nu + nx));  // a global slack: + 1
  int most = 0;
  for (int k = 0; k < stages; ++k) {
    int count = 0;
    auto bound = [&](Index j) {
      count += std::abs(r.z_lower[j]) + std::abs(r.z_upper[j]) > 1e-8 ? 1 : 0;
    };
    for (int j = 0; j < nu; ++j) bound(nu * k + j);
    for (int j = 0; j < nx; ++j) bound(nu * stages + nx * k + j);
    count += std::abs(r.lambda[(nx + 1) * k + nx]) > 1e-8 ? 1 : 0;
    most = std::max(most, count);
  }
  return most;
}

TEST(GpsqpStagewise, RandomStageQpsEqualTheDensePathWithActiveBounds) {
  std::mt19937 rng(7);
  int with_bounds = 0, with_rows = 0;
  int global_active = 0, global_positive = 0, compared = 0, stopped = 0, crowded = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const bool global = trial >= 20;
    auto qp = random_stage_qp(4 + trial % 9, rng, global);
    const auto rd = solve(*qp, "dense");
    const auto rs = solve(*qp, "structured");
    if (rd.status == nlp::SolveStatus::kInfeasible) {  // a random instance without a solution
      EXPECT_EQ(rs.status, nlp::SolveStatus::kInfeasible) << "trial " << trial;
      continue;
    }
    ++compared;
    ASSERT_EQ(rd.status, nlp::SolveStatus::kConverged) << "trial " << trial << ": " << rd.message;
    // Every QP must solve, also with a stage holding more working constraints than its
    // inputs (the regularised block and the refinement).
    EXPECT_EQ(rs.status, nlp::SolveStatus::kConverged) << "trial " << trial << ": " << rs.message;
    if (rs.status != nlp::SolveStatus::kConverged) {
      ++stopped;
      continue;
    }
    crowded += max_stage_activity(*qp, rd) > 2 ? 1 : 0;
    EXPECT_EQ(rs.counters.sparse_linear_algebra, 2);
    EXPECT_EQ(rd.counters.sparse_linear_algebra, 0);
    const double scale = 1.0 + rd.x.lpNorm<Eigen::Infinity>();
    EXPECT_LT((rs.x - rd.x).lpNorm<Eigen::Infinity>(), 1e-9 * scale) << "trial " << trial;
    const double lscale = 1.0 + rd.lambda.lpNorm<Eigen::Infinity>();
    EXPECT_LT((rs.lambda - rd.lambda).lpNorm<Eigen::Infinity>(), 1e-7 * lscale)
        << "trial " << trial;
    EXPECT_LT((rs.z_lower - rd.z_lower).lpNorm<Eigen::Infinity>(), 1e-7 * lscale);
    EXPECT_LT((rs.z_upper - rd.z_upper).lpNorm<Eigen::Infinity>(), 1e-7 * lscale);
    EXPECT_NEAR(rs.objective, rd.objective, 1e-10 * (1.0 + std::abs(rd.objective)));
    with_bounds += active_bounds(qp->structure(), rd.x) > 0 ? 1 : 0;
    bool row_active = false;
    for (Index r = 0; r < qp->num_constraints(); ++r) {
      row_active = row_active || (qp->structure().g_lower[r] != qp->structure().g_upper[r] &&
                                  std::abs(rd.lambda[r]) > 1e-8);
    }
    with_rows += row_active ? 1 : 0;
    if (global) {
      const double sigma = rd.x[qp->num_variables() - 1];
      (sigma < 1e-9 ? global_active : global_positive) += 1;
    }
  }
  // The global variable both at its bound and free (the border with and without a bound).
  EXPECT_GE(global_active, 3);
  EXPECT_GE(global_positive, 2);
  // The comparison covers the hard case: binding bounds and binding stage rows, and
  // stages with more active constraints than inputs (2).
  std::printf("%d of 40 compared, %d not converged, %d with a stage of > 2 active constraints\n",
              compared - stopped, stopped, crowded);
  EXPECT_EQ(stopped, 0);
  EXPECT_GE(compared, 35);
  EXPECT_GE(crowded, 10);
  EXPECT_GE(with_bounds, 15);
  EXPECT_GE(with_rows, 5);
}

TEST(GpsqpStagewise, RefusesAProblemWithoutStages) {
  std::mt19937 rng(1);
  auto qp = random_stage_qp(4, rng);
  const auto& st = qp->structure();
  ppfc::testing::QpProblem plain(qp->hessian(), qp->linear_term(), qp->constraint_matrix(),
                                 st.g_lower, st.g_upper, st.x_lower, st.x_upper, st.x_initial);
  const auto r = solve(plain, "structured");
  EXPECT_EQ(r.status, nlp::SolveStatus::kInvalidProblem);
  EXPECT_NE(r.message.find("stage structure"), std::string::npos) << r.message;
}

problems::OcpState printing_state(const problems::PpfcOcp& ocp) {
  const auto& seg = ocp.path().segment(3);
  problems::OcpState s;
  s.q = ppfc::testing::solve_ik(ocp.chain(), seg.p + 0.3 * seg.length * seg.e, seg.n);
  s.qd = Eigen::VectorXd::Constant(7, 0.02);
  s.u0 = Eigen::VectorXd::Zero(7);
  s.k0 = 3;
  return s;
}

// One SQP iteration of the OCP's sparse formulation: the QP on the structured path equals
// the one of the dense path (null-space reduction of the dynamics) at hp 8 and 24, from a
// state moving towards joint 4's upper position limit (position and acceleration bounds
// bind).
TEST(GpsqpStagewise, OcpQpStepEqualsTheDensePath) {
  for (const int hp : {8, 24}) {
    problems::OcpOptions oo;
    oo.formulation = problems::Formulation::kSparse;
    oo.hp = hp;
    problems::PpfcOcp ocp(ppfc::testing::printing_panda(), ppfc::testing::cylinder_raster(), oo);
    ASSERT_NE(ocp.problem().stage_structure(), nullptr);
    auto state = printing_state(ocp);
    const Index q4 = 7 * hp + 3;  // s = [q_1; q'_1; ...]: joint 4 of q_1
    state.q[3] = ocp.problem().structure().x_upper[q4] - 0.008;
    state.qd[3] = 0.4;
    ocp.set_state(state);
    Eigen::VectorXd mu = Eigen::VectorXd::Zero(ocp.num_inputs()), x;
    std::vector<std::size_t> k;
    ocp.track(mu, k);
    ocp.freeze_segments(k);
    ocp.variables_from_mu(mu, x);
    nlp::SolverOptions so;
    so.tolerance = 1e-12;
    so.max_iterations = 1;
    so.hessian = nlp::HessianChoice::kGaussNewton;
    so.backend["gauss_newton_secant"] = false;
    nlp::SolveResult rd, rs;
    rd.x = rs.x = x;
    so.backend["linear_solver"] = std::string("dense");
    nlp::make_solver("gpsqp", so)->solve(ocp.problem(), rd, nlp::StartPoint::kPrimal);
    so.backend["linear_solver"] = std::string("structured");
    nlp::make_solver("gpsqp", so)->solve(ocp.problem(), rs, nlp::StartPoint::kPrimal);
    ASSERT_TRUE(nlp::usable(rd.status)) << rd.message;
    ASSERT_TRUE(nlp::usable(rs.status)) << rs.message;
    EXPECT_EQ(rs.counters.sparse_linear_algebra, 2);
    EXPECT_GT(active_bounds(ocp.problem().structure(), rd.x), 0) << "hp " << hp;
    EXPECT_LT((rs.x - rd.x).lpNorm<Eigen::Infinity>(), 1e-9 * (1.0 + x.lpNorm<Eigen::Infinity>()))
        << "hp " << hp;
    EXPECT_NEAR(rs.objective, rd.objective, 1e-9 * std::abs(rd.objective)) << "hp " << hp;
  }
}

}  // namespace
