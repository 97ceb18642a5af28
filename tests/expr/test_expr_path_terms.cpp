// The PPFC path terms written in the modelling layer (ppfc/problems/expr_path_terms.hpp,
// the kinematics as an external node) against the hand-derived residuals of
// residuals.hpp: values and partials at moving states off the path on several segments,
// and the layer's derivatives against finite differences.
#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "ppfc/nlp/composite_problem.hpp"
#include "ppfc/nlp/derivative_checker.hpp"
#include "ppfc/nlp/expr_components.hpp"
#include "ppfc/problems/expr_axis_terms.hpp"
#include "ppfc/problems/expr_path_terms.hpp"
#include "ppfc/problems/residuals.hpp"
#include "ppfc/testing/ocp_fixture.hpp"

using namespace ppfc;

namespace {

struct Fixture {
  kinematics::Chain chain = ppfc::testing::printing_panda();
  problems::Path path = ppfc::testing::cylinder_raster();
  int n = chain.num_joints();
};

// A moving state near the start of segment k, off the path: IK there, then perturbed.
void moving_state(const Fixture& f, std::size_t k, std::mt19937& rng, Eigen::VectorXd& q,
                  Eigen::VectorXd& qd) {
  std::normal_distribution<double> N(0.0, 1.0);
  const problems::Segment& s = f.path.segment(k);
  q = ppfc::testing::solve_ik(f.chain, s.p + 0.3 * s.length * s.e, s.n);
  for (int j = 0; j < f.n; ++j) {
    q[j] += 0.02 * N(rng);
  }
  qd = Eigen::VectorXd(f.n);
  for (int j = 0; j < f.n; ++j) qd[j] = 0.3 * N(rng);
}

// The segments compared: first, a middle one, the last, and every corner-crossing one.
std::vector<std::size_t> test_segments(const problems::Path& path) {
  const std::size_t m = path.num_segments();
  return {0, 1, m / 3, m / 2, m - 1};
}

}  // namespace

TEST(ExprPathTerms, ValuesAndPartialsEqualTheHandDerivedTerms) {
  Fixture f;
  problems::ExprPathTerms layer(f.chain);
  const problems::LateralErrorResidual lateral;
  const problems::AxisAlignmentResidual axis;
  const problems::TangentialSpeedResidual speed;
  problems::StageContext ctx;
  ctx.path = &f.path;
  ctx.v_d = 0.012;
  problems::StageData d(f.chain);
  problems::StagePartials J;
  J.resize(1, f.n);
  Eigen::Vector3d r;
  Eigen::MatrixXd dq(3, f.n), dqd(3, f.n);
  std::mt19937 rng(7);
  int segments_with_rotation = 0;
  for (std::size_t k : test_segments(f.path)) {
    for (int trial = 0; trial < 3; ++trial) {
      moving_state(f, k, rng, d.q, d.qd);
      kinematics::compute_second_order(f.chain, d.kin, d.q, d.qd);
      d.k = k;
      d.geometry =
          f.path.local_geometry(k, d.kin.position, problems::AxisInterpolation::kExtrapolated);
      layer.set_segment(f.path.segment(k), ctx.v_d);
      layer.calc(d.q, d.qd, r);
      layer.calc_diff(d.q, d.qd, dq, dqd);
      const problems::StageResidual* hand[] = {&lateral, &axis, &speed};
      for (int i = 0; i < 3; ++i) {
        Eigen::VectorXd h(1);
        hand[i]->calc(ctx, d, h);
        J.resize(1, f.n);
        hand[i]->calc_diff(ctx, d, J);
        SCOPED_TRACE(hand[i]->name() + " on segment " + std::to_string(k));
        EXPECT_NEAR(r[i], h[0], 1e-12 * std::max(1.0, std::abs(h[0])));
        EXPECT_LE((dq.row(i) - J.dq.row(0)).norm(), 1e-12 * std::max(1.0, J.dq.norm()));
        EXPECT_LE((dqd.row(i) - J.dqd.row(0)).norm(), 1e-12 * std::max(1.0, J.dqd.norm()));
      }
      // The state is a hard case: off the path, moving, the axis term pulled by n_d(p).
      EXPECT_GT(std::abs(r[0]), 1e-5);
      EXPECT_GT(J.dqd.norm(), 0.0);
      if (d.geometry.dn_d_dp.norm() > 0.0) ++segments_with_rotation;
    }
  }
  EXPECT_GT(segments_with_rotation, 0);  // n_d(p) moves with p on some: its chain rule is tested
}

TEST(ExprPathTerms, DerivativesPassTheCheckerAsAGaussNewtonTerm) {
  Fixture f;
  problems::ExprPathTerms layer(f.chain);
  std::mt19937 rng(3);
  for (std::size_t k : test_segments(f.path)) {
    auto parameters =
        std::make_shared<std::vector<double>>(problems::ExprPathTerms::kNumParameters);
    problems::ExprPathTerms::segment_parameters(f.path.segment(k), 0.012, parameters->data());
    nlp::CompositeProblem problem;
    problem.add_variables(nlp::VariableSet("x", 2 * f.n));
    auto term = std::make_shared<nlp::ExpressionResidual>(
        "path_terms", std::vector<std::string>{"x"}, layer.residuals(),
        nlp::ExpressionContext{2 * f.n, parameters});
    EXPECT_FALSE(term->has_residual_hessian());  // the external node has no second derivatives
    problem.add_cost(term);
    problem.finalize();
    Eigen::VectorXd q, qd;
    moving_state(f, k, rng, q, qd);
    nlp::Vector x(2 * f.n);
    x << q, qd;
    nlp::DerivativeCheckOptions options;
    options.check_hessian = false;
    const nlp::DerivativeReport report = nlp::check_derivatives(problem, x, options);
    EXPECT_TRUE(report.passed()) << "segment " << k;
    EXPECT_LT(report.max_rel_error(), 1e-7);
  }
}

TEST(ExprPathTerms, ExternalNodeWithoutSecondDerivativesRefusesAHessian) {
  Fixture f;
  problems::ExprPathTerms layer(f.chain);
  EXPECT_FALSE(nlp::twice_differentiable(layer.residuals()));
  EXPECT_THROW(nlp::lagrangian_hessian(layer.residuals()), std::logic_error);
  // The (p, n) outputs do not depend on q': the lateral error's gradient has n entries.
  EXPECT_EQ(nlp::gradient(layer.residuals()[0]).index.size(), static_cast<std::size_t>(f.n));
  EXPECT_EQ(nlp::gradient(layer.residuals()[2]).index.size(), static_cast<std::size_t>(2 * f.n));
}

// The OCP's default axis term, axis_cross with the corner-blended n_d, through the layer:
// at states along every test segment from before its start to past its end (in both
// corner windows, on the blend's slopes and beyond them), values and partials equal the
// hand-derived AxisCrossResidual on LocalGeometry(kBlended).
TEST(ExprPathTerms, BlendedAxisCrossEqualsTheHandDerivedTerm) {
  Fixture f;
  problems::ExprBlendedAxisCross layer(f.chain);
  const problems::AxisCrossResidual hand;
  problems::StageContext ctx;
  ctx.path = &f.path;
  problems::StageData d(f.chain);
  problems::StagePartials J;
  J.resize(3, f.n);
  Eigen::Vector3d r;
  Eigen::MatrixXd dq(3, f.n);
  std::mt19937 rng(11);
  std::normal_distribution<double> N(0.0, 1.0);
  int blended = 0, total = 0;
  std::vector<std::size_t> segments = test_segments(f.path);
  segments.push_back(2);
  for (std::size_t k : segments) {
    const problems::Segment& s = f.path.segment(k);
    for (double fraction : {-0.15, -0.05, 0.04, 0.12, 0.2, 0.5, 0.8, 0.88, 0.96, 1.05, 1.15}) {
      d.q = ppfc::testing::solve_ik(f.chain, s.p + fraction * s.length * s.e, s.n);
      for (int j = 0; j < f.n; ++j) d.q[j] += 2e-4 * N(rng);
      d.qd = Eigen::VectorXd::Zero(f.n);
      kinematics::compute_second_order(f.chain, d.kin, d.q, d.qd);
      d.k = k;
      d.geometry = f.path.local_geometry(k, d.kin.position, problems::AxisInterpolation::kBlended);
      const auto own =
          f.path.local_geometry(k, d.kin.position, problems::AxisInterpolation::kExtrapolated);
      blended += (d.geometry.n_d - own.n_d).norm() > 1e-9 ? 1 : 0;
      ++total;
      layer.set_segment(f.path, k);
      layer.calc(d.q, r);
      layer.calc_diff(d.q, dq);
      Eigen::VectorXd h(3);
      hand.calc(ctx, d, h);
      hand.calc_diff(ctx, d, J);
      SCOPED_TRACE("segment " + std::to_string(k) + " at " + std::to_string(fraction));
      EXPECT_LE((r - h).norm(), 1e-12 * std::max(1.0, h.norm()));
      EXPECT_LE((dq - J.dq).norm(), 1e-11 * std::max(1.0, J.dq.norm()));
    }
  }
  // The hard case is exercised: n_d differs from the own segment's on part of the states.
  EXPECT_GE(blended, 8) << blended << " of " << total;
  EXPECT_LT(blended, total);
}

TEST(ExprPathTerms, BlendedAxisCrossPassesTheDerivativeChecker) {
  Fixture f;
  problems::ExprBlendedAxisCross layer(f.chain);
  std::mt19937 rng(13);
  std::normal_distribution<double> N(0.0, 1.0);
  for (std::size_t k : test_segments(f.path)) {
    const problems::Segment& s = f.path.segment(k);
    for (double fraction : {0.1, 0.5, 0.92}) {
      auto parameters =
          std::make_shared<std::vector<double>>(problems::ExprBlendedAxisCross::kNumParameters);
      problems::ExprBlendedAxisCross::stage_parameters(f.path, k, parameters->data());
      nlp::CompositeProblem problem;
      problem.add_variables(nlp::VariableSet("x", 2 * f.n));
      problem.add_cost(std::make_shared<nlp::ExpressionResidual>(
          "axis_cross", std::vector<std::string>{"x"}, layer.residuals(),
          nlp::ExpressionContext{2 * f.n, parameters}));
      problem.finalize();
      Eigen::VectorXd q = ppfc::testing::solve_ik(f.chain, s.p + fraction * s.length * s.e, s.n);
      for (int j = 0; j < f.n; ++j) q[j] += 2e-4 * N(rng);
      nlp::Vector x = nlp::Vector::Zero(2 * f.n);
      x.head(f.n) = q;
      nlp::DerivativeCheckOptions options;
      options.check_hessian = false;
      // The corner blend bends n_d over a window of a quarter of the shorter segment
      // (0.25 mm here): the default step, 1e-4 rad (50 um at the tool), spans a tenth of
      // it and its truncation error reached 1e-5 (relative); 1e-6 resolves it.
      options.step = 1e-6;
      const nlp::DerivativeReport report = nlp::check_derivatives(problem, x, options);
      std::ostringstream table;
      report.print(table);
      EXPECT_TRUE(report.passed()) << "segment " << k << " at " << fraction << "\n" << table.str();
    }
  }
}
