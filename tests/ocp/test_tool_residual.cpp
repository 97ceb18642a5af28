// Automatic-derivative tool-space residuals: the letter's path terms rewritten as
// ToolSpaceResidual functions must reproduce the hand-derived terms exactly (values and
// gradients), and pass the derivative checker; the registry creates terms by name.
#include <gtest/gtest.h>

#include <random>

#include "ppfc/nlp/derivative_checker.hpp"
#include "ppfc/problems/cost_registry.hpp"
#include "ppfc/problems/residuals.hpp"
#include "ppfc/problems/tool_residual.hpp"
#include "ppfc/testing/ocp_fixture.hpp"

namespace {

using namespace ppfc;
using namespace ppfc::problems;
using Eigen::VectorXd;

struct Lateral {
  static constexpr int kDimension = 1;
  template <class T>
  void operator()(const ToolQuantities<T>& x, const SegmentFrame& s,
                  Eigen::Matrix<T, 1, 1>& r) const {
    r[0] = (x.p - s.segment->p.cast<T>()).dot(s.w.cast<T>());
  }
};
struct Axis {
  static constexpr int kDimension = 1;
  template <class T>
  void operator()(const ToolQuantities<T>& x, const SegmentFrame& s,
                  Eigen::Matrix<T, 1, 1>& r) const {
    r[0] = T(1) - x.n.dot(s.desired_axis(x.p));
  }
};
struct Speed {
  static constexpr int kDimension = 1;
  template <class T>
  void operator()(const ToolQuantities<T>& x, const SegmentFrame& s,
                  Eigen::Matrix<T, 1, 1>& r) const {
    r[0] = x.v.dot(s.e.cast<T>()) - s.v_d;
  }
};

std::vector<WeightedResidual> ad_terms(const OcpWeights& w) {
  auto terms = paper_cost_terms(w);
  terms[0].residual =
      std::make_shared<ToolSpaceResidual<Lateral>>("lateral_error", Lateral{}, false);
  terms[1].residual = std::make_shared<ToolSpaceResidual<Axis>>("axis_alignment", Axis{}, false);
  terms[2].residual = std::make_shared<ToolSpaceResidual<Speed>>("tangential_speed");
  return terms;
}

struct AxisCross {
  static constexpr int kDimension = 3;
  template <class T>
  void operator()(const ToolQuantities<T>& x, const SegmentFrame& s,
                  Eigen::Matrix<T, 3, 1>& r) const {
    r = x.n.cross(s.desired_axis(x.p));
  }
};

class HandVersusAd : public ::testing::TestWithParam<bool> {};

// The letter's terms (false), and axis_cross in place of axis_alignment (true), against
// the same terms written in tool space and differentiated by AD. Eq. 7 extrapolated, as
// SegmentFrame::desired_axis is.
TEST_P(HandVersusAd, ReproducesTheHandDerivedTermsAndTheirGradients) {
  OcpOptions o;
  o.axis_interpolation = AxisInterpolation::kExtrapolated;
  auto hand_terms = paper_cost_terms(o.weights);
  auto tool_terms = ad_terms(o.weights);
  if (GetParam()) {
    hand_terms[1] = {std::make_shared<AxisCrossResidual>(), o.weights.axis_cross};
    tool_terms[1] = {
        std::make_shared<ToolSpaceResidual<AxisCross>>("axis_cross", AxisCross{}, false),
        o.weights.axis_cross};
  }
  PpfcOcp hand(ppfc::testing::printing_panda(), ppfc::testing::cylinder_raster(), o, hand_terms);
  PpfcOcp ad(ppfc::testing::printing_panda(), ppfc::testing::cylinder_raster(), o, tool_terms);
  const auto& path = hand.path();
  OcpState st;
  st.q = ppfc::testing::solve_ik(hand.chain(), path.point(5), path.axis(5));
  st.qd = VectorXd::Constant(7, 0.02);
  st.u0 = VectorXd::Constant(7, 0.1);
  st.k0 = 5;
  hand.set_state(st);
  ad.set_state(st);
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0.0, 0.3);
  for (int trial = 0; trial < 10; ++trial) {
    const VectorXd mu = VectorXd::NullaryExpr(hand.num_inputs(), [&] { return g(rng); });
    const auto a = hand.evaluate(mu);
    const auto b = ad.evaluate(mu);
    for (Eigen::Index t = 0; t < a.term_values.size(); ++t) {
      EXPECT_NEAR(a.term_values[t], b.term_values[t], 1e-12 * std::max(1.0, a.term_values[t]))
          << a.term_names[static_cast<std::size_t>(t)];
    }
    const double scale = std::max(1.0, a.gradient.cwiseAbs().maxCoeff());
    EXPECT_LT((a.gradient - b.gradient).cwiseAbs().maxCoeff() / scale, 1e-12);
    VectorXd x;
    ad.variables_from_mu(mu, x);
    nlp::DerivativeCheckOptions opt;
    opt.check_hessian = false;
    EXPECT_TRUE(nlp::check_derivatives(ad.problem(), x, opt).passed());
  }
}

INSTANTIATE_TEST_SUITE_P(LetterAndCross, HandVersusAd, ::testing::Bool());

TEST(CostTermRegistry, CreatesTheLettersTermsByNameAndRefusesUnknownOnes) {
  const CostTermRegistry reg = letter_term_registry();
  for (const char* name : {"lateral_error", "axis_alignment", "tangential_speed", "input",
                           "input_rate", "joint_velocity"}) {
    ASSERT_TRUE(reg.contains(name)) << name;
    EXPECT_EQ(reg.create(name)->name(), name);
  }
  try {
    (void)reg.create("laterl_error");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("lateral_error"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)reg.create("input", {{"gain", 1.0}}), std::invalid_argument);
}

}  // namespace
