// CompositeProblem: assembly of global structures from components with scrambled local
// orders, evaluation, cost terms switched off, bounds refreshed, and the error messages
// for ill-formed descriptions and bad evaluations.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>
#include <memory>
#include <string>

#include "nlp_test_components.hpp"

using namespace ppfc::nlp;
using namespace ppfc::nlp::testing;
using ::testing::HasSubstr;

namespace {

struct Fixture {
  CompositeProblem p;
  std::shared_ptr<CrossConstraint> c = std::make_shared<CrossConstraint>();
  std::shared_ptr<CrossCost> f = std::make_shared<CrossCost>();
  std::shared_ptr<ACost> fa = std::make_shared<ACost>();
  Fixture() {
    add_ab_variables(p);
    p.add_constraints(c);
    p.add_cost(f);
    p.add_cost(fa);
    p.finalize();
  }
};

Vector point() {
  Vector x(5);
  x << 0.3, -0.7, 1.1, 0.4, -0.9;  // a0 a1 b0 b1 b2
  return x;
}

std::vector<std::pair<Index, Index>> entries(const SparsityPattern& p) {
  std::vector<std::pair<Index, Index>> e;
  for (Index k = 0; k < p.nnz(); ++k) {
    e.emplace_back(p.row[static_cast<std::size_t>(k)], p.col[static_cast<std::size_t>(k)]);
  }
  return e;
}

// Expects `fn` to throw E with a message containing every one of `parts`.
template <class E, class Fn>
void expect_error(Fn&& fn, std::initializer_list<const char*> parts) {
  try {
    fn();
    ADD_FAILURE() << "no exception thrown";
  } catch (const E& e) {
    for (const char* part : parts) EXPECT_THAT(e.what(), HasSubstr(part));
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type: " << e.what();
  }
}

}  // namespace

TEST(CompositeProblem, OffsetsAndLocalToGlobalMaps) {
  Fixture fx;
  EXPECT_EQ(fx.p.variable_offset("a"), 0);
  EXPECT_EQ(fx.p.variable_offset("b"), 2);
  EXPECT_EQ(fx.c->local_size(), 5);
  EXPECT_EQ(fx.fa->local_size(), 2);
  // Local order (b0, b1, b2, a0, a1) -> global (2, 3, 4, 0, 1).
  const Index expected[] = {2, 3, 4, 0, 1};
  for (Index l = 0; l < 5; ++l) EXPECT_EQ(fx.p.global_index(*fx.c, l), expected[l]);
  Vector local(5);
  fx.p.gather_local(*fx.c, point(), local);
  Vector want(5);
  want << 1.1, 0.4, -0.9, 0.3, -0.7;
  EXPECT_EQ(local, want);
  EXPECT_EQ(fx.p.variable_name(3), "b[1]");
  EXPECT_EQ(fx.p.constraint_name(1), "c[1]");
  EXPECT_EQ(fx.p.constraint_block(0), "c");
  EXPECT_THROW(fx.p.global_index(*fx.c, 5), ProblemError);
}

TEST(CompositeProblem, JacobianPatternIsCanonicalWithColumnPointers) {
  Fixture fx;
  const SparsityPattern& j = fx.p.structure().jacobian;
  EXPECT_EQ(j.rows, 2);
  EXPECT_EQ(j.cols, 5);
  const std::vector<std::pair<Index, Index>> want = {{0, 0}, {1, 1}, {1, 2}, {0, 4}};
  EXPECT_EQ(entries(j), want);
  EXPECT_EQ(j.col_ptr, (std::vector<Index>{0, 1, 2, 3, 3, 4}));
  EXPECT_TRUE(j.is_canonical());

  const Vector x = point();
  Matrix dense = dense_jacobian(fx.p, x);
  Matrix expect = Matrix::Zero(2, 5);
  expect(0, kGa0) = x[kGb2];
  expect(0, kGb2) = x[kGa0];
  expect(1, kGa1) = 1.0;
  expect(1, kGb0) = 2.0 * x[kGb0];
  EXPECT_TRUE(dense.isApprox(expect, 1e-15)) << dense;
}

TEST(CompositeProblem, HessianPatternIsCanonicalLowerTriangleAndSumsOverlaps) {
  Fixture fx;
  const auto& s = fx.p.structure();
  ASSERT_TRUE(s.has_exact_hessian);
  const SparsityPattern& h = s.hessian_exact;
  // CrossConstraint's local (a0, b2) lies above the global diagonal and is mirrored;
  // (a0, a0) is declared by two cost terms and stored once.
  const std::vector<std::pair<Index, Index>> want = {{0, 0}, {1, 0}, {3, 0},
                                                     {4, 0}, {2, 2}, {4, 4}};
  EXPECT_EQ(entries(h), want);
  EXPECT_EQ(h.col_ptr, (std::vector<Index>{0, 4, 4, 5, 5, 6}));
  for (Index k = 0; k < h.nnz(); ++k) {
    EXPECT_GE(h.row[static_cast<std::size_t>(k)], h.col[static_cast<std::size_t>(k)]);
  }

  const Vector x = point();
  Vector lambda(2);
  lambda << 0.6, -1.3;
  const double sigma = 0.5;
  Matrix dense = dense_hessian(fx.p, HessianMode::kExact, x, sigma, lambda);
  Matrix expect = Matrix::Zero(5, 5);
  expect(0, 0) = sigma * (2.0 + 2.0);
  expect(1, 0) = expect(0, 1) = sigma;
  expect(3, 0) = expect(0, 3) = sigma;
  expect(4, 0) = expect(0, 4) = lambda[0];
  expect(2, 2) = 2.0 * lambda[1];
  expect(4, 4) = sigma * 2.0 * x[kGb2];
  EXPECT_TRUE(dense.isApprox(expect, 1e-15)) << dense;
}

TEST(CompositeProblem, ObjectiveGradientAndConstraintsAreAssembled) {
  Fixture fx;
  const Vector x = point();
  const double a0 = x[0], a1 = x[1], b0 = x[2], b1 = x[3], b2 = x[4];
  EXPECT_NEAR(fx.p.objective(x), a0 * b1 + a0 * a0 + b2 * b2 * b2 / 3 + a0 * a1 + a0 * a0, 1e-15);
  Vector grad(5), want(5);
  fx.p.gradient(x, grad);
  want << b1 + 2 * a0 + a1 + 2 * a0, a0, 0.0, a0, b2 * b2;
  EXPECT_TRUE(grad.isApprox(want, 1e-15)) << grad.transpose();
  Vector g(2);
  fx.p.constraints(x, g);
  EXPECT_NEAR(g[0], b2 * a0, 1e-15);
  EXPECT_NEAR(g[1], b0 * b0 + a1, 1e-15);
  Vector per_term(2);
  fx.p.cost_values(x, per_term);
  EXPECT_NEAR(per_term.sum(), fx.p.objective(x), 1e-15);
  // The whole problem passes the derivative check.
  EXPECT_TRUE(check_derivatives(fx.p, x).passed());
}

TEST(CompositeProblem, SwitchedOffCostTermsContributeNothingButKeepTheStructure) {
  Fixture fx;
  const Vector x = point();
  const auto nnz = fx.p.structure().hessian_exact.nnz();
  fx.p.cost("f").set_active(false);
  EXPECT_NEAR(fx.p.objective(x), x[0] * x[1] + x[0] * x[0], 1e-15);
  Vector grad(5), want(5);
  fx.p.gradient(x, grad);
  want << x[1] + 2 * x[0], x[0], 0, 0, 0;
  EXPECT_TRUE(grad.isApprox(want, 1e-15));
  const Vector lambda = Vector::Zero(2);
  Matrix h = dense_hessian(fx.p, HessianMode::kExact, x, 1.0, lambda);
  Matrix expect = Matrix::Zero(5, 5);
  expect(0, 0) = 2.0;
  expect(1, 0) = expect(0, 1) = 1.0;
  EXPECT_TRUE(h.isApprox(expect, 1e-15)) << h;
  EXPECT_EQ(fx.p.structure().hessian_exact.nnz(), nnz);
  Vector per_term(2);
  fx.p.cost_values(x, per_term);
  EXPECT_EQ(per_term[0], 0.0);
  EXPECT_TRUE(check_derivatives(fx.p, x).passed());
  fx.p.cost("f").set_active(true);
  EXPECT_NEAR(fx.p.objective(x) - (x[0] * x[1] + x[0] * x[0]),
              x[0] * x[3] + x[0] * x[0] + x[4] * x[4] * x[4] / 3.0, 1e-15);
  EXPECT_THROW(fx.p.cost("nope"), ProblemError);
}

TEST(CompositeProblem, RefreshBoundsRereadsConstraintBounds) {
  Fixture fx;
  EXPECT_EQ(fx.p.structure().g_lower[0], -1.0);
  EXPECT_EQ(fx.p.structure().g_upper[1], 1.0);
  fx.c->lo0 = -3.0;
  fx.c->up0 = 4.0;
  fx.c->eq1 = 2.5;
  EXPECT_EQ(fx.p.structure().g_lower[0], -1.0);  // not before refresh_bounds()
  fx.p.refresh_bounds();
  EXPECT_EQ(fx.p.structure().g_lower[0], -3.0);
  EXPECT_EQ(fx.p.structure().g_upper[0], 4.0);
  EXPECT_EQ(fx.p.structure().g_lower[1], 2.5);
  EXPECT_EQ(fx.p.structure().g_upper[1], 2.5);
  // Inverted bounds are refused with the set and the row named.
  fx.c->lo0 = 5.0;
  expect_error<ProblemError>([&] { fx.p.refresh_bounds(); }, {"'c'", "row 0", "invalid"});
}

TEST(CompositeProblem, VariableBoundsAndInitialPointCanChangeAfterFinalize) {
  Fixture fx;
  fx.p.set_variable_bounds("b", Vector::Constant(3, -1.0), Vector::Constant(3, 2.0));
  EXPECT_EQ(fx.p.structure().x_lower[2], -1.0);
  EXPECT_EQ(fx.p.structure().x_upper[4], 2.0);
  EXPECT_EQ(fx.p.structure().x_lower[0], -5.0);
  fx.p.set_initial_point(Vector::Constant(5, 0.25));
  EXPECT_EQ(fx.p.structure().x_initial, Vector::Constant(5, 0.25));
  expect_error<ProblemError>(
      [&] { fx.p.set_variable_bounds("z", Vector::Zero(1), Vector::Zero(1)); }, {"'z'"});
  expect_error<ProblemError>(
      [&] { fx.p.set_variable_bounds("a", Vector::Zero(3), Vector::Zero(3)); }, {"'a'", "size"});
  expect_error<ProblemError>(
      [&] { fx.p.set_variable_bounds("a", Vector::Constant(2, 1.0), Vector::Zero(2)); },
      {"'a'", "bound 0", "invalid"});
  expect_error<ProblemError>([&] { fx.p.set_initial_point(Vector::Zero(4)); },
                             {"size 4", "expected 5"});
}

TEST(CompositeProblem, StructureIsFrozenAfterFinalize) {
  Fixture fx;
  expect_error<ProblemError>([&] { fx.p.add_variables(VariableSet("z", 1)); }, {"frozen"});
  expect_error<ProblemError>([&] { fx.p.add_cost(std::make_shared<ACost>()); }, {"frozen"});
  expect_error<ProblemError>([&] { fx.p.finalize(); }, {"frozen"});
  EXPECT_NO_THROW(fx.p.verify_structure());
  CompositeProblem q;
  expect_error<ProblemError>([&] { (void)q.structure(); }, {"finalize() first"});
  expect_error<ProblemError>([&] { q.refresh_bounds(); }, {"finalize() first"});
}

// --- ill-formed descriptions -------------------------------------------------------------

TEST(CompositeProblemErrors, UnknownVariableSet) {
  CompositeProblem p;
  p.add_variables(VariableSet("a", 2));
  p.add_cost(std::make_shared<CrossCost>("f"));  // depends on "b", which is missing
  expect_error<ProblemError>([&] { p.finalize(); }, {"cost term 'f'", "unknown variable set 'b'"});
}

TEST(CompositeProblemErrors, DuplicateNames) {
  {
    CompositeProblem p;
    p.add_variables(VariableSet("a", 2));
    expect_error<ProblemError>([&] { p.add_variables(VariableSet("a", 3)); },
                               {"variable set 'a'", "twice"});
  }
  {
    CompositeProblem p;
    add_ab_variables(p);
    p.add_cost(std::make_shared<CrossCost>("same"));
    p.add_constraints(std::make_shared<CrossConstraint>("same"));
    expect_error<ProblemError>([&] { p.finalize(); }, {"'same'", "same name"});
  }
  {
    struct Twice final : CostTerm {
      Twice() : CostTerm("twice", {"a", "a"}) {}
      double value(const ConstVectorRef&) override { return 0; }
      void gradient(const ConstVectorRef&, VectorRef g) override { g.setZero(); }
    };
    CompositeProblem p;
    add_ab_variables(p);
    p.add_cost(std::make_shared<Twice>());
    expect_error<ProblemError>([&] { p.finalize(); }, {"'twice'", "'a' twice"});
  }
}

namespace {
// A constraint set whose patterns are set from the outside.
class PatternedConstraint final : public ConstraintSet {
 public:
  PatternedConstraint(Index rows, SparsityPattern jac, SparsityPattern hess)
      : ConstraintSet("bad", rows, {"a"}), jac_(std::move(jac)), hess_(std::move(hess)) {}
  void bounds(VectorRef lower, VectorRef upper) const override {
    lower.setZero();
    upper.setZero();
  }
  void evaluate(const ConstVectorRef&, VectorRef g) override { g.setZero(); }
  SparsityPattern jacobian_sparsity() const override { return jac_; }
  void jacobian_values(const ConstVectorRef&, VectorRef v) override { v.setZero(); }
  bool has_hessian() const override { return true; }
  SparsityPattern hessian_sparsity() const override { return hess_; }
  void hessian_values(const ConstVectorRef&, const ConstVectorRef&, VectorRef v) override {
    v.setZero();
  }

 private:
  SparsityPattern jac_, hess_;
};

SparsityPattern pattern(Index rows, Index cols, std::vector<std::pair<Index, Index>> e) {
  SparsityPattern p;
  p.rows = rows;
  p.cols = cols;
  for (auto [r, c] : e) p.add(r, c);
  return p;
}

void finalize_with(std::shared_ptr<ConstraintSet> set) {
  CompositeProblem p;
  p.add_variables(VariableSet("a", 2));
  p.add_constraints(std::move(set));
  p.finalize();
}
}  // namespace

TEST(CompositeProblemErrors, PatternOutOfRange) {
  expect_error<ProblemError>(
      [] {
        finalize_with(std::make_shared<PatternedConstraint>(1, pattern(1, 2, {{0, 0}, {0, 2}}),
                                                            pattern(2, 2, {})));
      },
      {"constraint set 'bad' Jacobian", "entry 1", "(0, 2)", "outside the 1 x 2"});
  expect_error<ProblemError>(
      [] {
        finalize_with(
            std::make_shared<PatternedConstraint>(1, pattern(1, 2, {{1, 0}}), pattern(2, 2, {})));
      },
      {"'bad'", "(1, 0)", "outside"});
  expect_error<ProblemError>(
      [] {
        finalize_with(std::make_shared<PatternedConstraint>(1, pattern(1, 2, {{0, 0}}),
                                                            pattern(2, 2, {{2, 1}})));
      },
      {"'bad' Hessian", "(2, 1)", "outside"});
}

TEST(CompositeProblemErrors, PatternAboveTheDiagonal) {
  expect_error<ProblemError>(
      [] {
        finalize_with(std::make_shared<PatternedConstraint>(1, pattern(1, 2, {{0, 0}}),
                                                            pattern(2, 2, {{0, 0}, {0, 1}})));
      },
      {"'bad' Hessian", "entry 1", "(0, 1)", "above the diagonal"});
}

namespace {
struct Sum2 {
  template <class T>
  T operator()(const Eigen::Matrix<T, 2, 1>& x) const {
    return x[0] + x[1];
  }
};
}  // namespace

TEST(CompositeProblemErrors, WrongSizes) {
  // Jacobian pattern of the wrong shape.
  expect_error<ProblemError>(
      [] {
        finalize_with(
            std::make_shared<PatternedConstraint>(2, pattern(1, 2, {{0, 0}}), pattern(2, 2, {})));
      },
      {"'bad'", "1 x 2", "expected 2 x 2"});
  // A Jacobian entry declared twice would be summed silently.
  expect_error<ProblemError>(
      [] {
        finalize_with(std::make_shared<PatternedConstraint>(1, pattern(1, 2, {{0, 1}, {0, 1}}),
                                                            pattern(2, 2, {})));
      },
      {"'bad'", "(0, 1)", "declared twice"});
  // Variable sets with inconsistent sizes.
  expect_error<ProblemError>(
      [] { VariableSet("v", Vector::Zero(2), Vector::Zero(3), Vector::Zero(2)); },
      {"'v'", "differ in size"});
  expect_error<ProblemError>([] { VariableSet("v", -1); }, {"'v'", "negative"});
  // An AutoDiff term written for another size.
  expect_error<ProblemError>(
      [] {
        CompositeProblem p;
        add_ab_variables(p);
        p.add_cost(std::make_shared<AutoDiffCost<2, Sum2>>("sum", std::vector<std::string>{"b"}));
        p.finalize();
      },
      {"'sum'", "written for 2", "depends on 3"});
  // Evaluation with a vector of the wrong size.
  Fixture fx;
  expect_error<EvaluationError>([&] { fx.p.objective(Vector::Zero(4)); }, {"size 4", "expected 5"});
}

TEST(CompositeProblemErrors, InvertedBounds) {
  {
    CompositeProblem p;
    Vector lo(2), up(2);
    lo << 0.0, 3.0;
    up << 1.0, 2.0;
    p.add_variables(VariableSet("a", lo, up, Vector::Zero(2)));
    expect_error<ProblemError>([&] { p.finalize(); }, {"variable set 'a'", "bound 1", "[3, 2]"});
  }
  {
    CompositeProblem p;
    add_ab_variables(p);
    auto c = std::make_shared<CrossConstraint>();
    c->lo0 = 3.0;
    c->up0 = 2.0;
    p.add_constraints(c);
    expect_error<ProblemError>([&] { p.finalize(); }, {"constraint set 'c'", "row 0", "[3, 2]"});
  }
  {
    CompositeProblem p;
    p.add_variables(VariableSet("a", Vector::Constant(1, kInfinity), Vector::Constant(1, kInfinity),
                                Vector::Zero(1)));
    expect_error<ProblemError>([&] { p.finalize(); }, {"'a'", "bound 0"});
  }
}

// --- bad evaluations -----------------------------------------------------------------------

TEST(CompositeProblemErrors, NanFromACallbackNamesTheComponent) {
  Fixture fx;
  const Vector x = point();
  fx.f->return_nan = true;
  expect_error<EvaluationError>([&] { fx.p.objective(x); }, {"cost term 'f'", "nan"});
  Vector per_term(2);
  expect_error<EvaluationError>([&] { fx.p.cost_values(x, per_term); }, {"cost term 'f'", "nan"});
  fx.f->return_nan = false;
  fx.f->gradient_error = std::numeric_limits<double>::infinity();
  Vector grad(5), g(2), jac(4);
  expect_error<EvaluationError>([&] { fx.p.gradient(x, grad); }, {"'f'", "gradient", "entry 1"});
  fx.f->gradient_error = 0.0;
  fx.c->return_nan = true;
  expect_error<EvaluationError>([&] { fx.p.constraints(x, g); },
                                {"'c'", "constraint values", "entry 1"});
  fx.c->return_nan = false;
  fx.c->jacobian_error = std::numeric_limits<double>::quiet_NaN();
  expect_error<EvaluationError>([&] { fx.p.jacobian_values(x, jac); },
                                {"'c'", "Jacobian", "entry 2"});
  fx.c->jacobian_error = 0.0;
  fx.c->hessian_error = std::numeric_limits<double>::quiet_NaN();
  Vector h(fx.p.structure().hessian_exact.nnz());
  expect_error<EvaluationError>(
      [&] { fx.p.hessian_values(HessianMode::kExact, x, 1.0, Vector::Ones(2), h); },
      {"'c'", "Hessian", "entry 0"});
}

TEST(CompositeProblemErrors, EvaluationAtANonFinitePoint) {
  Fixture fx;
  Vector x = point();
  x[3] = std::numeric_limits<double>::quiet_NaN();
  expect_error<EvaluationError>([&] { fx.p.objective(x); }, {"non-finite point", "b[1]"});
  x[3] = -std::numeric_limits<double>::infinity();
  Vector g(2), grad(5);
  expect_error<EvaluationError>([&] { fx.p.constraints(x, g); }, {"non-finite point", "b[1]"});
  // A NaN point right after a finite one is refused too (not served from a cache).
  x[3] = 0.4;
  EXPECT_NO_THROW(fx.p.objective(x));
  x[0] = std::numeric_limits<double>::quiet_NaN();
  expect_error<EvaluationError>([&] { fx.p.gradient(x, grad); }, {"a[0]"});
}

TEST(CompositeProblemErrors, HessianModeNotOffered) {
  struct NoHessian final : CostTerm {
    NoHessian() : CostTerm("nohess", {"a"}) {}
    double value(const ConstVectorRef& x) override { return x.squaredNorm(); }
    void gradient(const ConstVectorRef& x, VectorRef g) override { g = 2 * x; }
  };
  CompositeProblem p;
  add_ab_variables(p);
  p.add_cost(std::make_shared<NoHessian>());
  p.finalize();
  EXPECT_FALSE(p.structure().has_exact_hessian);
  EXPECT_FALSE(p.structure().has_gauss_newton_hessian);
  Vector v(1);
  expect_error<ProblemError>(
      [&] { p.hessian_values(HessianMode::kExact, Vector::Zero(5), 1.0, Vector(0), v); },
      {"exact"});
}

namespace {

// A constraint set whose pattern can change after finalize (a bug in user code).
class ShiftyConstraint final : public ppfc::nlp::ConstraintSet {
 public:
  ShiftyConstraint() : ConstraintSet("shifty", 1, {"x"}) {}
  bool shifted = false;
  void bounds(ppfc::nlp::VectorRef lo, ppfc::nlp::VectorRef up) const override {
    lo.setZero();
    up.setConstant(1.0);
  }
  bool is_linear() const override { return true; }
  void evaluate(const ppfc::nlp::ConstVectorRef& x, ppfc::nlp::VectorRef g) override {
    g[0] = shifted ? x[1] : x[0];
  }
  ppfc::nlp::SparsityPattern jacobian_sparsity() const override {
    ppfc::nlp::SparsityPattern p;
    p.rows = 1;
    p.cols = 2;
    p.add(0, shifted ? 1 : 0);  // same number of entries, another place
    return p;
  }
  void jacobian_values(const ppfc::nlp::ConstVectorRef&, ppfc::nlp::VectorRef v) override {
    v[0] = 1.0;
  }
};

TEST(CompositeProblemStructure, AChangedPatternIsDetectedAndRefused) {
  ppfc::nlp::CompositeProblem p;
  p.add_variables(ppfc::nlp::VariableSet("x", 2));
  auto c = std::make_shared<ShiftyConstraint>();
  p.add_constraints(c);
  p.finalize();
  EXPECT_NO_THROW(p.verify_structure());
  c->shifted = true;  // same nnz, different column: must not be mis-assembled silently
  try {
    p.verify_structure();
    FAIL() << "expected ProblemError";
  } catch (const ppfc::nlp::ProblemError& e) {
    EXPECT_NE(std::string(e.what()).find("shifty"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("changed"), std::string::npos) << e.what();
  }
}

}  // namespace
