// Every Hock-Schittkowski problem of the project's set, written in the modelling layer
// (ppfc/testing/hs_opti.hpp): the model agrees with the hand-written problem at the start
// and at the published solution, its derivatives pass the checker, and both solvers reach
// the published f* from the standard start with the exact Hessian.
#include <gtest/gtest.h>

#include <random>

#include "ppfc/nlp/derivative_checker.hpp"
#include "ppfc/nlp/solver.hpp"
#include "ppfc/testing/hs_opti.hpp"

namespace hs = ppfc::testing::hs;
using namespace ppfc::nlp;

namespace {

std::vector<std::string> model_names() {
  std::vector<std::string> names;
  for (const auto& m : hs::opti_models()) names.push_back(m.name);
  return names;
}

class HsOpti : public ::testing::TestWithParam<std::string> {};

// A point inside the bounds near the start (for the value and derivative checks).
Vector perturbed_start(const ProblemStructure& s, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  Vector x = s.x_initial;
  for (Index j = 0; j < x.size(); ++j) {
    x[j] += u(rng) * std::max(1.0, std::abs(x[j]));
    x[j] = std::clamp(x[j], s.x_lower[j], s.x_upper[j]);
  }
  return x;
}

}  // namespace

TEST(HsOptiSet, EveryProblemOfTheSetIsWrittenInTheLayer) {
  EXPECT_EQ(hs::opti_models().size(), hs::hs_problems().size());
  for (const auto& p : hs::hs_problems()) {
    bool found = false;
    for (const auto& m : hs::opti_models()) found = found || m.name == p.name;
    EXPECT_TRUE(found) << p.name;
  }
}

TEST_P(HsOpti, AgreesWithTheHandWrittenProblem) {
  const auto& info = hs::find_hs_problem(GetParam());
  auto hand = info.build();
  Opti opti;
  hs::build_opti_model(opti, GetParam());
  CompositeProblem& model = opti.problem();
  std::vector<Vector> points{perturbed_start(model.structure(), 3), model.structure().x_initial};
  if (info.x_star) points.push_back(*info.x_star);
  for (const Vector& x : points) {
    const double f = hand->objective(x);
    EXPECT_NEAR(model.objective(x), f, 1e-9 * std::max(1.0, std::abs(f))) << x.transpose();
    // The same feasibility (rows may be grouped or written differently).
    Vector gh(hand->num_constraints()), gm(model.num_constraints());
    hand->constraints(x, gh);
    model.constraints(x, gm);
    const double vh = constraint_violation(hand->structure(), x, gh);
    const double vm = constraint_violation(model.structure(), x, gm);
    EXPECT_EQ(vh > 1e-6, vm > 1e-6) << "violations " << vh << " and " << vm;
  }
  const DerivativeReport report = check_derivatives(model, perturbed_start(model.structure(), 5));
  EXPECT_TRUE(report.passed()) << "worst " << report.max_rel_error();
}

TEST_P(HsOpti, BothSolversReachTheOptimum) {
  const auto& info = hs::find_hs_problem(GetParam());
  Opti opti;
  hs::build_opti_model(opti, GetParam());
  for (const char* solver : {"ipopt", "gpsqp"}) {
    SolverOptions options;
    options.tolerance = 1e-8;
    options.max_iterations = 500;
    options.hessian = HessianChoice::kExact;
    const SolveResult r = opti.solve(solver, options);
    RecordProperty(std::string(solver) + "_iterations", r.iterations);
    EXPECT_TRUE(usable(r.status)) << solver << ": " << to_string(r.status) << " " << r.message;
    EXPECT_NEAR(r.objective, info.f_star, 1e-6 * std::max(1.0, std::abs(info.f_star)))
        << solver << " after " << r.iterations << " iterations (" << to_string(r.status) << ")";
    EXPECT_LE(r.constraint_violation_scaled, 1e-6) << solver;
  }
}

INSTANTIATE_TEST_SUITE_P(All, HsOpti, ::testing::ValuesIn(model_names()),
                         [](const auto& p) { return p.param; });
