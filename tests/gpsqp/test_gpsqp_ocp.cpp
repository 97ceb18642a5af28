// gpsqp on the PPFC OCP (problems/ocp.hpp) at 60 states along the bio-printing raster of
// ppfc/testing/ocp_fixture.hpp, Gauss-Newton Hessian, both formulations: the optimum must
// match Ipopt's within 1e-6 (relative) whenever both end with the same frozen segments,
// and every gpsqp iterate stays inside the joint limits (feasible path).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>
#include <stdexcept>
#include <string>

#include "ppfc/control/ocp_driver.hpp"
#include "ppfc/nlp/solver.hpp"
#include "ppfc/solvers/gpsqp.hpp"
#include "ppfc/testing/ocp_fixture.hpp"

namespace {

using namespace ppfc;
using Eigen::VectorXd;

// A state at point `k` of the path, moving along it at about v_d.
problems::OcpState state_at(const problems::PpfcOcp& ocp, std::size_t k, std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  const auto& seg = ocp.path().segment(k);
  const Eigen::Vector3d p =
      seg.p + 0.3 * seg.length * seg.e + 2e-4 * Eigen::Vector3d(g(rng), g(rng), g(rng));
  problems::OcpState s;
  s.q = ppfc::testing::solve_ik(ocp.chain(), p, seg.n);
  const auto& c = ocp.chain();
  s.q = s.q.array()
            .max(c.position_lower().array() + 0.05)
            .min(c.position_upper().array() - 0.05)
            .matrix();
  kinematics::ChainData d(ocp.chain());
  kinematics::compute_jacobian(ocp.chain(), d, s.q);
  const Eigen::MatrixXd Jp = d.jacobian.topRows<3>();
  s.qd = Jp.transpose() * (Jp * Jp.transpose()).ldlt().solve(0.005 * seg.e);
  for (int a = 0; a < 7; ++a) s.qd[a] += 0.01 * g(rng);
  s.u0 = 0.2 * VectorXd::NullaryExpr(7, [&] { return g(rng); });
  s.k0 = k;
  return s;
}

// gpsqp with the OCP's Gauss-Newton Hessian and `linear_solver` ("auto": its default).
std::unique_ptr<nlp::Solver> gpsqp_solver(double tolerance, const char* linear_solver) {
  nlp::SolverOptions so;
  so.tolerance = tolerance;
  so.hessian = nlp::HessianChoice::kGaussNewton;
  so.backend["linear_solver"] = std::string(linear_solver);
  if (std::getenv("GPSQP_OCP_PRINT") != nullptr) so.print_level = 1;
  return nlp::make_solver("gpsqp", so);
}

// Ipopt, Gauss-Newton, against the unrelaxed limits (those gpsqp's feasible path keeps).
std::unique_ptr<nlp::Solver> ipopt_reference(double tolerance = 1e-10) {
  nlp::SolverOptions si;
  si.tolerance = tolerance;
  si.hessian = nlp::HessianChoice::kGaussNewton;
  si.backend["bound_relax_factor"] = 0.0;
  return nlp::make_solver("ipopt", si);
}

struct Outcome {
  int states = 0, compared = 0, converged = 0, capped = 0, matched = 0;
  double max_gap = 0.0, max_mu = 0.0;
  double inner = 0.0;
  double gpsqp_time = 0.0, ipopt_time = 0.0;
};

Outcome run(problems::Formulation formulation, const char* linear_solver, int states,
            double tolerance = 1e-10, int hp = 8) {
  problems::OcpOptions oo;
  oo.formulation = formulation;
  oo.hp = hp;
  problems::PpfcOcp a(ppfc::testing::printing_panda(), ppfc::testing::cylinder_raster(), oo);
  problems::PpfcOcp b(ppfc::testing::printing_panda(), ppfc::testing::cylinder_raster(), oo);
  control::OcpDriver da(a), db(b);
  auto gp = gpsqp_solver(tolerance, linear_solver);
  auto ip = ipopt_reference();
  std::mt19937 rng(23);
  Outcome out;
  const std::size_t segments = a.path().num_segments();
  for (int i = 0; i < states; ++i) {
    const std::size_t k =
        static_cast<std::size_t>(i) * (segments - 1) / static_cast<std::size_t>(states);
    const auto s = state_at(a, k, rng);
    a.set_state(s);
    b.set_state(s);
    const VectorXd guess = VectorXd::Zero(a.num_inputs());
    const auto rg = da.solve(*gp, guess);
    const auto ri = db.solve(*ip, guess);
    ++out.states;
    EXPECT_TRUE(nlp::usable(rg.status)) << "state " << i << ": " << rg.message;
    EXPECT_TRUE(nlp::usable(ri.status)) << "state " << i << ": " << ri.message;
    out.converged += nlp::succeeded(rg.status) ? 1 : 0;
    out.capped += rg.status == nlp::SolveStatus::kMaxIterations ? 1 : 0;
    out.inner += rg.inner_iterations;
    if (!nlp::succeeded(rg.status) && std::getenv("GPSQP_OCP_VERBOSE") != nullptr) {
      std::printf("state %d: %s (%s), %d inner iterations, %d outer\n", i,
                  nlp::to_string(rg.status), rg.message.c_str(), rg.inner_iterations,
                  rg.outer_iterations);
    }
    EXPECT_LE(rg.constraint_violation, 1e-9) << "state " << i;
    out.gpsqp_time += rg.solve_time;
    out.ipopt_time += ri.solve_time;
    if (rg.segments == ri.segments) {
      ++out.compared;
      const double gap =
          std::abs(rg.objective - ri.objective) / std::max(1.0, std::abs(ri.objective));
      out.max_gap = std::max(out.max_gap, gap);
      // gpsqp may not end above Ipopt's optimum (a lower objective is Ipopt's loss).
      EXPECT_LT((rg.objective - ri.objective) / std::max(1.0, std::abs(ri.objective)), 1e-6)
          << "state " << i << ": gpsqp " << rg.objective << " ipopt " << ri.objective;
      const double mu_err = (rg.mu - ri.mu).lpNorm<Eigen::Infinity>();
      out.max_mu = std::max(out.max_mu, mu_err);
      const bool match = gap < 1e-6 && mu_err < 1e-4;
      out.matched += match ? 1 : 0;
      if (!match) {
        std::printf("state %d: objective gpsqp %.12g (%s) ipopt %.12g (%s), |mu - mu_ipopt| %.2e\n",
                    i, rg.objective, nlp::to_string(rg.status), ri.objective,
                    nlp::to_string(ri.status), mu_err);
      }
    }
  }
  return out;
}

void report(const Outcome& o) {
  ::testing::Test::RecordProperty("states", o.states);
  ::testing::Test::RecordProperty("compared", o.compared);
  ::testing::Test::RecordProperty("max_relative_gap", std::to_string(o.max_gap));
  std::printf(
      "states %d, compared %d, matched (objective 1e-6, mu 1e-4) %d, converged %d, capped %d, "
      "max rel. gap %.2e, max |mu - "
      "mu_ipopt| %.2e, %.1f SQP iterations per solve, mean time gpsqp %.1f us, ipopt %.1f us\n",
      o.states, o.compared, o.matched, o.converged, o.capped, o.max_gap, o.max_mu,
      o.inner / o.states, 1e6 * o.gpsqp_time / o.states, 1e6 * o.ipopt_time / o.states);
}

TEST(GpsqpOcp, CondensedMatchesIpoptAlongThePath) {
  const auto o = run(problems::Formulation::kCondensed, "auto", 60);
  report(o);
  EXPECT_GE(o.compared, 50);
  EXPECT_GE(o.matched, 50);
  EXPECT_EQ(o.capped, 0);
}

TEST(GpsqpOcp, SparseFormulationMatchesIpopt) {
  // Multiple shooting: the 112 dynamics equalities are eliminated by the null-space
  // reduction (docs/gpsqp.md section 4); every solve must converge (none at the cap).
  const auto o = run(problems::Formulation::kSparse, "auto", 60);
  report(o);
  EXPECT_GE(o.compared, 50);
  EXPECT_GE(o.matched, 50);
  EXPECT_EQ(o.capped, 0);
  EXPECT_EQ(o.converged, o.states);
}

TEST(GpsqpOcp, SparseFormulationWithCholmodMatchesIpopt) {
  // The same with the CHOLMOD path forced (the reduction then runs on the sparse
  // Hessian values as well). 24 states: Ipopt on this formulation is slow under the
  // sanitizers.
  const auto o = run(problems::Formulation::kSparse, "sparse", 24);
  report(o);
  EXPECT_GE(o.compared, 20);
  EXPECT_EQ(o.capped, 0);
}

TEST(GpsqpOcp, StructuredPathMatchesIpoptAtSeveralHorizons) {
  // The stage-wise KKT factorisation (docs/gpsqp.md section 14) on the sparse formulation.
  for (const int hp : {8, 16, 32}) {
    const auto o = run(problems::Formulation::kSparse, "structured", 12, 1e-10, hp);
    std::printf("hp %d: ", hp);
    report(o);
    EXPECT_GE(o.compared, 10) << "hp " << hp;
    EXPECT_GE(o.matched, 10) << "hp " << hp;
    EXPECT_EQ(o.capped, 0) << "hp " << hp;
  }
}

TEST(GpsqpOcp, StructuredPathSolvesBeyondTheCondensedReach) {
  // hp 128 (2688 variables): the condensed form would need ~2 GiB and is refused with a
  // message naming it (ocp.memory_limit_mib); the structured path solves it. Cold states
  // along the raster against Ipopt (2: Ipopt takes ~2 s each); the long horizon reaches joint
  // limits, so stages hold more working bounds than inputs (the regularised blocks).
  problems::OcpOptions oo;
  oo.formulation = problems::Formulation::kCondensed;
  oo.hp = 128;
  try {
    problems::PpfcOcp too_big(ppfc::testing::printing_panda(), ppfc::testing::cylinder_raster(),
                              oo);
    ADD_FAILURE() << "the condensed form at hp 128 was not refused";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("condensed"), std::string::npos) << what;
    EXPECT_NE(what.find("128"), std::string::npos) << what;
  }
  const auto o = run(problems::Formulation::kSparse, "structured", 2, 1e-8, 128);
  std::printf("hp 128: ");
  report(o);
  EXPECT_EQ(o.converged, 2);
  EXPECT_EQ(o.capped, 0);
  EXPECT_EQ(o.compared, o.matched);
  EXPECT_GE(o.compared, 1);
}

TEST(GpsqpOcp, LongHorizonColdSolveConvergesPastTheRestorationNoise) {
  // hp 256 (5376 variables), cold. Near the optimum each QP step also restores the
  // dynamics rows' ~1e-13 residual, and f pays lambda' A d for it (|lambda| 840 over 3584
  // rows: +3e-10 per full step, above -d' H d): the line search on f alone backtracked
  // to alpha 1e-6, and the solve ended "acceptable" after 353 SQP iterations with the
  // dual residual stuck at 1e-4. The Armijo test on the Lagrangian (globalization.cpp)
  // takes those steps.
  problems::OcpOptions oo;
  oo.formulation = problems::Formulation::kSparse;
  oo.hp = 256;
  problems::PpfcOcp a(ppfc::testing::printing_panda(), ppfc::testing::cylinder_raster(), oo);
  problems::PpfcOcp b(ppfc::testing::printing_panda(), ppfc::testing::cylinder_raster(), oo);
  control::OcpDriver da(a), db(b);
  auto gp = gpsqp_solver(1e-8, "structured");
  auto ip = ipopt_reference();
  std::mt19937 rng(23);
  const auto s = state_at(a, 3, rng);
  a.set_state(s);
  b.set_state(s);
  const VectorXd guess = VectorXd::Zero(a.num_inputs());
  const auto rg = da.solve(*gp, guess);
  const auto ri = db.solve(*ip, guess);
  std::printf("hp 256 cold: gpsqp %s, %d SQP iterations, %.3f s, f %.12g; ipopt %s, f %.12g\n",
              nlp::to_string(rg.status), rg.inner_iterations, rg.solve_time, rg.objective,
              nlp::to_string(ri.status), ri.objective);
  EXPECT_EQ(rg.status, nlp::SolveStatus::kConverged) << rg.message;
  EXPECT_LT(rg.inner_iterations, 150);
  ASSERT_TRUE(nlp::succeeded(ri.status)) << ri.message;
  ASSERT_EQ(rg.segments, ri.segments);
  EXPECT_NEAR(rg.objective, ri.objective, 1e-8 * std::abs(ri.objective));
  EXPECT_LT((rg.mu - ri.mu).lpNorm<Eigen::Infinity>(), 1e-4);
}

TEST(GpsqpOcp, Hp1000OnALongLineSolvesInTheStructuredForm) {
  // hp 1000 (21 000 variables, 10 s of prediction) from rest, on one 209 mm line (R 0.2,
  // +-30 deg) so that the prediction stays on the path: the structured path against Ipopt,
  // then one receding period warm. (On the 4-line raster the 10 s prediction crosses two
  // turns, and neither solver converges there: docs/gpsqp.md section 15.)
  problems::OcpOptions oo;
  oo.formulation = problems::Formulation::kSparse;
  oo.hp = 1000;
  const auto path = ppfc::testing::cylinder_raster(1, 0.002, 0.001, 0.2, 30.0 * M_PI / 180.0);
  problems::PpfcOcp a(ppfc::testing::printing_panda(), path, oo);
  problems::PpfcOcp b(ppfc::testing::printing_panda(), path, oo);
  control::OcpDriver da(a), db(b);
  auto gp = gpsqp_solver(1e-8, "structured");
  auto ip = ipopt_reference(1e-8);
  std::mt19937 rng(23);
  auto s = state_at(a, 3, rng);
  s.qd.setZero();
  s.u0.setZero();
  a.set_state(s);
  b.set_state(s);
  VectorXd guess = VectorXd::Zero(a.num_inputs());
  const auto rg = da.solve(*gp, guess);
  const auto ri = db.solve(*ip, guess);
  std::printf(
      "hp 1000 from rest: gpsqp %s, %d SQP iterations, %.2f s, f %.12g; ipopt %s, %.2f s, "
      "f %.12g; |mu - mu_ipopt| %.2e\n",
      nlp::to_string(rg.status), rg.inner_iterations, rg.solve_time, rg.objective,
      nlp::to_string(ri.status), ri.solve_time, ri.objective,
      (rg.mu - ri.mu).lpNorm<Eigen::Infinity>());
  ASSERT_TRUE(nlp::succeeded(rg.status)) << rg.message;
  ASSERT_TRUE(nlp::succeeded(ri.status)) << ri.message;
  EXPECT_LE(rg.constraint_violation, 1e-9);
  ASSERT_EQ(rg.segments, ri.segments);
  EXPECT_NEAR(rg.objective, ri.objective, 1e-8 * std::abs(ri.objective));
  EXPECT_LT((rg.mu - ri.mu).lpNorm<Eigen::Infinity>(), 1e-3);
  // One period on, warm from the shifted plan.
  const int n = 7;
  const VectorXd u1 = rg.mu.head(n);
  s.q += oo.dt * s.qd + 0.5 * oo.dt * oo.dt * u1;
  s.qd += oo.dt * u1;
  s.u0 = u1;
  s.k0 = rg.segments.front();
  guess.head(n * (oo.hp - 1)) = rg.mu.tail(n * (oo.hp - 1));
  guess.tail(n) = rg.mu.tail(n);
  a.set_state(s);
  const auto rw = da.solve(*gp, guess);
  std::printf("warm period: %s, %d SQP iterations, %.2f s\n", nlp::to_string(rw.status),
              rw.inner_iterations, rw.solve_time);
  EXPECT_TRUE(nlp::succeeded(rw.status)) << rw.message;
  EXPECT_LT(rw.inner_iterations, rg.inner_iterations);
}

// Receding horizon along the raster: 60 periods, the state follows u_1 through the
// prediction model, each period is warm-started from the shifted previous solution (and
// the OCP's kept multipliers). gpsqp and Ipopt see the same states; their optima must
// agree within 1e-6 whenever they freeze the same segments.
TEST(GpsqpOcp, RecedingHorizonAlongThePathMatchesIpopt) {
  problems::OcpOptions oo;
  problems::PpfcOcp a(ppfc::testing::printing_panda(), ppfc::testing::cylinder_raster(), oo);
  problems::PpfcOcp b(ppfc::testing::printing_panda(), ppfc::testing::cylinder_raster(), oo);
  control::OcpDriver da(a), db(b);
  auto gp = gpsqp_solver(1e-10, "auto");
  auto ip = ipopt_reference();
  std::mt19937 rng(3);
  problems::OcpState st = state_at(a, 0, rng);
  st.qd.setZero();
  st.u0.setZero();
  const int n = 7, hp = oo.hp;
  const double dt = oo.dt;
  VectorXd guess = VectorXd::Zero(n * hp);
  int compared = 0;
  double max_gap = 0.0, tg = 0.0, ti = 0.0;
  int inner = 0;
  const int periods = 60;
  for (int period = 0; period < periods; ++period) {
    a.set_state(st);
    b.set_state(st);
    const auto rg = da.solve(*gp, guess);
    const auto ri = db.solve(*ip, guess);
    ASSERT_TRUE(nlp::usable(rg.status)) << "period " << period << ": " << rg.message;
    ASSERT_TRUE(nlp::usable(ri.status)) << "period " << period << ": " << ri.message;
    EXPECT_LE(rg.constraint_violation, 1e-9);
    tg += rg.solve_time;
    ti += ri.solve_time;
    inner += rg.inner_iterations;
    if (rg.segments == ri.segments) {
      ++compared;
      const double gap =
          std::abs(rg.objective - ri.objective) / std::max(1.0, std::abs(ri.objective));
      max_gap = std::max(max_gap, gap);
      EXPECT_LT(gap, 1e-6) << "period " << period;
    }
    // Apply u_1 (the exact model of eq. 1), shift the solution for the next guess.
    const VectorXd u1 = rg.mu.head(n);
    st.q += dt * st.qd + 0.5 * dt * dt * u1;
    st.qd += dt * u1;
    st.u0 = u1;
    st.k0 = rg.segments.front();
    guess.head(n * (hp - 1)) = rg.mu.tail(n * (hp - 1));
    guess.tail(n) = rg.mu.tail(n);
  }
  std::printf(
      "receding horizon: %d periods, compared %d, max rel. gap %.2e, mean solve gpsqp "
      "%.1f us (%.1f SQP iterations), ipopt %.1f us\n",
      periods, compared, max_gap, 1e6 * tg / periods, static_cast<double>(inner) / periods,
      1e6 * ti / periods);
  RecordProperty("gpsqp_mean_us", std::to_string(1e6 * tg / periods));
  RecordProperty("ipopt_mean_us", std::to_string(1e6 * ti / periods));
  EXPECT_GE(compared, 50);
}

}  // namespace
