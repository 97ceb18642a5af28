// The PPFC OCP: derivatives of every term against finite differences, the Gauss-Newton
// Hessian, the constraints against a direct simulation, and Ipopt solves in both
// formulations reaching the same optimum.
#include <gtest/gtest.h>

#include <random>
#include <sstream>

#include "ppfc/control/ocp_driver.hpp"
#include "ppfc/nlp/derivative_checker.hpp"
#include "ppfc/nlp/solver.hpp"
#include "ppfc/problems/residuals.hpp"
#include "ppfc/testing/ocp_fixture.hpp"

namespace {

using namespace ppfc;
using Eigen::VectorXd;

struct RandomState {
  problems::OcpState state;
  VectorXd mu;
};

// A state near point `idx` of the path, moving roughly along it, and a random mu.
RandomState random_state(const problems::PpfcOcp& ocp, std::mt19937& rng) {
  std::uniform_int_distribution<std::size_t> pick(0, ocp.path().num_segments() - 1);
  std::normal_distribution<double> g(0.0, 1.0);
  const std::size_t k = pick(rng);
  const auto& seg = ocp.path().segment(k);
  const Eigen::Vector3d p =
      seg.p + 0.3 * seg.length * seg.e + 2e-4 * Eigen::Vector3d(g(rng), g(rng), g(rng));
  RandomState s;
  s.state.q = ppfc::testing::solve_ik(ocp.chain(), p, seg.n);
  for (int a = 0; a < 7; ++a) s.state.q[a] += 0.01 * g(rng);
  // Strictly inside the limits: an infeasible start is a different test.
  const auto& c = ocp.chain();
  s.state.q = s.state.q.array()
                  .max(c.position_lower().array() + 0.05)
                  .min(c.position_upper().array() - 0.05)
                  .matrix();
  kinematics::ChainData d(ocp.chain());
  kinematics::compute_jacobian(ocp.chain(), d, s.state.q);
  const Eigen::MatrixXd Jp = d.jacobian.topRows<3>();
  s.state.qd = Jp.transpose() * (Jp * Jp.transpose()).ldlt().solve(0.01 * seg.e);
  for (int a = 0; a < 7; ++a) s.state.qd[a] += 0.01 * g(rng);
  s.state.u0 = 0.2 * VectorXd::NullaryExpr(7, [&] { return g(rng); });
  s.state.k0 = k;
  s.mu = 0.3 * VectorXd::NullaryExpr(ocp.num_inputs(), [&] { return g(rng); });
  return s;
}

problems::OcpOptions options_for(problems::Formulation f) {
  problems::OcpOptions o;
  o.formulation = f;
  return o;
}

class OcpFormulation : public ::testing::TestWithParam<problems::Formulation> {};

TEST_P(OcpFormulation, EveryTermGradientMatchesFiniteDifferencesAtRandomStates) {
  problems::PpfcOcp ocp(ppfc::testing::printing_panda(), ppfc::testing::cylinder_raster(),
                        options_for(GetParam()));
  std::mt19937 rng(7);
  auto& problem = ocp.problem();
  const auto names = ocp.term_names();
  for (int trial = 0; trial < 20; ++trial) {
    const auto s = random_state(ocp, rng);
    const VectorXd x = ppfc::testing::frozen_variables(ocp, s.state, s.mu);
    // Each term alone, then all together.
    for (std::size_t t = 0; t <= names.size(); ++t) {
      for (std::size_t u = 0; u < names.size(); ++u) {
        problem.costs()[u]->set_active(t == names.size() || u == t);
      }
      nlp::DerivativeCheckOptions opt;
      // n_d has kinks at the segment ends (gamma clamped); in the sparse formulation a
      // state variable moves the tool directly, so keep the stencil well inside them.
      opt.step = GetParam() == problems::Formulation::kSparse ? 1e-6 : 1e-4;
      opt.check_hessian = false;
      opt.check_jacobian = t == names.size();
      const auto report = nlp::check_derivatives(problem, x, opt);
      EXPECT_TRUE(report.passed())
          << "trial " << trial << " term " << (t < names.size() ? names[t] : "all") << " worst "
          << report.max_rel_error() << "\n"
          << [&] {
               std::ostringstream os;
               report.print(os);
               return os.str();
             }();
    }
    for (auto& c : problem.costs()) c->set_active(true);
  }
}

TEST_P(OcpFormulation, GaussNewtonHessianIsTwiceJTransposeWJOfTheStackedResiduals) {
  problems::PpfcOcp ocp(ppfc::testing::printing_panda(), ppfc::testing::cylinder_raster(),
                        options_for(GetParam()));
  std::mt19937 rng(11);
  auto& problem = ocp.problem();
  for (int trial = 0; trial < 5; ++trial) {
    const auto s = random_state(ocp, rng);
    const VectorXd x = ppfc::testing::frozen_variables(ocp, s.state, s.mu);
    const auto nx = static_cast<int>(x.size());
    // Reference: 2 sum_t w_t J_t^T J_t with J_t by central differences of the residuals.
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(nx, nx);
    for (const auto& c : problem.costs()) {
      auto& ls = dynamic_cast<nlp::LeastSquaresTerm&>(*c);
      VectorXd xl(ls.local_size());
      Eigen::MatrixXd J(ls.residual_size(), nx);
      for (int j = 0; j < nx; ++j) {
        const double h = 1e-6 * std::max(1.0, std::abs(x[j]));
        VectorXd xp = x, xm = x;
        xp[j] += h;
        xm[j] -= h;
        problem.objective(xp);  // runs the prediction at xp
        problem.gather_local(ls, xp, xl);
        const VectorXd rp = ls.residual_at(xl);
        problem.objective(xm);
        problem.gather_local(ls, xm, xl);
        const VectorXd rm = ls.residual_at(xl);
        J.col(j) = (rp - rm) / (2 * h);
      }
      H += 2.0 * ls.weight() * J.transpose() * J;
    }
    const auto& pat = problem.structure().hessian_gauss_newton;
    VectorXd values(pat.nnz());
    problem.hessian_values(nlp::HessianMode::kGaussNewton, x, 1.0,
                           VectorXd::Zero(problem.num_constraints()), values);
    Eigen::MatrixXd Hgn;
    nlp::scatter_to_dense(pat, {values.data(), static_cast<std::size_t>(values.size())}, Hgn, true);
    const double scale = std::max(1.0, H.cwiseAbs().maxCoeff());
    EXPECT_LT((Hgn - H).cwiseAbs().maxCoeff() / scale, 1e-6) << "trial " << trial;
    // The dense assembly (what gpsqp's dense path reads) is the same matrix, at a new
    // point and again at the same point (cached residuals and Jacobians).
    Eigen::MatrixXd Hd(nx, nx);
    for (int round = 0; round < 2; ++round) {
      if (round == 0) problem.invalidate_point();
      ASSERT_TRUE(problem.hessian_dense(nlp::HessianMode::kGaussNewton, x, 1.0,
                                        VectorXd::Zero(problem.num_constraints()), Hd));
      EXPECT_LT((Hd - Hgn).cwiseAbs().maxCoeff() / scale, 1e-13) << "trial " << trial;
    }
  }
}

TEST_P(OcpFormulation, ConstraintsAreExactlyThePredictedJointLimits) {
  problems::PpfcOcp ocp(ppfc::testing::printing_panda(), ppfc::testing::cylinder_raster(),
                        options_for(GetParam()));
  std::mt19937 rng(3);
  const auto s = random_state(ocp, rng);
  ocp.set_state(s.state);
  VectorXd x;
  ocp.variables_from_mu(s.mu, x);
  auto& problem = ocp.problem();
  const auto& st = problem.structure();
  VectorXd g(problem.num_constraints());
  problem.constraints(x, g);
  // Direct simulation of eq. 1.
  const double dt = ocp.options().dt;
  VectorXd q = s.state.q, qd = s.state.qd;
  const auto& chain = ocp.chain();
  const int hp = ocp.horizon(), n = 7;
  for (int i = 1; i <= hp; ++i) {
    const VectorXd u = s.mu.segment((i - 1) * n, n);
    q = q + dt * qd + 0.5 * dt * dt * u;
    qd = qd + dt * u;
    for (int a = 0; a < n; ++a) {
      if (GetParam() == problems::Formulation::kCondensed) {
        const int rq = a * 2 * hp + (i - 1), rv = rq + hp;
        // g_lower <= g <= g_upper  <=>  q_min <= q_i <= q_max (same offsets).
        EXPECT_NEAR(g[rq] - st.g_lower[rq], q[a] - chain.position_lower()[a], 1e-12);
        EXPECT_NEAR(st.g_upper[rq] - g[rq], chain.position_upper()[a] - q[a], 1e-12);
        EXPECT_NEAR(g[rv] - st.g_lower[rv], qd[a] + chain.velocity_limits()[a], 1e-12);
        EXPECT_NEAR(st.g_upper[rv] - g[rv], chain.velocity_limits()[a] - qd[a], 1e-12);
      } else {
        const int s0 = n * hp + 2 * n * (i - 1);
        EXPECT_NEAR(x[s0 + a], q[a], 1e-12);
        EXPECT_NEAR(x[s0 + n + a], qd[a], 1e-12);
        EXPECT_EQ(st.x_lower[s0 + a], chain.position_lower()[a]);
        EXPECT_EQ(st.x_upper[s0 + n + a], chain.velocity_limits()[a]);
      }
    }
  }
  if (GetParam() == problems::Formulation::kSparse) {
    // The simulated states satisfy the model equalities exactly.
    for (int r = 0; r < problem.num_constraints(); ++r) {
      EXPECT_NEAR(g[r], st.g_lower[r], 1e-12);
      EXPECT_EQ(st.g_lower[r], st.g_upper[r]);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Both, OcpFormulation,
                         ::testing::Values(problems::Formulation::kCondensed,
                                           problems::Formulation::kSparse),
                         [](const ::testing::TestParamInfo<problems::Formulation>& p) {
                           return std::string(problems::to_string(p.param));
                         });

TEST(Ocp, GradientWithRespectToMuAgreesBetweenFormulations) {
  problems::PpfcOcp condensed(ppfc::testing::printing_panda(), ppfc::testing::cylinder_raster(),
                              options_for(problems::Formulation::kCondensed));
  problems::PpfcOcp sparse(ppfc::testing::printing_panda(), ppfc::testing::cylinder_raster(),
                           options_for(problems::Formulation::kSparse));
  std::mt19937 rng(5);
  for (int trial = 0; trial < 10; ++trial) {
    const auto s = random_state(condensed, rng);
    condensed.set_state(s.state);
    sparse.set_state(s.state);
    const auto ec = condensed.evaluate(s.mu);
    const auto es = sparse.evaluate(s.mu);
    EXPECT_NEAR(ec.total, es.total, 1e-9 * std::max(1.0, std::abs(ec.total)));
    const double scale = std::max(1.0, ec.gradient.cwiseAbs().maxCoeff());
    EXPECT_LT((ec.gradient - es.gradient).cwiseAbs().maxCoeff() / scale, 1e-9);
  }
}

TEST(Ocp, IpoptSolvesBothFormulationsToTheSameOptimumWithinTheLimits) {
  problems::PpfcOcp condensed(ppfc::testing::printing_panda(), ppfc::testing::cylinder_raster(),
                              options_for(problems::Formulation::kCondensed));
  problems::PpfcOcp sparse(ppfc::testing::printing_panda(), ppfc::testing::cylinder_raster(),
                           options_for(problems::Formulation::kSparse));
  nlp::SolverOptions so;
  so.tolerance = 1e-10;
  so.hessian = nlp::HessianChoice::kGaussNewton;
  auto ipopt_c = nlp::make_solver("ipopt", so);
  auto ipopt_s = nlp::make_solver("ipopt", so);
  control::OcpDriver dc(condensed), ds(sparse);
  std::mt19937 rng(17);
  int compared = 0;
  for (int trial = 0; trial < 10; ++trial) {
    const auto s = random_state(condensed, rng);
    condensed.set_state(s.state);
    sparse.set_state(s.state);
    const VectorXd guess = VectorXd::Zero(condensed.num_inputs());
    const auto a = dc.solve(*ipopt_c, guess);
    const auto b = ds.solve(*ipopt_s, guess);
    ASSERT_TRUE(nlp::succeeded(a.status)) << a.message;
    ASSERT_TRUE(nlp::succeeded(b.status)) << b.message;
    EXPECT_LE(a.constraint_violation, 1e-7);
    EXPECT_LE(b.constraint_violation, 1e-7);
    if (a.segments == b.segments) {  // the same frozen K: the same NLP
      ++compared;
      EXPECT_NEAR(a.objective, b.objective, 1e-6 * std::max(1.0, std::abs(a.objective)));
      // mu itself is determined only up to the flat directions of the cost: the axis
      // term (1 - cos)^2 is quartic in the angle and contributes almost no curvature
      // near alignment, so mu may differ by ~1e-3 along directions where J changes by
      // ~1e-9. Compare in the metric of the Gauss-Newton Hessian: the solutions must be
      // equally good to 1e-6 of the objective, and close in plain terms too.
      const VectorXd d = a.mu - b.mu;
      const auto& pat = condensed.problem().structure().hessian_gauss_newton;
      VectorXd hv(pat.nnz());
      condensed.problem().hessian_values(nlp::HessianMode::kGaussNewton, a.mu, 1.0,
                                         VectorXd::Zero(condensed.problem().num_constraints()), hv);
      Eigen::MatrixXd H;
      nlp::scatter_to_dense(pat, {hv.data(), static_cast<std::size_t>(hv.size())}, H, true);
      EXPECT_LE(0.5 * d.dot(H * d), 1e-6 * std::max(1.0, std::abs(a.objective)));
      EXPECT_LT(d.cwiseAbs().maxCoeff(), 1e-2);
    }
    // Segment indices never decrease along the horizon.
    EXPECT_TRUE(std::is_sorted(a.segments.begin(), a.segments.end()));
    EXPECT_GE(a.segments.front(), s.state.k0);
  }
  EXPECT_GE(compared, 8);
}

TEST(Ocp, BadStateIsRefusedWithAClearMessage) {
  problems::PpfcOcp ocp(ppfc::testing::printing_panda(), ppfc::testing::cylinder_raster(), {});
  problems::OcpState st = ocp.state();
  st.q.resize(6);
  EXPECT_THROW(ocp.set_state(st), std::invalid_argument);
  st = ocp.state();
  st.qd[2] = std::nan("");
  try {
    ocp.set_state(st);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("q'"), std::string::npos) << e.what();
  }
  st = ocp.state();
  st.k0 = ocp.path().num_segments();
  EXPECT_THROW(ocp.set_state(st), std::invalid_argument);
}

}  // namespace

namespace {
TEST(OcpFixture, IkReachesThePathStartInsideTheLimits) {
  const auto chain = ppfc::testing::printing_panda();
  const auto path = ppfc::testing::cylinder_raster();
  const auto q = ppfc::testing::solve_ik(chain, path.point(0), path.axis(0));
  ppfc::kinematics::ChainData d(chain);
  ppfc::kinematics::compute_pose(chain, d, q);
  EXPECT_LT((d.position - path.point(0)).norm(), 1e-9);
  EXPECT_LT((d.axis - path.axis(0)).norm(), 1e-9);
  EXPECT_TRUE((q.array() > chain.position_lower().array() + 0.05).all()) << q.transpose();
  EXPECT_TRUE((q.array() < chain.position_upper().array() - 0.05).all()) << q.transpose();
}
}  // namespace
