// gpsqp allocates nothing once its workspaces exist: re-solves of the same structure, warm
// and cold, must not call the global operator new (counted in this executable; set
// PPFC_ALLOC_TRACE=1 for a backtrace of each). CHOLMOD allocates through malloc, not
// counted here: the dense path is the one checked, and the sparse path's own code too.
#include <gtest/gtest.h>

#include <vector>

#include "ppfc/nlp/solver.hpp"
#include "ppfc/solvers/gpsqp.hpp"
#include "ppfc/testing/allocation_counter.hpp"  // this executable's allocator: counted
#include "ppfc/testing/hs.hpp"
#include "ppfc/testing/ppfc_qp.hpp"

namespace {

using namespace ppfc;

long solve_allocations(nlp::Solver& solver, nlp::Problem& problem, nlp::SolveResult& r,
                       nlp::StartPoint start) {
  return ppfc::testing::count_allocations([&] { solver.solve(problem, r, start); }).operator_new;
}

TEST(GpsqpAllocations, CountingHookWorks) {
  std::vector<double>* v = nullptr;
  EXPECT_GE(
      ppfc::testing::count_allocations([&] { v = new std::vector<double>(100); }).operator_new, 1);
  delete v;
}

TEST(GpsqpAllocations, PpfcQpReSolvesAllocateNothing) {
  for (const char* ls : {"dense", "sparse"}) {
    auto qp = ppfc::testing::ppfc_qp();
    nlp::SolverOptions o;
    o.backend["linear_solver"] = std::string(ls);
    auto solver = nlp::make_solver("gpsqp", o);
    nlp::SolveResult r;
    solver->solve(qp, r, nlp::StartPoint::kProblemInitial);  // sizes everything
    ASSERT_EQ(r.status, nlp::SolveStatus::kConverged) << r.message;
    EXPECT_EQ(solve_allocations(*solver, qp, r, nlp::StartPoint::kProblemInitial), 0) << ls;
    for (int k = 0; k < 5; ++k) {
      r.x.array() += 1e-2 * (k + 1);  // perturbed: projection and active-set changes
      EXPECT_EQ(solve_allocations(*solver, qp, r, nlp::StartPoint::kPrimalDual), 0) << ls;
      ASSERT_EQ(r.status, nlp::SolveStatus::kConverged) << r.message;
    }
  }
}

TEST(GpsqpAllocations, NonlinearHsReSolvesAllocateNothing) {
  for (const char* name : {"HS71", "HS39", "HS6", "HS100"}) {
    for (auto hessian : {nlp::HessianChoice::kExact, nlp::HessianChoice::kQuasiNewton}) {
      auto problem = ppfc::testing::hs::find_hs_problem(name).build();
      nlp::SolverOptions o;
      o.hessian = hessian;
      auto solver = nlp::make_solver("gpsqp", o);
      nlp::SolveResult r;
      solver->solve(*problem, r, nlp::StartPoint::kProblemInitial);
      ASSERT_TRUE(nlp::succeeded(r.status)) << name << ": " << r.message;
      EXPECT_EQ(solve_allocations(*solver, *problem, r, nlp::StartPoint::kProblemInitial), 0)
          << name;
      EXPECT_EQ(solve_allocations(*solver, *problem, r, nlp::StartPoint::kPrimalDual), 0) << name;
    }
  }
}

}  // namespace
