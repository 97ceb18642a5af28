// Ipopt on every Hock-Schittkowski problem, with the exact Hessian and with its
// limited-memory BFGS approximation, from the standard starting point: it must converge
// to the published optimal value within 1e-6 (relative; absolute where |f*| < 1).
//
// Iteration counts are recorded as test properties ("iterations", in the XML output) and
// printed as one table at the end of the run (run the executable directly to see it).
#include <gtest/gtest.h>

#include <string>

#include "ppfc/nlp/solver.hpp"
#include "ppfc/testing/hs_harness.hpp"

namespace hs = ppfc::testing::hs;
namespace nlp = ppfc::nlp;
using nlp::HessianChoice;

namespace {

// Runs that end at a documented point other than the published optimum.
constexpr hs::KnownException kKnownExceptions[] = {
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
    {"HS105", HessianChoice::kQuasiNewton, 1136.307235,
     "limited-memory BFGS reaches f* but hits the 3000-iteration cap without meeting the "
     "tolerance (the likelihood is flat along the mixture weights)."},
    {"HS108", HessianChoice::kExact, -0.6749814279,
     "from x0 = 1 Ipopt ends at a local maximiser of the hexagon area, f = -0.67498 (a KKT "
     "point, converged); the published x* (f* = -sqrt(3)/2) is the regular hexagon, which "
     "gpsqp's exact-Hessian run reaches."},
    {"HS108", HessianChoice::kQuasiNewton, -0.6749814279,
     "as with the exact Hessian: the local solution f = -0.67498."},
};

hs::ResultTable& g_table = hs::add_result_table(
    "Ipopt iterations on the Hock-Schittkowski problems (tol 1e-8)", "limited-memory", 28);

class HsIpopt : public testing::TestWithParam<hs::HsParam> {};

}  // namespace

TEST_P(HsIpopt, ReachesThePublishedOptimum) {
  const auto& [name, hessian] = GetParam();
  const auto& info = hs::find_hs_problem(name);
  auto problem = info.build();
  nlp::SolverOptions options = hs::solver_options(hessian);
  // Unrelaxed bounds: Ipopt widens each by 1e-8 max(1, |bound|), which exceeds the
  // harness's 1e-6 feasibility at HS114's x5 <= 2000 (active).
  options.backend["bound_relax_factor"] = 0.0;
  auto solver = nlp::make_solver("ipopt", options);
  const nlp::SolveResult r = solver->solve(*problem);

  const auto* exception = hs::find_exception(kKnownExceptions, name, hessian);
  const std::string status =
      std::string(nlp::to_string(r.status)) + (exception != nullptr ? ", exception" : "");
  g_table.set(info, hessian,
              std::to_string(r.iterations) + (status == "converged" ? "" : " (" + status + ")"));
  if (!hs::check_published_optimum(info, r, exception)) return;
  ASSERT_EQ(r.x.size(), problem->num_variables());
}

INSTANTIATE_TEST_SUITE_P(All, HsIpopt, hs::all_params(),
                         [](const testing::TestParamInfo<hs::HsParam>& p) {
                           return hs::param_name(p.param, "limited_memory");
                         });
