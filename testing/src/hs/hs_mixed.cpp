// Hock-Schittkowski problems with nonlinear inequality (and mixed) constraints:
// HS10, HS11, HS12, HS14, HS43, HS65, HS71, HS100.
#include <cmath>

#include "hs_common.hpp"

namespace ppfc::testing::hs::detail {
namespace {

// Row-wise lower triangle of a dense 4 x 4 block, Ipopt's hs071 order:
// (0,0) (1,0) (1,1) (2,0) (2,1) (2,2) (3,0) (3,1) (3,2) (3,3).
SparsityPattern hs071_hessian_pattern() {
  SparsityPattern p;
  p.rows = p.cols = 4;
  for (Index r = 0; r < 4; ++r) {
    for (Index c = 0; c <= r; ++c) p.add(r, c);
  }
  return p;
}

// HS71's objective f = x1 x4 (x1 + x2 + x3) + x3, differentiated by hand exactly as in
// Ipopt's hs071 example (eval_grad_f and the objective part of eval_h).
class Hs71Cost final : public nlp::CostTerm {
 public:
  Hs71Cost() : CostTerm("f", {"x"}) {}
  double value(const ConstVectorRef& x) override {
    return x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2];
  }
  void gradient(const ConstVectorRef& x, VectorRef grad) override {
    grad[0] = x[0] * x[3] + x[3] * (x[0] + x[1] + x[2]);
    grad[1] = x[0] * x[3];
    grad[2] = x[0] * x[3] + 1.0;
    grad[3] = x[0] * (x[0] + x[1] + x[2]);
  }
  bool has_hessian() const override { return true; }
  SparsityPattern hessian_sparsity() const override { return hs071_hessian_pattern(); }
  void hessian_values(const ConstVectorRef& x, double obj_factor, VectorRef values) override {
    values[0] = obj_factor * (2 * x[3]);                // 0,0
    values[1] = obj_factor * (x[3]);                    // 1,0
    values[2] = 0.0;                                    // 1,1
    values[3] = obj_factor * (x[3]);                    // 2,0
    values[4] = 0.0;                                    // 2,1
    values[5] = 0.0;                                    // 2,2
    values[6] = obj_factor * (2 * x[0] + x[1] + x[2]);  // 3,0
    values[7] = obj_factor * (x[0]);                    // 3,1
    values[8] = obj_factor * (x[0]);                    // 3,2
    values[9] = 0.0;                                    // 3,3
  }
};

// HS71's constraints g1 = x1 x2 x3 x4 >= 25, g2 = x1^2 + x2^2 + x3^2 + x4^2 = 40, by hand
// as in hs071 (eval_jac_g with its dense row-wise Jacobian, the constraint part of eval_h).
class Hs71Constraints final : public nlp::ConstraintSet {
 public:
  Hs71Constraints() : ConstraintSet("g", 2, {"x"}) {}
  void bounds(VectorRef lower, VectorRef upper) const override {
    lower << 25.0, 40.0;
    upper << kInfinity, 40.0;
  }
  void evaluate(const ConstVectorRef& x, VectorRef g) override {
    g[0] = x[0] * x[1] * x[2] * x[3];
    g[1] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3];
  }
  SparsityPattern jacobian_sparsity() const override {
    SparsityPattern p;
    p.rows = 2;
    p.cols = 4;
    for (Index r = 0; r < 2; ++r) {
      for (Index c = 0; c < 4; ++c) p.add(r, c);
    }
    return p;
  }
  void jacobian_values(const ConstVectorRef& x, VectorRef values) override {
    values[0] = x[1] * x[2] * x[3];  // 0,0
    values[1] = x[0] * x[2] * x[3];  // 0,1
    values[2] = x[0] * x[1] * x[3];  // 0,2
    values[3] = x[0] * x[1] * x[2];  // 0,3
    values[4] = 2 * x[0];            // 1,0
    values[5] = 2 * x[1];            // 1,1
    values[6] = 2 * x[2];            // 1,2
    values[7] = 2 * x[3];            // 1,3
  }
  bool has_hessian() const override { return true; }
  SparsityPattern hessian_sparsity() const override { return hs071_hessian_pattern(); }
  void hessian_values(const ConstVectorRef& x, const ConstVectorRef& lambda,
                      VectorRef values) override {
    // first constraint
    values[0] = 0.0;                        // 0,0
    values[1] = lambda[0] * (x[2] * x[3]);  // 1,0
    values[2] = 0.0;                        // 1,1
    values[3] = lambda[0] * (x[1] * x[3]);  // 2,0
    values[4] = lambda[0] * (x[0] * x[3]);  // 2,1
    values[5] = 0.0;                        // 2,2
    values[6] = lambda[0] * (x[1] * x[2]);  // 3,0
    values[7] = lambda[0] * (x[0] * x[2]);  // 3,1
    values[8] = lambda[0] * (x[0] * x[1]);  // 3,2
    values[9] = 0.0;                        // 3,3
    // second constraint
    values[0] += lambda[1] * 2;  // 0,0
    values[2] += lambda[1] * 2;  // 1,1
    values[5] += lambda[1] * 2;  // 2,2
    values[9] += lambda[1] * 2;  // 3,3
  }
};

// HS65's constraint 48 - x1^2 - x2^2 - x3^2 >= 0 by hand: diagonal Hessian -2 lambda.
class Hs65Constraint final : public nlp::ConstraintSet {
 public:
  Hs65Constraint() : ConstraintSet("g", 1, {"x"}) {}
  void bounds(VectorRef lower, VectorRef upper) const override {
    lower[0] = 0.0;
    upper[0] = kInfinity;
  }
  void evaluate(const ConstVectorRef& x, VectorRef g) override { g[0] = 48.0 - x.squaredNorm(); }
  SparsityPattern jacobian_sparsity() const override { return SparsityPattern::dense(1, 3); }
  void jacobian_values(const ConstVectorRef& x, VectorRef values) override { values = -2.0 * x; }
  bool has_hessian() const override { return true; }
  SparsityPattern hessian_sparsity() const override {
    SparsityPattern p;
    p.rows = p.cols = 3;
    for (Index i = 0; i < 3; ++i) p.add(i, i);
    return p;
  }
  void hessian_values(const ConstVectorRef&, const ConstVectorRef& lambda,
                      VectorRef values) override {
    values.setConstant(-2.0 * lambda[0]);
  }
};

struct Hs10Cost {
  template <class T>
  T operator()(const Eigen::Matrix<T, 2, 1>& x) const {
    return x[0] - x[1];
  }
};
struct Hs10Constraint {
  template <class T>
  void operator()(const Eigen::Matrix<T, 2, 1>& x, Eigen::Matrix<T, 1, 1>& g) const {
    g[0] = -3.0 * x[0] * x[0] + 2.0 * x[0] * x[1] - x[1] * x[1] + 1.0;
  }
};

struct Hs11Cost {
  template <class T>
  T operator()(const Eigen::Matrix<T, 2, 1>& x) const {
    return (x[0] - 5.0) * (x[0] - 5.0) + x[1] * x[1] - 25.0;
  }
};
struct Hs11Constraint {
  template <class T>
  void operator()(const Eigen::Matrix<T, 2, 1>& x, Eigen::Matrix<T, 1, 1>& g) const {
    g[0] = -x[0] * x[0] + x[1];
  }
};

struct Hs12Cost {
  template <class T>
  T operator()(const Eigen::Matrix<T, 2, 1>& x) const {
    return 0.5 * x[0] * x[0] + x[1] * x[1] - x[0] * x[1] - 7.0 * x[0] - 7.0 * x[1];
  }
};
struct Hs12Constraint {
  template <class T>
  void operator()(const Eigen::Matrix<T, 2, 1>& x, Eigen::Matrix<T, 1, 1>& g) const {
    g[0] = 25.0 - 4.0 * x[0] * x[0] - x[1] * x[1];
  }
};

struct Hs14Constraint {
  template <class T>
  void operator()(const Eigen::Matrix<T, 2, 1>& x, Eigen::Matrix<T, 1, 1>& g) const {
    g[0] = -0.25 * x[0] * x[0] - x[1] * x[1] + 1.0;
  }
};

// HS43, Rosen-Suzuki.
struct Hs43Cost {
  template <class T>
  T operator()(const Eigen::Matrix<T, 4, 1>& x) const {
    return x[0] * x[0] + x[1] * x[1] + 2.0 * x[2] * x[2] + x[3] * x[3] - 5.0 * x[0] - 5.0 * x[1] -
           21.0 * x[2] + 7.0 * x[3];
  }
};
struct Hs43Constraint {
  template <class T>
  void operator()(const Eigen::Matrix<T, 4, 1>& x, Eigen::Matrix<T, 3, 1>& g) const {
    const T s0 = x[0] * x[0], s1 = x[1] * x[1], s2 = x[2] * x[2], s3 = x[3] * x[3];
    g[0] = 8.0 - s0 - s1 - s2 - s3 - x[0] + x[1] - x[2] + x[3];
    g[1] = 10.0 - s0 - 2.0 * s1 - s2 - 2.0 * s3 + x[0] + x[3];
    g[2] = 5.0 - 2.0 * s0 - s1 - s2 - 2.0 * x[0] + x[1] + x[3];
  }
};

struct Hs65Cost {
  template <class T>
  T operator()(const Eigen::Matrix<T, 3, 1>& x) const {
    const T a = x[0] - x[1], b = x[0] + x[1] - 10.0, c = x[2] - 5.0;
    return a * a + b * b / 9.0 + c * c;
  }
};

struct Hs100Cost {
  template <class T>
  T operator()(const Eigen::Matrix<T, 7, 1>& x) const {
    const T a = x[0] - 10.0, b = x[1] - 12.0, d = x[3] - 11.0;
    const T x3s = x[2] * x[2], x5s = x[4] * x[4], x7s = x[6] * x[6];
    return a * a + 5.0 * b * b + x3s * x3s + 3.0 * d * d + 10.0 * x5s * x5s * x5s +
           7.0 * x[5] * x[5] + x7s * x7s - 4.0 * x[5] * x[6] - 10.0 * x[5] - 8.0 * x[6];
  }
};
struct Hs100Constraint {
  template <class T>
  void operator()(const Eigen::Matrix<T, 7, 1>& x, Eigen::Matrix<T, 4, 1>& g) const {
    const T x2s = x[1] * x[1];
    g[0] = 127.0 - 2.0 * x[0] * x[0] - 3.0 * x2s * x2s - x[2] - 4.0 * x[3] * x[3] - 5.0 * x[4];
    g[1] = 282.0 - 7.0 * x[0] - 3.0 * x[1] - 10.0 * x[2] * x[2] - x[3] + x[4];
    g[2] = 196.0 - 23.0 * x[0] - x2s - 6.0 * x[5] * x[5] + 8.0 * x[6];
    g[3] =
        -4.0 * x[0] * x[0] - x2s + 3.0 * x[0] * x[1] - 2.0 * x[2] * x[2] - 5.0 * x[5] + 11.0 * x[6];
  }
};

}  // namespace

void add_mixed(std::vector<HsProblem>& out) {
  // HS10 (LQR-T1): linear objective, one concave quadratic inequality.
  out.push_back({"HS10", 10, "LQR-T1: linear objective, one quadratic inequality",
                 "AutoDiffCost + AutoDiffConstraint",
                 [] {
                   auto p = make_problem(vec({-10.0, 10.0}));
                   p->add_cost(ad_cost<2, Hs10Cost>("f"));
                   p->add_constraints(
                       ad_constraint<1, 2, Hs10Constraint>("g", zeros<1>(), infinities<1>()));
                   p->finalize();
                   return p;
                 },
                 -1.0, vec({0.0, 1.0})});

  // HS11 (QQR-T1): x* on the parabola x2 = x1^2 with 2 x1^3 + x1 = 5.
  out.push_back({"HS11", 11, "QQR-T1: quadratic objective, one quadratic inequality",
                 "AutoDiffCost + AutoDiffConstraint",
                 [] {
                   auto p = make_problem(vec({4.9, 0.1}));
                   p->add_cost(ad_cost<2, Hs11Cost>("f"));
                   p->add_constraints(
                       ad_constraint<1, 2, Hs11Constraint>("g", zeros<1>(), infinities<1>()));
                   p->finalize();
                   return p;
                 },
                 -8.498464223154677, vec({1.234772825053297, 1.5246639294901})});

  // HS12 (QQR-T1): f* = -30 at (2, 3).
  out.push_back({"HS12", 12, "QQR-T1: quadratic objective, one quadratic inequality",
                 "AutoDiffCost + AutoDiffConstraint",
                 [] {
                   auto p = make_problem(vec({0.0, 0.0}));
                   p->add_cost(ad_cost<2, Hs12Cost>("f"));
                   p->add_constraints(
                       ad_constraint<1, 2, Hs12Constraint>("g", zeros<1>(), infinities<1>()));
                   p->finalize();
                   return p;
                 },
                 -30.0, vec({2.0, 3.0})});

  // HS14 (QQR-T1, Bracken-McCormick): f = (x1 - 2)^2 + (x2 - 1)^2 (AffineResidual), a linear
  // equality (LinearConstraints) and a quadratic inequality (AutoDiffConstraint) in two
  // sets; f* = 9 - 23 sqrt(7) / 8.
  out.push_back(
      {"HS14", 14, "QQR-T1: quadratic objective, one linear equality, one quadratic inequality",
       "AffineResidual + LinearConstraints + AutoDiffConstraint",
       [] {
         auto p = make_problem(vec({2.0, 2.0}));
         p->add_cost(
             std::make_shared<AffineResidual>("f", Matrix::Identity(2, 2), vec({2.0, 1.0})));
         Matrix a(1, 2);
         a << 1.0, -2.0;
         p->add_constraints(std::make_shared<LinearConstraints>("h", a, vec({-1.0}), vec({-1.0})));
         p->add_constraints(ad_constraint<1, 2, Hs14Constraint>("g", zeros<1>(), infinities<1>()));
         p->finalize();
         return p;
       },
       9.0 - 23.0 * std::sqrt(7.0) / 8.0,
       vec({0.5 * (std::sqrt(7.0) - 1.0), 0.25 * (std::sqrt(7.0) + 1.0)})});

  // HS43 (QQR-T1, Rosen-Suzuki): three convex quadratic inequalities; f* = -44.
  out.push_back({"HS43", 43, "QQR-T1: quadratic objective, three quadratic inequalities",
                 "AutoDiffCost + AutoDiffConstraint",
                 [] {
                   auto p = make_problem(Vector::Zero(4));
                   p->add_cost(ad_cost<4, Hs43Cost>("f"));
                   p->add_constraints(
                       ad_constraint<3, 4, Hs43Constraint>("g", zeros<3>(), infinities<3>()));
                   p->finalize();
                   return p;
                 },
                 -44.0, vec({0.0, 1.0, 2.0, -1.0})});

  // HS65 (QQR-P1): one quadratic inequality written by hand, bounds; x0 violates a bound.
  out.push_back({"HS65", 65, "QQR-P1: quadratic objective, one quadratic inequality, bounds",
                 "AutoDiffCost + hand-written ConstraintSet",
                 [] {
                   auto p = make_problem(vec({-4.5, -4.5, -5.0}), vec({4.5, 4.5, 5.0}),
                                         vec({-5.0, 5.0, 0.0}));
                   p->add_cost(ad_cost<3, Hs65Cost>("f"));
                   p->add_constraints(std::make_shared<Hs65Constraint>());
                   p->finalize();
                   return p;
                 },
                 0.9535288567, vec({3.650461821, 3.65046168, 4.6204170507})});

  // HS71 (PPR-P1): Ipopt's hs071 example, every derivative hand-written as there.
  out.push_back({"HS71", 71,
                 "PPR-P1: polynomial objective, one polynomial inequality, "
                 "one quadratic equality, bounds",
                 "hand-written CostTerm + ConstraintSet (Ipopt's hs071)",
                 [] {
                   auto p = make_problem(Vector::Constant(4, 1.0), Vector::Constant(4, 5.0),
                                         vec({1.0, 5.0, 5.0, 1.0}));
                   p->add_cost(std::make_shared<Hs71Cost>());
                   p->add_constraints(std::make_shared<Hs71Constraints>());
                   p->finalize();
                   return p;
                 },
                 17.0140172891, vec({1.0, 4.7429996418, 3.8211499817, 1.3794082897})});

  // HS100 (PPR-P1): four polynomial inequalities in seven variables.
  out.push_back({"HS100", 100, "PPR-P1: polynomial objective, four polynomial inequalities",
                 "AutoDiffCost + AutoDiffConstraint (7 variables)",
                 [] {
                   auto p = make_problem(vec({1.0, 2.0, 0.0, 4.0, 0.0, 1.0, 1.0}));
                   p->add_cost(ad_cost<7, Hs100Cost>("f"));
                   p->add_constraints(
                       ad_constraint<4, 7, Hs100Constraint>("g", zeros<4>(), infinities<4>()));
                   p->finalize();
                   return p;
                 },
                 680.6300573,
                 vec({2.330499, 1.951372, -0.4775414, 4.365726, -0.6244870, 1.038131, 1.594227})});
}

}  // namespace ppfc::testing::hs::detail
