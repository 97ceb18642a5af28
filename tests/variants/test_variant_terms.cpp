// The variants' cost terms: values as documented, derivatives through the PPFC OCP
// checked by the derivative checker, the registry's parameters, the torch-angle
// measurement as the inverse of the desired torch axis, the contact-force controller.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <sstream>

#include "ppfc/control/force.hpp"
#include "ppfc/nlp/derivative_checker.hpp"
#include "ppfc/problems/cost_registry.hpp"
#include "ppfc/problems/residuals.hpp"
#include "ppfc/problems/variants.hpp"
#include "ppfc/testing/ocp_fixture.hpp"

namespace {

using namespace ppfc;
using namespace ppfc::problems;
using Eigen::Vector3d;
using Eigen::VectorXd;

constexpr double kDeg = std::numbers::pi / 180.0;

std::vector<WeightedResidual> variant_terms(const OcpWeights& w) {
  const CostTermRegistry reg = builtin_term_registry();
  auto terms = paper_cost_terms(w);
  terms.push_back(
      {reg.create("torch_angles", {{"work_angle_deg", 5.0}, {"travel_angle_deg", 15.0}}), 1e5});
  terms.push_back(
      {reg.create("weave_lateral", {{"amplitude_mm", 1.5}, {"wavelength_mm", 6.0}}), 2e7});
  // A narrow cone so that random inputs put the axis outside it.
  terms.push_back({reg.create("axis_cone", {{"half_angle_deg", 0.5}}), 2e7});
  return terms;
}

OcpState state_on(const PpfcOcp& ocp, std::size_t k) {
  OcpState st;
  st.q = ppfc::testing::solve_ik(ocp.chain(), ocp.path().point(k), ocp.path().axis(k));
  st.qd = VectorXd::Constant(7, 0.02);
  st.u0 = VectorXd::Constant(7, 0.1);
  st.k0 = k;
  return st;
}

void check_formulation(Formulation f) {
  OcpOptions o;
  o.formulation = f;
  PpfcOcp ocp(ppfc::testing::printing_panda(), ppfc::testing::cylinder_raster(), o,
              variant_terms(o.weights));
  ASSERT_EQ(ocp.term_names().size(), 9u);
  ocp.set_state(state_on(ocp, 5));
  std::mt19937 rng(11);
  std::normal_distribution<double> g(0.0, 0.3);
  const auto names = ocp.term_names();
  auto& problem = ocp.problem();
  for (int trial = 0; trial < 6; ++trial) {
    const VectorXd mu = VectorXd::NullaryExpr(ocp.num_inputs(), [&] { return g(rng); });
    std::vector<std::size_t> K;
    ocp.track(mu, K);
    ocp.freeze_segments(K);
    VectorXd x;
    ocp.variables_from_mu(mu, x);
    // Each variant term alone (the last three), then all nine together.
    for (std::size_t t = 6; t <= names.size(); ++t) {
      for (std::size_t u = 0; u < names.size(); ++u) {
        problem.costs()[u]->set_active(t == names.size() || u == t);
      }
      nlp::DerivativeCheckOptions opt;
      // As tests/ocp: in the sparse formulation a state moves the tool directly; a
      // smaller stencil stays clear of the segment ends.
      opt.step = f == Formulation::kSparse ? 1e-6 : 1e-4;
      opt.check_hessian = false;
      opt.check_jacobian = t == names.size();
      const auto report = nlp::check_derivatives(problem, x, opt);
      std::ostringstream os;
      report.print(os);
      EXPECT_TRUE(report.passed())
          << "trial " << trial << " term " << (t < names.size() ? names[t] : "all") << "\n"
          << os.str();
    }
    for (auto& c : problem.costs()) c->set_active(true);
    const auto e = ocp.evaluate(mu);
    for (Eigen::Index t = 0; t < e.term_values.size(); ++t) {
      EXPECT_TRUE(std::isfinite(e.term_values[t]));
    }
    // The cone term is active (the axis leaves the 0.5 degree cone) at these inputs.
    if (trial == 0) {
      EXPECT_GT(e.term_values[8], 0.0);
    }
  }
}

TEST(VariantTerms, PassTheDerivativeCheckerInTheCondensedOcp) {
  check_formulation(Formulation::kCondensed);
}

TEST(VariantTerms, PassTheDerivativeCheckerInTheSparseOcp) {
  check_formulation(Formulation::kSparse);
}

TEST(VariantTerms, RegisteredWithTheirParametersAndRefuseBadOnes) {
  CostTermRegistry reg = letter_term_registry();
  EXPECT_FALSE(reg.contains("torch_angles"));
  register_variant_terms(reg);
  register_variant_terms(reg);  // idempotent
  for (const char* name : {"torch_angles", "weave_lateral", "axis_cone"}) {
    ASSERT_TRUE(reg.contains(name)) << name;
    EXPECT_EQ(reg.create(name)->name(), name);
    EXPECT_FALSE(reg.description(name).empty());
  }
  EXPECT_EQ(reg.create("torch_angles")->dimension(7), 3);
  EXPECT_THROW((void)reg.create("torch_angles", {{"work_angle", 5.0}}), std::invalid_argument);
  EXPECT_THROW((void)reg.create("torch_angles", {{"travel_angle_deg", 95.0}}),
               std::invalid_argument);
  EXPECT_THROW((void)reg.create("weave_lateral", {{"wavelength_mm", 0.0}}), std::invalid_argument);
  EXPECT_THROW((void)reg.create("axis_cone", {{"half_angle_deg", -1.0}}), std::invalid_argument);
}

// Residual values on a straight segment along x with the axis -z.
TEST(VariantTerms, ValuesMatchTheirDefinitions) {
  const Path path = Path::from_points({Vector3d(0, 0, 0), Vector3d(0.01, 0, 0)},
                                      {Vector3d(0, 0, -1), Vector3d(0, 0, -1)});
  const Segment& seg = path.segment(0);
  SegmentFrame s;
  s.segment = &seg;
  s.e = seg.e;
  s.w = seg.w;
  s.n_mid = seg.n_mid;
  ToolQuantities<double> x{Vector3d(0.004, 0.0005, 0.0), Vector3d(0, 0, -1), Vector3d::Zero()};
  {  // weave: w . (p - p_d) - A sin(2 pi s / lambda)
    WeaveLateral f{0.001, 0.006};
    Eigen::Matrix<double, 1, 1> r;
    f(x, s, r);
    const double expected = seg.w.dot(x.p) - 0.001 * std::sin(2 * std::numbers::pi * 0.004 / 0.006);
    EXPECT_NEAR(r[0], expected, 1e-15);
  }
  {  // cone: zero inside, cos(half) - cos(tilt) outside
    AxisCone f{std::cos(5.0 * kDeg)};
    Eigen::Matrix<double, 1, 1> r;
    x.n = Vector3d(std::sin(3 * kDeg), 0, -std::cos(3 * kDeg));
    f(x, s, r);
    EXPECT_EQ(r[0], 0.0);
    x.n = Vector3d(std::sin(8 * kDeg), 0, -std::cos(8 * kDeg));
    f(x, s, r);
    EXPECT_NEAR(r[0], std::cos(5 * kDeg) - std::cos(8 * kDeg), 1e-15);
  }
  {  // torch: zero at the torch axis, whose measured angles are the parameters
    TorchAngles f{5.0 * kDeg, 15.0 * kDeg};
    x.n = torch_axis(Vector3d(0, 0, -1), seg.e, seg.w, f.work_angle, f.travel_angle);
    Eigen::Matrix<double, 3, 1> r;
    f(x, s, r);
    EXPECT_LT(r.norm(), 1e-14);
    const auto m = measure_torch_angles(x.n, seg.e, Vector3d(0, 0, -1));
    EXPECT_NEAR(m.work, 5.0 * kDeg, 1e-12);
    EXPECT_NEAR(m.travel, 15.0 * kDeg, 1e-12);
    // Positive travel: the axis tip turns against the travel direction.
    EXPECT_LT(x.n.dot(seg.e), 0.0);
  }
}

TEST(ContactForceController, AdmittanceLawSaturatedAndHoldsOnInvalidReadings) {
  control::ContactForceController c(1e-3, 10.0, 0.005);
  control::ExternalInput in;
  in.reading_valid = true;
  in.reading = 8.0;
  EXPECT_NEAR(c.normal_velocity(in), 2e-3, 1e-15);  // too little force: push along n
  in.reading = 12.0;
  EXPECT_NEAR(c.normal_velocity(in), -2e-3, 1e-15);
  in.reading = 0.0;
  EXPECT_NEAR(c.normal_velocity(in), 0.005, 1e-15);  // saturated
  in.reading_valid = false;
  EXPECT_EQ(c.normal_velocity(in), 0.0);
  EXPECT_THROW(control::ContactForceController(-1.0, 10.0), std::invalid_argument);
  EXPECT_THROW(control::ContactForceController(1.0, -1.0), std::invalid_argument);
}

}  // namespace
