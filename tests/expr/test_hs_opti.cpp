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

// Runs that do not end at the published optimum, with the reason. The test requires them
// still to miss it, so that a change is noticed. The first six are the documented exceptions of the
// hand-written suites (tests/hs, tests/gpsqp) and happen the same way here.
struct KnownMiss {
  const char* problem;
  const char* solver;
  const char* reason;
};
constexpr KnownMiss kKnownMisses[] = {
    {"HS2", "ipopt", "Newton steps reach the other local minimizer, f = 4.94123"},
    {"HS2", "gpsqp", "as Ipopt: the local minimizer f = 4.94123"},
    {"HS44", "ipopt", "the local minimizer at the vertex (3, 0, 4, 0), f = -13"},
    {"HS108", "ipopt", "a local solution of the hexagon problem, f = -0.67498"},
    {"HS116", "gpsqp", "500-iteration cap, as the hand-written problem"},
};

const KnownMiss* known_miss(const std::string& problem, const std::string& solver) {
  for (const auto& k : kKnownMisses) {
    if (problem == k.problem && solver == k.solver) return &k;
  }
  return nullptr;
}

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
    // Unrelaxed bounds, as the hand-written suite (tests/hs/test_hs_ipopt.cpp): Ipopt widens
    // each bound by 1e-8 max(1, |bound|), 2e-5 at HS114's active x5 <= 2000.
    if (std::string(solver) == "ipopt") options.backend["bound_relax_factor"] = 0.0;
    const SolveResult r = opti.solve(solver, options);
    RecordProperty(std::string(solver) + "_iterations", r.iterations);
    const bool optimum =
        std::abs(r.objective - info.f_star) <= 1e-6 * std::max(1.0, std::abs(info.f_star));
    const bool feasible = r.constraint_violation_scaled <= 1e-6;
    if (const KnownMiss* k = known_miss(GetParam(), solver)) {
      EXPECT_FALSE(optimum && usable(r.status))
          << solver << " now succeeds (" << k->reason << "): update kKnownMisses";
      continue;
    }
    EXPECT_TRUE(usable(r.status)) << solver << ": " << to_string(r.status) << " " << r.message;
    EXPECT_TRUE(optimum) << solver << ": f = " << r.objective << ", f* = " << info.f_star
                         << " after " << r.iterations << " iterations";
    EXPECT_TRUE(feasible) << solver << ": scaled violation " << r.constraint_violation_scaled;
  }
}

INSTANTIATE_TEST_SUITE_P(All, HsOpti, ::testing::ValuesIn(model_names()),
                         [](const auto& p) { return p.param; });
