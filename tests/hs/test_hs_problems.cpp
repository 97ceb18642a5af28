// The Hock-Schittkowski problems as problems: the registry, the structure each one
// declares, the published solution, and the derivatives of every problem checked by
// central differences (exact Hessian) at the start point and at a perturbed point.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>

#include "ppfc/nlp/derivative_checker.hpp"
#include "ppfc/testing/hs.hpp"

namespace hs = ppfc::testing::hs;
namespace nlp = ppfc::nlp;

namespace {

std::vector<std::string> problem_names() {
  std::vector<std::string> names;
  for (const auto& p : hs::hs_problems()) names.push_back(p.name);
  return names;
}

std::string param_name(const testing::TestParamInfo<std::string>& info) {
  return info.param;
}

// A point near x0 inside the bounds: every coordinate moved by a few percent (and by an
// absolute amount where it is zero), then clipped into the box.
nlp::Vector perturbed(const nlp::ProblemStructure& s) {
  nlp::Vector x = s.x_initial;
  for (nlp::Index j = 0; j < x.size(); ++j) {
    const double d = 0.07 * std::sin(1.3 * j + 0.4) * std::max(1.0, std::abs(x[j]));
    x[j] += d;
    const double lo = s.x_lower[j], up = s.x_upper[j];
    if (std::isfinite(lo) && std::isfinite(up)) {
      const double margin = 0.01 * (up - lo);
      x[j] = std::clamp(x[j], lo + margin, up - margin);
    } else if (std::isfinite(lo)) {
      x[j] = std::max(x[j], lo + 0.01);
    } else if (std::isfinite(up)) {
      x[j] = std::min(x[j], up - 0.01);
    }
  }
  return x;
}

}  // namespace

TEST(HsRegistry, HasAtLeastTwentyDistinctProblemsInOrder) {
  const auto& all = hs::hs_problems();
  EXPECT_GE(all.size(), 20u);
  std::set<int> numbers;
  int last = 0;
  for (const auto& p : all) {
    EXPECT_TRUE(numbers.insert(p.number).second) << p.name;
    EXPECT_GT(p.number, last) << p.name;
    last = p.number;
    EXPECT_EQ(p.name, "HS" + std::to_string(p.number));
    EXPECT_FALSE(p.classification.empty()) << p.name;
    EXPECT_FALSE(p.formulation.empty()) << p.name;
    EXPECT_TRUE(std::isfinite(p.f_star)) << p.name;
    EXPECT_TRUE(static_cast<bool>(p.build)) << p.name;
  }
}

TEST(HsRegistry, FindsProblemsByAnySpelling) {
  EXPECT_EQ(hs::find_hs_problem("HS71").number, 71);
  EXPECT_EQ(hs::find_hs_problem("hs71").number, 71);
  EXPECT_EQ(hs::find_hs_problem("hs071").number, 71);
  EXPECT_EQ(hs::find_hs_problem("71").number, 71);
  EXPECT_EQ(hs::find_hs_problem("HS1").number, 1);
  try {
    hs::find_hs_problem("HS9999");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("HS9999"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("HS71"), std::string::npos) << e.what();
  }
  EXPECT_THROW(hs::find_hs_problem("rosenbrock"), std::invalid_argument);
  EXPECT_THROW(hs::find_hs_problem(""), std::invalid_argument);
}

// The collection covers the classes the solvers must handle.
TEST(HsRegistry, CoversEveryConstraintClass) {
  int unconstrained = 0, linear_only = 0, nonlinear_equality = 0, mixed = 0;
  for (const auto& info : hs::hs_problems()) {
    auto p = info.build();
    const auto& s = p->structure();
    if (s.num_constraints == 0) {
      ++unconstrained;
      continue;
    }
    if (s.all_constraints_linear()) {
      ++linear_only;
      continue;
    }
    bool equality_only = true;
    for (nlp::Index i = 0; i < s.num_constraints; ++i) {
      equality_only = equality_only && s.g_lower[i] == s.g_upper[i];
    }
    ++(equality_only ? nonlinear_equality : mixed);
  }
  EXPECT_GE(unconstrained, 5);
  EXPECT_GE(linear_only, 6);
  EXPECT_GE(nonlinear_equality, 5);
  EXPECT_GE(mixed, 3);
}

class HsProblemTest : public testing::TestWithParam<std::string> {};

TEST_P(HsProblemTest, StructureIsConsistentAndOffersAnExactHessian) {
  const auto& info = hs::find_hs_problem(GetParam());
  auto p = info.build();
  ASSERT_TRUE(p->finalized());
  const auto& s = p->structure();
  EXPECT_NO_THROW(nlp::validate_structure(s));
  EXPECT_TRUE(s.has_exact_hessian) << info.name;
  EXPECT_TRUE(s.jacobian.is_canonical());
  EXPECT_TRUE(s.hessian_exact.is_canonical());
  EXPECT_EQ(p->variables("x").size(), s.num_variables);
  // Linear flags agree with the constraints' Hessian: a linear row has no curvature,
  // which the derivative check below confirms for the declared Hessian.
  for (const auto& set : p->constraint_sets()) {
    if (set->is_linear()) {
      EXPECT_EQ(set->hessian_sparsity().nnz(), 0) << info.name << " " << set->name();
    }
  }
}

TEST_P(HsProblemTest, PublishedSolutionIsFeasibleAndHasThePublishedValue) {
  const auto& info = hs::find_hs_problem(GetParam());
  if (!info.x_star) GTEST_SKIP() << "no published solution";
  auto p = info.build();
  const auto& s = p->structure();
  const nlp::Vector& x = *info.x_star;
  ASSERT_EQ(x.size(), s.num_variables);
  nlp::Vector g(s.num_constraints);
  p->constraints(x, g);
  // Published solutions are given to 7-10 digits.
  EXPECT_LE(nlp::constraint_violation(s, x, g), 1e-5) << info.name;
  const double f = p->objective(x);
  EXPECT_NEAR(f, info.f_star, 1e-5 * std::max(1.0, std::abs(info.f_star))) << info.name;
}

TEST_P(HsProblemTest, DerivativesAtTheStartPoint) {
  const auto& info = hs::find_hs_problem(GetParam());
  auto p = info.build();
  nlp::DerivativeCheckOptions opt;
  opt.hessian_mode = nlp::HessianMode::kExact;
  const auto report = nlp::check_derivatives(*p, p->structure().x_initial, opt);
  std::ostringstream os;
  report.print(os);
  EXPECT_TRUE(report.passed()) << info.name << "\n" << os.str();
  EXPECT_LE(report.max_rel_error(), 1e-6) << os.str();
  // Gradient, every constraint set's Jacobian, and the exact Hessian were all checked.
  const std::size_t sets = p->constraint_sets().size();
  EXPECT_EQ(report.blocks.size(), 2 + sets) << os.str();
}

TEST_P(HsProblemTest, DerivativesAtAPerturbedPoint) {
  const auto& info = hs::find_hs_problem(GetParam());
  auto p = info.build();
  nlp::DerivativeCheckOptions opt;
  opt.hessian_mode = nlp::HessianMode::kExact;
  opt.sigma = 0.7;
  const nlp::Vector x = perturbed(p->structure());
  const auto report = nlp::check_derivatives(*p, x, opt);
  std::ostringstream os;
  report.print(os);
  EXPECT_TRUE(report.passed()) << info.name << " at " << x.transpose() << "\n" << os.str();
  EXPECT_LE(report.max_rel_error(), 1e-6) << os.str();
}

TEST_P(HsProblemTest, DerivativesAtThePublishedSolution) {
  const auto& info = hs::find_hs_problem(GetParam());
  if (!info.x_star) GTEST_SKIP() << "no published solution";
  auto p = info.build();
  nlp::DerivativeCheckOptions opt;
  opt.hessian_mode = nlp::HessianMode::kExact;
  const auto report = nlp::check_derivatives(*p, *info.x_star, opt);
  std::ostringstream os;
  report.print(os);
  EXPECT_TRUE(report.passed()) << info.name << "\n" << os.str();
}

INSTANTIATE_TEST_SUITE_P(All, HsProblemTest, testing::ValuesIn(problem_names()), param_name);
