// gpsqp on QPs with the PPFC's structure (ppfc/testing/ppfc_qp.hpp): the block structure
// of the joint limits, agreement with Ipopt, warm starts along a receding horizon.
#include <gtest/gtest.h>

#include <cmath>

#include "ppfc/nlp/solver.hpp"
#include "ppfc/solvers/gpsqp.hpp"
#include "ppfc/testing/ppfc_qp.hpp"

namespace {

using namespace ppfc;
using nlp::Index;
using nlp::SolveStatus;
using nlp::Vector;

// Ipopt relaxes every bound by bound_relax_factor (1e-8 relative) before it solves; with
// the PPFC's small row coefficients (dt^2 / 2 = 5e-5) and large multipliers that moves
// its objective by ~1e-6 relative. The reference is therefore Ipopt without relaxation.
std::unique_ptr<nlp::Solver> reference_ipopt() {
  nlp::SolverOptions o;
  o.backend["bound_relax_factor"] = 0.0;
  o.tolerance = 1e-10;
  return nlp::make_solver("ipopt", o);
}

int active_rows(const nlp::SolveResult& r) {
  int k = 0;
  for (Index i = 0; i < r.lambda.size(); ++i) k += r.lambda[i] != 0.0 ? 1 : 0;
  return k;
}

TEST(GpsqpPpfcQp, JointLimitsSeparateIntoSevenBlocksOfEightVariables) {
  auto qp = ppfc::testing::ppfc_qp();
  ASSERT_EQ(qp.num_variables(), 56);
  ASSERT_EQ(qp.num_constraints(), 112);
  const auto b = solvers::find_constraint_blocks(qp.structure().jacobian);
  ASSERT_EQ(b.count, 7);
  for (Index k = 0; k < 7; ++k) {
    EXPECT_EQ(b.rows_in_block[static_cast<std::size_t>(k)], 16);
    EXPECT_EQ(b.variables_in_block[static_cast<std::size_t>(k)], 8);
  }
  // Joint-major rows: block of row r is r / 16; variable j = step * 7 + joint.
  for (Index r = 0; r < 112; ++r) {
    EXPECT_EQ(b.row_block[static_cast<std::size_t>(r)],
              b.row_block[static_cast<std::size_t>(r / 16 * 16)]);
  }
  for (Index j = 0; j < 56; ++j) {
    EXPECT_EQ(b.variable_block[static_cast<std::size_t>(j)],
              b.variable_block[static_cast<std::size_t>(j % 7)]);
  }
  auto r = nlp::make_solver("gpsqp")->solve(qp);
  EXPECT_EQ(r.counters.constraint_blocks, 7.0);
}

TEST(GpsqpPpfcQp, MatchesIpoptWithActiveLimits) {
  auto qp = ppfc::testing::ppfc_qp();
  for (const char* cauchy : {"auto", "never"}) {
    for (const char* la : {"dense", "sparse"}) {
      nlp::SolverOptions o;
      o.backend["cauchy_step"] = std::string(cauchy);
      o.backend["linear_solver"] = std::string(la);
      auto r = nlp::make_solver("gpsqp", o)->solve(qp);
      ASSERT_EQ(r.status, SolveStatus::kConverged) << r.message;
      auto ri = reference_ipopt()->solve(qp);
      ASSERT_TRUE(nlp::succeeded(ri.status)) << ri.message;
      EXPECT_NEAR(r.objective, ri.objective, 1e-6 * std::max(1.0, std::abs(ri.objective)))
          << cauchy << " " << la;
      EXPECT_LT(r.constraint_violation, 1e-9);
      EXPECT_LT(r.kkt_residual, 1e-8);
      EXPECT_GE(active_rows(r) + (r.z_lower.array() > 0).count() + (r.z_upper.array() > 0).count(),
                3);
      EXPECT_EQ(r.iterations, 1);
    }
  }
}

// The letter's method (qp_method gradient_projection): its projections decouple into the
// seven joints' blocks; the same optimum, in one SQP iteration.
TEST(GpsqpPpfcQp, GradientProjectionMatchesIpoptWithActiveLimits) {
  auto qp = ppfc::testing::ppfc_qp();
  for (const char* la : {"dense", "sparse"}) {
    nlp::SolverOptions o;
    o.backend["qp_method"] = std::string("gradient_projection");
    o.backend["linear_solver"] = std::string(la);
    auto r = nlp::make_solver("gpsqp", o)->solve(qp);
    ASSERT_EQ(r.status, SolveStatus::kConverged) << r.message;
    auto ri = reference_ipopt()->solve(qp);
    ASSERT_TRUE(nlp::succeeded(ri.status)) << ri.message;
    EXPECT_NEAR(r.objective, ri.objective, 1e-6 * std::max(1.0, std::abs(ri.objective))) << la;
    EXPECT_LT(r.constraint_violation, 1e-9);
    EXPECT_LT(r.kkt_residual, 1e-8);
    EXPECT_GT(r.counters.cauchy_steps, 0);
    EXPECT_EQ(r.counters.constraint_blocks, 7);
    EXPECT_EQ(r.iterations, 1);
  }
}

TEST(GpsqpPpfcQp, WarmStartFromPerturbedSolution) {
  auto qp = ppfc::testing::ppfc_qp();
  solvers::GpsqpSolver solver;
  nlp::SolveResult r;
  solver.solve(qp, r, nlp::StartPoint::kProblemInitial);
  ASSERT_EQ(r.status, SolveStatus::kConverged) << r.message;
  const double f_opt = r.objective;
  const double cold_qp = r.counters.qp_iterations;
  std::mt19937 rng(1);
  std::normal_distribution<double> normal;
  for (int k = 0; k < 10; ++k) {
    for (Index j = 0; j < r.x.size(); ++j) r.x[j] += 1e-2 * normal(rng);
    solver.solve(qp, r, nlp::StartPoint::kPrimalDual);
    ASSERT_EQ(r.status, SolveStatus::kConverged) << r.message;
    EXPECT_NEAR(r.objective, f_opt, 1e-9 * std::max(1.0, std::abs(f_opt)));
    EXPECT_LE(r.counters.qp_iterations, cold_qp);
  }
}

// 60 periods of a receding horizon: the state follows the first input of each solution,
// the problem is rebuilt (same structure), gpsqp is warm-started from the shifted
// previous solution and must agree with Ipopt every time.
// (Without acceleration bounds, so that every period is feasible: with them a horizon of
// 0.08 s cannot always stop a joint before its limit, and the QP becomes infeasible.)
TEST(GpsqpPpfcQp, RecedingHorizonAgreesWithIpopt) {
  auto spec = ppfc::testing::default_ppfc_spec();
  spec.acceleration_bounds = false;
  solvers::GpsqpSolver solver;
  auto ipopt = reference_ipopt();
  nlp::SolveResult r;
  bool first = true;
  double max_gap = 0.0;
  for (int period = 0; period < 60; ++period) {
    auto qp = ppfc::testing::ppfc_qp(spec);
    if (!first) {
      // Shift: u_2..u_hp, repeat u_hp.
      Vector x = r.x;
      r.x.head(49) = x.tail(49);
      r.x.tail(7) = x.tail(7);
      Vector lam = r.lambda;
      r.lambda.setZero();  // the shifted multipliers only guide the working set
      for (int k = 0; k < 7; ++k) {
        for (int i = 0; i + 1 < 8; ++i) {
          r.lambda[k * 16 + i] = lam[k * 16 + i + 1];
          r.lambda[k * 16 + 8 + i] = lam[k * 16 + 8 + i + 1];
        }
      }
      Vector zl = r.z_lower, zu = r.z_upper;
      r.z_lower.head(49) = zl.tail(49);
      r.z_upper.head(49) = zu.tail(49);
    }
    solver.solve(qp, r, first ? nlp::StartPoint::kProblemInitial : nlp::StartPoint::kPrimalDual);
    ASSERT_EQ(r.status, SolveStatus::kConverged) << "period " << period << ": " << r.message;
    auto ri = ipopt->solve(qp);
    ASSERT_TRUE(nlp::succeeded(ri.status)) << ri.message;
    const double gap = std::abs(r.objective - ri.objective) / std::max(1.0, std::abs(ri.objective));
    max_gap = std::max(max_gap, gap);
    EXPECT_LT(gap, 1e-6) << "period " << period;
    EXPECT_LT(r.constraint_violation, 1e-9);
    // Apply u_1.
    const Vector u1 = r.x.head(7);
    spec.q0 += spec.dt * spec.qd0 + 0.5 * spec.dt * spec.dt * u1;
    spec.qd0 += spec.dt * u1;
    first = false;
  }
  RecordProperty("max_relative_gap", std::to_string(max_gap));
}

}  // namespace
