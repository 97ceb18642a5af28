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

#include "ppfc/nlp/solver.hpp"
#include "ppfc/problems/hs.hpp"
#include "ppfc/solvers/gpsqp.hpp"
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

long count_allocations(nlp::Solver& solver, nlp::Problem& problem, nlp::SolveResult& r,
                       nlp::StartPoint start) {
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
    nlp::SolverOptions o;
    o.backend["linear_solver"] = std::string(ls);
    auto solver = nlp::make_solver("gpsqp", o);
    nlp::SolveResult r;
    solver->solve(qp, r, nlp::StartPoint::kProblemInitial);  // sizes everything
    ASSERT_EQ(r.status, nlp::SolveStatus::kConverged) << r.message;
    EXPECT_EQ(count_allocations(*solver, qp, r, nlp::StartPoint::kProblemInitial), 0) << ls;
    for (int k = 0; k < 5; ++k) {
      r.x.array() += 1e-2 * (k + 1);  // perturbed: projection and active-set changes
      EXPECT_EQ(count_allocations(*solver, qp, r, nlp::StartPoint::kPrimalDual), 0) << ls;
      ASSERT_EQ(r.status, nlp::SolveStatus::kConverged) << r.message;
    }
  }
}

TEST(GpsqpAllocations, NonlinearHsReSolvesAllocateNothing) {
  for (const char* name : {"HS71", "HS39", "HS6", "HS100"}) {
    for (auto hessian : {nlp::HessianChoice::kExact, nlp::HessianChoice::kQuasiNewton}) {
      auto problem = problems::hs::find_hs_problem(name).build();
      nlp::SolverOptions o;
      o.hessian = hessian;
      auto solver = nlp::make_solver("gpsqp", o);
      nlp::SolveResult r;
      solver->solve(*problem, r, nlp::StartPoint::kProblemInitial);
      ASSERT_TRUE(nlp::succeeded(r.status)) << name << ": " << r.message;
      EXPECT_EQ(count_allocations(*solver, *problem, r, nlp::StartPoint::kProblemInitial), 0)
          << name;
      EXPECT_EQ(count_allocations(*solver, *problem, r, nlp::StartPoint::kPrimalDual), 0) << name;
    }
  }
}

}  // namespace
