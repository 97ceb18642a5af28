#pragma once
// Classic test problems of the Hock-Schittkowski collection, written through ppfc's NLP
// layer: each one is a nlp::CompositeProblem with a single variable set "x" (with the
// problem's bounds and standard starting point), cost terms and constraint sets.
//
//   W. Hock, K. Schittkowski, "Test Examples for Nonlinear Programming Codes",
//   Lecture Notes in Economics and Mathematical Systems 187, Springer, 1981.
//
// The problems deliberately mix the ways a problem can be written, so that they test
// the NLP layer as much as the solvers: hand-written gradients, Jacobians and Hessians
// (HS71 exactly as in Ipopt's hs071 example, quadratic costs, linear constraint sets,
// least-squares terms with affine or hand-differentiated residuals) and automatic
// derivatives (nlp::AutoDiffCost, AutoDiffResidual, AutoDiffConstraint). Constraint sets
// that are affine say so (is_linear()), and every problem offers an exact Hessian.
//
// The collection writes inequalities as g(x) >= 0; here they appear as constraint rows
// with bounds [0, inf] (or with the constant moved into the bounds for linear ones).
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ppfc/nlp/composite_problem.hpp"

namespace ppfc::testing::hs {

struct HsProblem {
  std::string name;  // "HS71"
  int number = 0;    // 71
  // Hock-Schittkowski classification code (objective, constraints, regularity, solution
  // kind), e.g. "PPR-T1-6", followed by a few words.
  std::string classification;
  // How the problem is written (which derivative styles it exercises).
  std::string formulation;
  // Builds the problem, finalised, with x_initial the standard starting point.
  std::function<std::unique_ptr<nlp::CompositeProblem>()> build;
  double f_star = 0.0;                // published optimal value
  std::optional<nlp::Vector> x_star;  // published solution, where known
};

// Every problem, in the order of the collection's numbering.
const std::vector<HsProblem>& hs_problems();

// The problem called `name` ("HS71", "hs71", "hs071" and "71" all name HS71).
// Throws std::invalid_argument listing the known names if there is none.
const HsProblem& find_hs_problem(std::string_view name);

}  // namespace ppfc::testing::hs
