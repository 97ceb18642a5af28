// gpsqp allocates nothing once its workspaces exist: the global operator new is replaced
// by a counting one (this executable only), and re-solves of the same structure, warm
// and cold, must not call it. (CHOLMOD allocates through malloc, not counted here; the
// dense path is the one checked, and the sparse path's own code paths too.)
#include <gtest/gtest.h>

#include <execinfo.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "ppfc/problems/hs.hpp"
#include "ppfc/solvers/gpsqp.hpp"
#include "ppfc/solvers/solver.hpp"
#include "ppfc_qp.hpp"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
// Set GPSQP_ALLOC_TRACE=1 to print a backtrace of every counted allocation.
const bool g_trace = std::getenv("GPSQP_ALLOC_TRACE") != nullptr;
}  // namespace

void* operator new(std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) {
    g_allocations.fetch_add(1);
    if (g_trace) {
      void* frames[16];
      backtrace_symbols_fd(frames, backtrace(frames, 16), STDERR_FILENO);
    }
  }
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) {
  return operator new(size);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}

namespace {

using namespace ppfc;

long count_allocations(solvers::Solver& solver, nlp::Problem& problem, solvers::SolveResult& r,
                       solvers::StartPoint start) {
  g_allocations = 0;
  g_counting = true;
  solver.solve(problem, r, start);
  g_counting = false;
  return g_allocations.load();
}

TEST(GpsqpAllocations, CountingHookWorks) {
  g_allocations = 0;
  g_counting = true;
  auto* v = new std::vector<double>(100);
  g_counting = false;
  delete v;
  EXPECT_GE(g_allocations.load(), 1);
}

TEST(GpsqpAllocations, PpfcQpReSolvesAllocateNothing) {
  for (const char* ls : {"dense", "sparse"}) {
    auto qp = test::ppfc_qp();
    solvers::SolverOptions o;
    o.backend["linear_solver"] = std::string(ls);
    auto solver = solvers::make_solver("gpsqp", o);
    solvers::SolveResult r;
    solver->solve(qp, r, solvers::StartPoint::kProblemInitial);  // sizes everything
    ASSERT_EQ(r.status, solvers::SolveStatus::kConverged) << r.message;
    EXPECT_EQ(count_allocations(*solver, qp, r, solvers::StartPoint::kProblemInitial), 0) << ls;
    for (int k = 0; k < 5; ++k) {
      r.x.array() += 1e-2 * (k + 1);  // perturbed: projection and active-set changes
      EXPECT_EQ(count_allocations(*solver, qp, r, solvers::StartPoint::kPrimalDual), 0) << ls;
      ASSERT_EQ(r.status, solvers::SolveStatus::kConverged) << r.message;
    }
  }
}

TEST(GpsqpAllocations, NonlinearHsReSolvesAllocateNothing) {
  for (const char* name : {"HS71", "HS39", "HS6", "HS100"}) {
    for (auto hessian : {solvers::HessianChoice::kExact, solvers::HessianChoice::kQuasiNewton}) {
      auto problem = problems::hs::find_hs_problem(name).build();
      solvers::SolverOptions o;
      o.hessian = hessian;
      auto solver = solvers::make_solver("gpsqp", o);
      solvers::SolveResult r;
      solver->solve(*problem, r, solvers::StartPoint::kProblemInitial);
      ASSERT_TRUE(solvers::succeeded(r.status)) << name << ": " << r.message;
      EXPECT_EQ(count_allocations(*solver, *problem, r, solvers::StartPoint::kProblemInitial), 0)
          << name;
      EXPECT_EQ(count_allocations(*solver, *problem, r, solvers::StartPoint::kPrimalDual), 0)
          << name;
    }
  }
}

}  // namespace
