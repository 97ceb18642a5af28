// The derivative checker finds a deliberately wrong gradient, Jacobian or Hessian entry
// and names the block and the (row, column) where it is.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <memory>
#include <sstream>

#include "nlp_test_components.hpp"

using namespace ppfc::nlp;
using namespace ppfc::nlp::testing;
using ::testing::HasSubstr;

namespace {

struct Fixture {
  CompositeProblem p;
  std::shared_ptr<CrossConstraint> c = std::make_shared<CrossConstraint>();
  std::shared_ptr<CrossCost> f = std::make_shared<CrossCost>();
  Fixture() {
    add_ab_variables(p);
    p.add_constraints(c);
    p.add_cost(f);
    p.add_cost(std::make_shared<SampleResidual>());
    p.finalize();
  }
  DerivativeReport check() { return check_derivatives(p, p.structure().x_initial); }
};

const BlockCheck& block(const DerivativeReport& r, const std::string& name) {
  for (const auto& b : r.blocks) {
    if (b.block == name) return b;
  }
  throw std::runtime_error("no block " + name);
}

std::string printed(const DerivativeReport& r) {
  std::ostringstream os;
  r.print(os);
  return os.str();
}

}  // namespace

TEST(DerivativeChecker, CorrectDerivativesPass) {
  Fixture fx;
  const auto r = fx.check();
  EXPECT_TRUE(r.passed()) << printed(r);
  ASSERT_EQ(r.blocks.size(), 3u);
  EXPECT_EQ(r.blocks[0].block, "gradient");
  EXPECT_EQ(r.blocks[1].block, "jacobian:c");
  EXPECT_EQ(r.blocks[2].block, "hessian:exact");
  EXPECT_EQ(block(r, "gradient").entries, 5);
  EXPECT_EQ(block(r, "jacobian:c").entries, 10);  // every entry of the 2 x 5 block
  EXPECT_EQ(block(r, "hessian:exact").entries, 15);
  EXPECT_LT(r.max_rel_error(), 1e-8);
}

TEST(DerivativeChecker, CatchesAWrongGradientEntry) {
  Fixture fx;
  fx.f->gradient_error = 1e-3;
  const auto r = fx.check();
  EXPECT_FALSE(r.passed());
  const BlockCheck& g = block(r, "gradient");
  EXPECT_FALSE(g.passed);
  EXPECT_EQ(g.where, "(f, b[1])");
  EXPECT_NEAR(g.analytic - g.finite_difference, 1e-3, 1e-8);
  EXPECT_NEAR(g.max_abs_error, 1e-3, 1e-8);
  EXPECT_TRUE(block(r, "jacobian:c").passed);
  EXPECT_TRUE(block(r, "hessian:exact").passed);
  EXPECT_THAT(printed(r), HasSubstr("FAILED"));
}

TEST(DerivativeChecker, CatchesAWrongJacobianEntry) {
  Fixture fx;
  fx.c->jacobian_error = 2e-4;
  const auto r = fx.check();
  EXPECT_FALSE(r.passed());
  const BlockCheck& j = block(r, "jacobian:c");
  EXPECT_FALSE(j.passed);
  EXPECT_EQ(j.where, "(c[0], a[0])");
  EXPECT_TRUE(block(r, "gradient").passed);
  EXPECT_TRUE(block(r, "hessian:exact").passed);
  EXPECT_THAT(printed(r), HasSubstr("jacobian:c"));
}

TEST(DerivativeChecker, CatchesAWrongHessianEntry) {
  Fixture fx;
  fx.c->hessian_error = 5e-4;  // the (b2, a0) entry (declared above the global diagonal)
  const auto r = fx.check();
  EXPECT_FALSE(r.passed());
  const BlockCheck& h = block(r, "hessian:exact");
  EXPECT_FALSE(h.passed);
  EXPECT_EQ(h.where, "(b[2], a[0])");
  EXPECT_TRUE(block(r, "gradient").passed);
  EXPECT_TRUE(block(r, "jacobian:c").passed);
}

TEST(DerivativeChecker, ChecksTheHessianWithTheGivenMultipliers) {
  Fixture fx;
  fx.c->hessian_error = 5e-4;
  DerivativeCheckOptions opt;
  opt.check_gradient = false;
  opt.check_jacobian = false;
  opt.lambda = Vector::Zero(2);  // the wrong entry is lambda_0 + error: still wrong
  const auto r = check_derivatives(fx.p, fx.p.structure().x_initial, opt);
  ASSERT_EQ(r.blocks.size(), 1u);
  EXPECT_FALSE(r.passed());
  // Gauss-Newton is only an approximation: it is not what the checker compares against.
  opt.hessian_mode = HessianMode::kNone;
  EXPECT_TRUE(check_derivatives(fx.p, fx.p.structure().x_initial, opt).blocks.empty());
}

TEST(DerivativeChecker, NaNDerivativeIsTheWorstError) {
  Fixture fx;
  fx.f->gradient_error = 0.0;
  // A NaN never passes (and the problem refuses it first).
  fx.c->jacobian_error = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(fx.check(), EvaluationError);
}

TEST(DerivativeChecker, RejectsAPointOfTheWrongSize) {
  Fixture fx;
  EXPECT_THROW(check_derivatives(fx.p, Vector::Zero(3)), ProblemError);
}
