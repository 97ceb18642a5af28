// Ipopt on every Hock-Schittkowski problem, with the exact Hessian and with its
// limited-memory BFGS approximation, from the standard starting point: it must converge
// to the published optimal value within 1e-6 (relative; absolute where |f*| < 1).
//
// Iteration counts are recorded as test properties ("iterations", in the XML output) and
// printed as one table at the end of the run (run the executable directly to see it).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <map>
#include <string>
#include <tuple>

#include "ppfc/nlp/solver.hpp"
#include "ppfc/problems/hs.hpp"

namespace hs = ppfc::problems::hs;
namespace nlp = ppfc::nlp;
using nlp::HessianChoice;

namespace {

// Runs that legitimately end at a point other than the published optimum, each with the
// reason and the value it is documented to reach instead: the test then checks that
// value (a changed behaviour is noticed either way), so nothing else is loosened.
struct KnownException {
  const char* problem;
  HessianChoice hessian;
  double reached;  // objective value the run ends at instead of f*
  const char* reason;
};
constexpr KnownException kKnownExceptions[] = {
    {"HS2", HessianChoice::kExact, 4.9412293508,
     "from x0 = (-2, 1) Newton's steps go to the other local minimizer of Rosenbrock's "
     "function on the bound x2 = 1.5, x = (-1.2210263, 1.5), f = 4.94123 (the value CUTEst's "
     "HS2 lists); the published x* = (1.2243707, 1.5), f* = 0.0504262 is the global one. "
     "Limited-memory BFGS, whose first steps are gradient steps, reaches the global one."},
    {"HS25", HessianChoice::kQuasiNewton, 32.835,
     "at the standard start x0 = (100, 12.5, 3) every exp(-(u_i - x2)^x3 / x1) is below "
     "1e-9, so f = sum (0.01 i)^2 = 32.835 to 9 digits and |grad f| = 1.6e-8: the start lies "
     "on a plateau that is stationary to the tolerance. Only curvature information leads "
     "off it (the exact-Hessian run does, in 36 iterations); L-BFGS starts from a scaled "
     "identity and stays (stops 'acceptable'; with acceptable_iter = 0 it hits max_iter at "
     "the same point; more history or other initialisations do not help)."},
    {"HS44", HessianChoice::kExact, -13.0,
     "HS44's objective is an indefinite bilinear form; its minima are vertices of the "
     "feasible polytope and several are local minimizers. From x0 = 0 the exact-Hessian run "
     "ends at the vertex x = (3, 0, 4, 0), f = -13, a strict local minimizer (KKT point, "
     "converged); the global one is x* = (0, 3, 0, 4), f* = -15, which the limited-memory "
     "run reaches."},
};

const KnownException* known_exception(const std::string& problem, HessianChoice hessian) {
  for (const auto& e : kKnownExceptions) {
    if (problem == e.problem && hessian == e.hessian) return &e;
  }
  return nullptr;
}

struct Row {
  int exact = -1, limited = -1;
  std::string exact_status, limited_status;
};
std::map<int, std::pair<std::string, Row>>& table() {
  static std::map<int, std::pair<std::string, Row>> t;
  return t;
}

class IterationTable : public testing::Environment {
 public:
  void TearDown() override {
    if (table().empty()) return;
    std::cout << "\nIpopt iterations on the Hock-Schittkowski problems (tol 1e-8)\n"
              << std::left << std::setw(8) << "problem" << std::right << std::setw(28) << "exact"
              << std::setw(28) << "limited-memory"
              << "\n";
    for (const auto& [number, entry] : table()) {
      const Row& r = entry.second;
      auto cell = [](int it, const std::string& status) {
        if (it < 0) return std::string("-");
        return std::to_string(it) + (status == "converged" ? "" : " (" + status + ")");
      };
      std::cout << std::left << std::setw(8) << entry.first << std::right << std::setw(28)
                << cell(r.exact, r.exact_status) << std::setw(28)
                << cell(r.limited, r.limited_status) << "\n";
    }
  }
};
const auto* const kTableEnvironment = testing::AddGlobalTestEnvironment(new IterationTable);

using Param = std::tuple<std::string, HessianChoice>;

std::string param_name(const testing::TestParamInfo<Param>& info) {
  return std::get<0>(info.param) +
         (std::get<1>(info.param) == HessianChoice::kExact ? "_exact" : "_limited_memory");
}

std::vector<std::string> problem_names() {
  std::vector<std::string> names;
  for (const auto& p : hs::hs_problems()) names.push_back(p.name);
  return names;
}

class HsIpopt : public testing::TestWithParam<Param> {};

}  // namespace

TEST_P(HsIpopt, ReachesThePublishedOptimum) {
  const auto& [name, hessian] = GetParam();
  const auto& info = hs::find_hs_problem(name);
  auto problem = info.build();

  nlp::SolverOptions options;
  options.tolerance = 1e-8;
  options.hessian = hessian;
  // Limited-memory BFGS converges superlinearly at best; give it room.
  options.max_iterations = hessian == HessianChoice::kExact ? 500 : 3000;
  auto solver = nlp::make_solver("ipopt", options);
  const nlp::SolveResult r = solver->solve(*problem);

  RecordProperty("iterations", r.iterations);
  RecordProperty("solve_status", nlp::to_string(r.status));
  RecordProperty("objective", std::to_string(r.objective));
  auto& row = table()[info.number];
  row.first = info.name;
  const std::string status = std::string(nlp::to_string(r.status)) +
                             (known_exception(name, hessian) != nullptr ? ", exception" : "");
  if (hessian == HessianChoice::kExact) {
    row.second.exact = r.iterations;
    row.second.exact_status = status;
  } else {
    row.second.limited = r.iterations;
    row.second.limited_status = status;
  }

  const double tol = 1e-6 * std::max(1.0, std::abs(info.f_star));
  if (const auto* e = known_exception(name, hessian)) {
    RecordProperty("known_exception", e->reason);
    EXPECT_TRUE(nlp::usable(r.status)) << name << ": " << r.message;
    EXPECT_NEAR(r.objective, e->reached, 1e-6 * std::max(1.0, std::abs(e->reached)))
        << name << " is a documented exception (" << e->reason
        << ") but no longer ends where documented: update kKnownExceptions";
    return;
  }
  EXPECT_TRUE(nlp::succeeded(r.status))
      << name << ": " << nlp::to_string(r.status) << " - " << r.message;
  EXPECT_NEAR(r.objective, info.f_star, tol) << name << " after " << r.iterations << " iterations";
  EXPECT_LE(r.constraint_violation, 1e-6) << name;
  ASSERT_EQ(r.x.size(), problem->num_variables());
}

INSTANTIATE_TEST_SUITE_P(All, HsIpopt,
                         testing::Combine(testing::ValuesIn(problem_names()),
                                          testing::Values(HessianChoice::kExact,
                                                          HessianChoice::kQuasiNewton)),
                         param_name);
