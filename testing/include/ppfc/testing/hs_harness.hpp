#pragma once
// The GoogleTest harness that runs a solver on every Hock-Schittkowski problem (tests/hs
// for Ipopt, tests/gpsqp for gpsqp): the parameter list, the solver settings, the check
// against the published optimum or a documented exception, and the result table printed
// at the end of the run. Header-only: for test executables, which link GoogleTest.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <map>
#include <span>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "ppfc/nlp/solver.hpp"
#include "ppfc/testing/hs.hpp"

namespace ppfc::testing::hs {

// A run that legitimately ends at a point other than the published optimum, with the
// reason and the value it is documented to reach instead: the check then holds it to
// that value (a changed behaviour is noticed either way), so nothing else is loosened.
struct KnownException {
  const char* problem;
  nlp::HessianChoice hessian;
  double reached;  // objective value the run ends at instead of f*
  const char* reason;
};

inline const KnownException* find_exception(std::span<const KnownException> exceptions,
                                            const std::string& problem,
                                            nlp::HessianChoice hessian) {
  for (const auto& e : exceptions) {
    if (problem == e.problem && hessian == e.hessian) return &e;
  }
  return nullptr;
}

// The test parameter: a problem name and the Hessian the solver uses.
using HsParam = std::tuple<std::string, nlp::HessianChoice>;

inline std::vector<std::string> problem_names() {
  std::vector<std::string> names;
  for (const auto& p : hs_problems()) names.push_back(p.name);
  return names;
}

// "HS71_exact", or "HS71_" + quasi_newton_suffix.
inline std::string param_name(const HsParam& param, const std::string& quasi_newton_suffix) {
  return std::get<0>(param) +
         (std::get<1>(param) == nlp::HessianChoice::kExact ? "_exact" : "_" + quasi_newton_suffix);
}

// Every problem with the exact Hessian and with the quasi-Newton one.
inline auto all_params() {
  return ::testing::Combine(
      ::testing::ValuesIn(problem_names()),
      ::testing::Values(nlp::HessianChoice::kExact, nlp::HessianChoice::kQuasiNewton));
}

// Tolerance 1e-8; a quasi-Newton Hessian converges superlinearly at best: more room.
inline nlp::SolverOptions solver_options(nlp::HessianChoice hessian) {
  nlp::SolverOptions options;
  options.tolerance = 1e-8;
  options.hessian = hessian;
  options.max_iterations = hessian == nlp::HessianChoice::kExact ? 500 : 3000;
  return options;
}

// Records the run as test properties (XML output) and checks it: at the documented
// exception's value if there is one (returns false: nothing else to check), otherwise
// converged at the published f* within 1e-6 (relative; absolute where |f*| < 1) and
// feasible to 1e-6 (returns true).
inline bool check_published_optimum(const HsProblem& info, const nlp::SolveResult& r,
                                    const KnownException* exception) {
  const std::string& name = info.name;
  ::testing::Test::RecordProperty("iterations", r.iterations);
  ::testing::Test::RecordProperty("solve_status", nlp::to_string(r.status));
  ::testing::Test::RecordProperty("objective", std::to_string(r.objective));
  if (exception != nullptr) {
    ::testing::Test::RecordProperty("known_exception", exception->reason);
    EXPECT_TRUE(nlp::usable(r.status)) << name << ": " << r.message;
    EXPECT_NEAR(r.objective, exception->reached, 1e-6 * std::max(1.0, std::abs(exception->reached)))
        << name << " is a documented exception (" << exception->reason
        << ") but no longer ends where documented: update kKnownExceptions";
    return false;
  }
  EXPECT_TRUE(nlp::succeeded(r.status))
      << name << ": " << nlp::to_string(r.status) << " - " << r.message;
  EXPECT_NEAR(r.objective, info.f_star, 1e-6 * std::max(1.0, std::abs(info.f_star)))
      << name << " after " << r.iterations << " iterations";
  EXPECT_LE(r.constraint_violation, 1e-6) << name;
  return true;
}

// One line per problem (in the collection's order), a cell for each Hessian, printed when
// the test program ends (run the executable directly to see it).
class ResultTable : public ::testing::Environment {
 public:
  ResultTable(std::string title, std::string quasi_newton_column, int column_width)
      : title_(std::move(title)),
        quasi_newton_column_(std::move(quasi_newton_column)),
        width_(column_width) {}

  void set(const HsProblem& info, nlp::HessianChoice hessian, std::string cell) {
    auto& row = rows_[info.number];
    row.name = info.name;
    (hessian == nlp::HessianChoice::kExact ? row.exact : row.quasi_newton) = std::move(cell);
  }

  void TearDown() override {
    if (rows_.empty()) return;
    std::cout << "\n"
              << title_ << "\n"
              << std::left << std::setw(8) << "problem" << std::right << std::setw(width_)
              << "exact" << std::setw(width_) << quasi_newton_column_ << "\n";
    for (const auto& [number, row] : rows_) {
      std::cout << std::left << std::setw(8) << row.name << std::right << std::setw(width_)
                << row.exact << std::setw(width_) << row.quasi_newton << "\n";
    }
  }

 private:
  struct Row {
    std::string name, exact = "-", quasi_newton = "-";
  };
  std::string title_, quasi_newton_column_;
  int width_;
  std::map<int, Row> rows_;
};

// The table of this test program (registered with GoogleTest, which owns it).
inline ResultTable& add_result_table(std::string title, std::string quasi_newton_column,
                                     int column_width) {
  auto* table = new ResultTable(std::move(title), std::move(quasi_newton_column), column_width);
  ::testing::AddGlobalTestEnvironment(table);
  return *table;
}

}  // namespace ppfc::testing::hs
