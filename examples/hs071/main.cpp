// hs071 (Ipopt's classic example) written through ppfc's NLP layer, with hand-written
// derivatives, and solved by every solver ppfc offers. Exit status 0 when each reaches
// the published optimum f* = 17.0140172891563.
#include <cmath>
#include <cstdio>
#include <memory>

#include "ppfc/nlp/nlp.hpp"
#include "ppfc/nlp/solver.hpp"

using ppfc::nlp::ConstVectorRef;
using ppfc::nlp::SparsityPattern;
using ppfc::nlp::Vector;
using ppfc::nlp::VectorRef;

// f = x1 x4 (x1 + x2 + x3) + x3
class Objective final : public ppfc::nlp::CostTerm {
 public:
  Objective() : CostTerm("objective", {"x"}) {}
  double value(const ConstVectorRef& x) override {
    return x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2];
  }
  void gradient(const ConstVectorRef& x, VectorRef g) override {
    g << x[3] * (2 * x[0] + x[1] + x[2]), x[0] * x[3], x[0] * x[3] + 1, x[0] * (x[0] + x[1] + x[2]);
  }
  bool has_hessian() const override { return true; }
  SparsityPattern hessian_sparsity() const override { return SparsityPattern::dense_lower(4); }
  void hessian_values(const ConstVectorRef& x, double s, VectorRef h) override {
    // Column-major lower triangle: (0,0) (1,0) (2,0) (3,0) (1,1) (2,1) (3,1) (2,2) (3,2) (3,3)
    h << s * 2 * x[3], s * x[3], s * x[3], s * (2 * x[0] + x[1] + x[2]), 0, 0, s * x[0], 0,
        s * x[0], 0;
  }
};

// g1 = x1 x2 x3 x4 >= 25, g2 = |x|^2 = 40
class Constraints final : public ppfc::nlp::ConstraintSet {
 public:
  Constraints() : ConstraintSet("constraints", 2, {"x"}) {}
  void bounds(VectorRef lo, VectorRef up) const override {
    lo << 25, 40;
    up << ppfc::nlp::kInfinity, 40;
  }
  void evaluate(const ConstVectorRef& x, VectorRef g) override { g << x.prod(), x.squaredNorm(); }
  SparsityPattern jacobian_sparsity() const override { return SparsityPattern::dense(2, 4); }
  void jacobian_values(const ConstVectorRef& x, VectorRef v) override {
    for (int j = 0; j < 4; ++j) {
      v[2 * j] = x.prod() / x[j];
      v[2 * j + 1] = 2 * x[j];
    }
  }
  bool has_hessian() const override { return true; }
  SparsityPattern hessian_sparsity() const override { return SparsityPattern::dense_lower(4); }
  void hessian_values(const ConstVectorRef& x, const ConstVectorRef& l, VectorRef h) override {
    int k = 0;
    for (int c = 0; c < 4; ++c) {
      for (int r = c; r < 4; ++r) {
        double prod_others = 1.0;
        for (int i = 0; i < 4; ++i) {
          if (i != r && i != c) prod_others *= x[i];
        }
        h[k++] = (r == c ? 2 * l[1] : l[0] * prod_others);
      }
    }
  }
};

int main() {
  ppfc::nlp::CompositeProblem problem;
  problem.add_variables(ppfc::nlp::VariableSet("x", Vector::Constant(4, 1.0),
                                               Vector::Constant(4, 5.0),
                                               (Vector(4) << 1, 5, 5, 1).finished()));
  problem.add_cost(std::make_shared<Objective>());
  problem.add_constraints(std::make_shared<Constraints>());
  problem.finalize();

  const auto report = ppfc::nlp::check_derivatives(problem, problem.structure().x_initial);
  std::printf("derivative check: %s (worst relative error %.1e)\n",
              report.passed() ? "passed" : "FAILED", report.max_rel_error());

  int failures = report.passed() ? 0 : 1;
  for (const auto& name : ppfc::nlp::solver_names()) {
    auto result = ppfc::nlp::make_solver(name)->solve(problem);
    const bool ok = ppfc::nlp::succeeded(result.status) &&
                    std::abs(result.objective - 17.0140172891563) < 1e-6 * 17.0140172891563;
    std::printf("%-6s %-10s f = %.10f  iterations %3d  %s\n", name.c_str(),
                ppfc::nlp::to_string(result.status), result.objective, result.iterations,
                ok ? "ok" : "WRONG");
    failures += ok ? 0 : 1;
  }
  return failures == 0 ? 0 : 1;
}
