// Evaluation after finalize() allocates nothing: objective, gradient, constraints,
// Jacobian, both Hessians and the per-term costs, at new points and at repeated ones, for a
// problem made of least-squares terms (hand-written and AutoDiff), an AutoDiff cost, an
// AutoDiff constraint set and a linear constraint set.
//
// This executable replaces the global allocation functions with counting ones
// (ppfc/testing/allocation_counter.hpp). Eigen's dynamic matrices do not use operator new
// but malloc, so both are counted.
#include <gtest/gtest.h>

#include <functional>
#include <memory>

#include "nlp_test_components.hpp"
#include "ppfc/testing/allocation_counter.hpp"  // this executable's allocator: counted

using namespace ppfc::nlp;
using namespace ppfc::nlp::testing;

namespace {

struct ResidualFn {
  template <class T>
  void operator()(const Eigen::Matrix<T, 3, 1>& x, Eigen::Matrix<T, 2, 1>& r) const {
    using std::exp;
    r[0] = exp(0.1 * x[0]) - x[1];
    r[1] = x[1] * x[2] - 2.0;
  }
};
struct CostFn {
  template <class T>
  T operator()(const Eigen::Matrix<T, 2, 1>& x) const {
    using std::sin;
    return sin(x[0]) * x[1] + x[0] * x[0] * x[1];
  }
};
struct ConstraintFn {
  template <class T>
  void operator()(const Eigen::Matrix<T, 5, 1>& x, Eigen::Matrix<T, 2, 1>& g) const {
    g[0] = x[0] * x[4] + x[1] * x[1];
    g[1] = x[2] * x[3] - x[0];
  }
};
struct LinearFn {
  template <class T>
  void operator()(const Eigen::Matrix<T, 5, 1>& x, Eigen::Matrix<T, 3, 1>& g) const {
    g[0] = x[0] + 2.0 * x[1] - x[4];
    g[1] = x[2] - x[3];
    g[2] = x[0] + x[1] + x[2] + x[3] + x[4];
  }
};

long allocations_during(const std::function<void()>& fn) {
  const auto count = ppfc::testing::count_allocations(fn);
  return count.operator_new + count.malloc;
}

}  // namespace

TEST(NoAllocation, CounterSeesAllocations) {
  // The counter works: a std::vector and an Eigen vector are both seen.
  EXPECT_GT(allocations_during([] { std::make_unique<std::vector<int>>(10)->push_back(1); }), 0);
  if (ppfc::testing::kMallocCounted) {
    EXPECT_GT(allocations_during([] {
                Vector v(100);
                v.setZero();
                EXPECT_EQ(v.sum(), 0.0);
              }),
              0);
  }
}

TEST(NoAllocation, EvaluationAfterFinalizeAllocatesNothing) {
  CompositeProblem p;
  add_ab_variables(p);                             // a (2), b (3)
  p.add_cost(std::make_shared<SampleResidual>());  // hand-written LeastSquaresTerm
  p.add_cost(
      std::make_shared<AutoDiffResidual<2, 3, ResidualFn>>("adls", std::vector<std::string>{"b"}));
  p.add_cost(std::make_shared<AutoDiffCost<2, CostFn>>("adcost", std::vector<std::string>{"a"}));
  p.add_constraints(std::make_shared<AutoDiffConstraint<2, 5, ConstraintFn>>(
      "adcon", std::vector<std::string>{"b", "a"}, Eigen::Vector2d::Zero(),
      Eigen::Vector2d::Constant(kInfinity)));
  p.add_constraints(std::make_shared<AutoDiffConstraint<3, 5, LinearFn>>(
      "linear", std::vector<std::string>{"a", "b"}, Eigen::Vector3d::Constant(-1.0),
      Eigen::Vector3d::Constant(1.0), LinearFn{}, /*linear=*/true));
  p.add_constraints(std::make_shared<CrossConstraint>());
  p.finalize();

  const auto& s = p.structure();
  ASSERT_TRUE(s.has_exact_hessian);
  ASSERT_TRUE(s.has_gauss_newton_hessian);
  Vector x = s.x_initial, grad(s.num_variables), g(s.num_constraints), jac(s.jacobian.nnz()),
         hex(s.hessian_exact.nnz()), hgn(s.hessian_gauss_newton.nnz()), lambda(s.num_constraints),
         costs(static_cast<Index>(p.costs().size()));
  lambda.setConstant(0.5);
  Matrix hdense(s.num_variables, s.num_variables);
  double sink = 0.0;

  const long n = allocations_during([&] {
    for (int k = 0; k < 3; ++k) {
      x[k % 5] += 0.01;  // a new point each round, then the same point again
      for (int repeat = 0; repeat < 2; ++repeat) {
        sink += p.objective(x);
        p.gradient(x, grad);
        p.constraints(x, g);
        p.jacobian_values(x, jac);
        p.hessian_values(HessianMode::kExact, x, 1.0, lambda, hex);
        p.hessian_values(HessianMode::kGaussNewton, x, 0.5, lambda, hgn);
        p.hessian_dense(HessianMode::kGaussNewton, x, 0.5, lambda, hdense);
        p.hessian_dense(HessianMode::kExact, x, 1.0, lambda, hdense);
        p.cost_values(x, costs);
      }
    }
    p.refresh_bounds();
    p.cost("adcost").set_active(false);
    sink += p.objective(x);
    p.gradient(x, grad);
    p.hessian_values(HessianMode::kExact, x, 1.0, lambda, hex);
  });
  EXPECT_EQ(n, 0) << "allocations during evaluation";
  EXPECT_TRUE(std::isfinite(sink));
  EXPECT_TRUE(grad.allFinite() && jac.allFinite() && hex.allFinite() && hgn.allFinite());
}
