// Hock-Schittkowski problems with linear constraints only (equalities and
// inequalities): HS21, HS28, HS35, HS36, HS37, HS44, HS48, HS49, HS50, HS51, HS52, HS76.
// Every constraint set here says is_linear(), so a feasible-path solver may keep it
// satisfied; most are hand-written LinearConstraints, HS36, HS37 and HS52 use
// AutoDiffConstraint flagged linear.
#include <cmath>

#include "hs_common.hpp"

namespace ppfc::testing::hs::detail {
namespace {

struct NegativeProduct3 {
  template <class T>
  T operator()(const Eigen::Matrix<T, 3, 1>& x) const {
    return -x[0] * x[1] * x[2];
  }
};

struct Hs36Constraint {
  template <class T>
  void operator()(const Eigen::Matrix<T, 3, 1>& x, Eigen::Matrix<T, 1, 1>& g) const {
    g[0] = 72.0 - x[0] - 2.0 * x[1] - 2.0 * x[2];
  }
};

struct Hs37Constraint {
  template <class T>
  void operator()(const Eigen::Matrix<T, 3, 1>& x, Eigen::Matrix<T, 2, 1>& g) const {
    g[0] = 72.0 - x[0] - 2.0 * x[1] - 2.0 * x[2];
    g[1] = x[0] + 2.0 * x[1] + 2.0 * x[2];
  }
};

struct Hs49Cost {
  template <class T>
  T operator()(const Eigen::Matrix<T, 5, 1>& x) const {
    const T a = x[0] - x[1], b = x[2] - 1.0, c = x[3] - 1.0, d = x[4] - 1.0;
    const T c2 = c * c, d2 = d * d;
    return a * a + b * b + c2 * c2 + d2 * d2 * d2;
  }
};

struct Hs50Cost {
  template <class T>
  T operator()(const Eigen::Matrix<T, 5, 1>& x) const {
    const T a = x[0] - x[1], b = x[1] - x[2], c = x[2] - x[3], d = x[3] - x[4];
    const T c2 = c * c, d2 = d * d;
    return a * a + b * b + c2 * c2 + d2 * d2;
  }
};

struct Hs52Constraint {
  template <class T>
  void operator()(const Eigen::Matrix<T, 5, 1>& x, Eigen::Matrix<T, 3, 1>& g) const {
    g[0] = x[0] + 3.0 * x[1];
    g[1] = x[2] + x[3] - 2.0 * x[4];
    g[2] = x[1] - x[4];
  }
};

}  // namespace

void add_linear(std::vector<HsProblem>& out) {
  // HS21 (QLR-T1): f = 0.01 x1^2 + x2^2 - 100 (hand-written QuadraticCost),
  // 10 x1 - x2 >= 10 (hand-written LinearConstraints), bounds; x0 violates the bounds.
  out.push_back({"HS21", 21, "QLR-T1: quadratic objective, one linear inequality, bounds",
                 "QuadraticCost + LinearConstraints (hand-written)",
                 [] {
                   auto p = make_problem(vec({2.0, -50.0}), vec({50.0, 50.0}), vec({-1.0, -1.0}));
                   p->add_cost(std::make_shared<QuadraticCost>(
                       "f", mat(2, 2, {0.02, 0.0, 0.0, 2.0}), Vector::Zero(2), -100.0));
                   p->add_constraints(std::make_shared<LinearConstraints>(
                       "g", mat(1, 2, {10.0, -1.0}), vec({10.0}), vec({kInfinity})));
                   p->finalize();
                   return p;
                 },
                 -99.96, vec({2.0, 0.0})});

  // HS28 (QLR-T1): f = (x1 + x2)^2 + (x2 + x3)^2 (AffineResidual), one linear equality.
  out.push_back({"HS28", 28, "QLR-T1: quadratic objective, one linear equality",
                 "AffineResidual + LinearConstraints",
                 [] {
                   auto p = make_problem(vec({-4.0, 1.0, 1.0}));
                   p->add_cost(std::make_shared<AffineResidual>(
                       "f", mat(2, 3, {1.0, 1.0, 0.0, 0.0, 1.0, 1.0}), Vector::Zero(2)));
                   p->add_constraints(std::make_shared<LinearConstraints>(
                       "h", mat(1, 3, {1.0, 2.0, 3.0}), vec({1.0}), vec({1.0})));
                   p->finalize();
                   return p;
                 },
                 0.0, vec({0.5, -0.5, 0.5})});

  // HS35 (QLR-T1, Beale's problem): convex quadratic (hand-written QuadraticCost),
  // x1 + x2 + 2 x3 <= 3, x >= 0; f* = 1/9.
  out.push_back({"HS35", 35, "QLR-T1: quadratic objective, one linear inequality, bounds",
                 "QuadraticCost + LinearConstraints (hand-written)",
                 [] {
                   auto p = make_problem(Vector::Zero(3), Vector::Constant(3, kInfinity),
                                         Vector::Constant(3, 0.5));
                   p->add_cost(std::make_shared<QuadraticCost>(
                       "f", mat(3, 3, {4.0, 2.0, 2.0, 2.0, 4.0, 0.0, 2.0, 0.0, 2.0}),
                       vec({-8.0, -6.0, -4.0}), 9.0));
                   p->add_constraints(std::make_shared<LinearConstraints>(
                       "g", mat(1, 3, {1.0, 1.0, 2.0}), vec({-kInfinity}), vec({3.0})));
                   p->finalize();
                   return p;
                 },
                 1.0 / 9.0, vec({4.0 / 3.0, 7.0 / 9.0, 4.0 / 9.0})});

  // HS36 (PLR-T1): f = -x1 x2 x3, 72 - x1 - 2 x2 - 2 x3 >= 0 (AutoDiffConstraint
  // flagged linear), bounds; f* = -3300.
  out.push_back(
      {"HS36", 36, "PLR-T1: polynomial objective, one linear inequality, bounds",
       "AutoDiffCost + AutoDiffConstraint (linear)",
       [] {
         auto p = make_problem(Vector::Zero(3), vec({20.0, 11.0, 42.0}), Vector::Constant(3, 10.0));
         p->add_cost(ad_cost<3, NegativeProduct3>("f"));
         p->add_constraints(
             ad_constraint<1, 3, Hs36Constraint>("g", zeros<1>(), infinities<1>(), {}, true));
         p->finalize();
         return p;
       },
       -3300.0, vec({20.0, 11.0, 15.0})});

  // HS37 (PLR-T1): as HS36 with the two-sided 0 <= x1 + 2 x2 + 2 x3 <= 72 written as two
  // rows, 0 <= x <= 42; f* = -3456.
  out.push_back({"HS37", 37, "PLR-T1: polynomial objective, two linear inequalities, bounds",
                 "AutoDiffCost + AutoDiffConstraint (linear)",
                 [] {
                   auto p = make_problem(Vector::Zero(3), Vector::Constant(3, 42.0),
                                         Vector::Constant(3, 10.0));
                   p->add_cost(ad_cost<3, NegativeProduct3>("f"));
                   p->add_constraints(ad_constraint<2, 3, Hs37Constraint>(
                       "g", zeros<2>(), infinities<2>(), {}, true));
                   p->finalize();
                   return p;
                 },
                 -3456.0, vec({24.0, 12.0, 12.0})});

  // HS44 (QLR-T1): indefinite bilinear objective (QuadraticCost), six linear
  // inequalities, x >= 0. Several local minima (vertices); the global one is f* = -15.
  out.push_back(
      {"HS44", 44, "QLR-T1: indefinite quadratic objective, six linear inequalities, bounds",
       "QuadraticCost + LinearConstraints (hand-written)",
       [] {
         auto p = make_problem(Vector::Zero(4), Vector::Constant(4, kInfinity), Vector::Zero(4));
         p->add_cost(std::make_shared<QuadraticCost>("f",
                                                     mat(4, 4,
                                                         {0.0, 0.0, -1.0, 1.0,  //
                                                          0.0, 0.0, 1.0, -1.0,  //
                                                          -1.0, 1.0, 0.0, 0.0,  //
                                                          1.0, -1.0, 0.0, 0.0}),
                                                     vec({1.0, -1.0, -1.0, 0.0}), 0.0));
         p->add_constraints(std::make_shared<LinearConstraints>(
             "g", mat(6, 4, {1.0, 2.0, 0.0, 0.0,  //
                             4.0, 1.0, 0.0, 0.0,  //
                             3.0, 4.0, 0.0, 0.0,  //
                             0.0, 0.0, 2.0, 1.0,  //
                             0.0, 0.0, 1.0, 2.0,  //
                             0.0, 0.0, 1.0, 1.0}),
             Vector::Constant(6, -kInfinity), vec({8.0, 12.0, 12.0, 8.0, 8.0, 5.0})));
         p->finalize();
         return p;
       },
       -15.0, vec({0.0, 3.0, 0.0, 4.0})});

  // HS48 (QLR-T1): f = (x1 - 1)^2 + (x2 - x3)^2 + (x4 - x5)^2 (AffineResidual), two
  // linear equalities.
  out.push_back({"HS48", 48, "QLR-T1: quadratic objective, two linear equalities",
                 "AffineResidual + LinearConstraints",
                 [] {
                   auto p = make_problem(vec({3.0, 5.0, -3.0, 2.0, -2.0}));
                   p->add_cost(std::make_shared<AffineResidual>("f",
                                                                mat(3, 5,
                                                                    {1.0, 0.0, 0.0, 0.0, 0.0,   //
                                                                     0.0, 1.0, -1.0, 0.0, 0.0,  //
                                                                     0.0, 0.0, 0.0, 1.0, -1.0}),
                                                                vec({1.0, 0.0, 0.0})));
                   p->add_constraints(
                       std::make_shared<LinearConstraints>("h",
                                                           mat(2, 5,
                                                               {1.0, 1.0, 1.0, 1.0, 1.0,  //
                                                                0.0, 0.0, 1.0, -2.0, -2.0}),
                                                           vec({5.0, -3.0}), vec({5.0, -3.0})));
                   p->finalize();
                   return p;
                 },
                 0.0, Vector::Ones(5)});

  // HS49 (PLR-T1): quartic and sextic terms (degenerate minimum), two linear equalities.
  out.push_back({"HS49", 49, "PLR-T1: polynomial objective, two linear equalities",
                 "AutoDiffCost + LinearConstraints",
                 [] {
                   auto p = make_problem(vec({10.0, 7.0, 2.0, -3.0, 0.8}));
                   p->add_cost(ad_cost<5, Hs49Cost>("f"));
                   p->add_constraints(
                       std::make_shared<LinearConstraints>("h",
                                                           mat(2, 5,
                                                               {1.0, 1.0, 1.0, 4.0, 0.0,  //
                                                                0.0, 0.0, 1.0, 0.0, 5.0}),
                                                           vec({7.0, 6.0}), vec({7.0, 6.0})));
                   p->finalize();
                   return p;
                 },
                 0.0, Vector::Ones(5)});

  // HS50 (PLR-T1): quartic terms, three linear equalities.
  out.push_back({"HS50", 50, "PLR-T1: polynomial objective, three linear equalities",
                 "AutoDiffCost + LinearConstraints",
                 [] {
                   auto p = make_problem(vec({35.0, -31.0, 11.0, 5.0, -5.0}));
                   p->add_cost(ad_cost<5, Hs50Cost>("f"));
                   p->add_constraints(std::make_shared<LinearConstraints>(
                       "h",
                       mat(3, 5,
                           {1.0, 2.0, 3.0, 0.0, 0.0,  //
                            0.0, 1.0, 2.0, 3.0, 0.0,  //
                            0.0, 0.0, 1.0, 2.0, 3.0}),
                       Vector::Constant(3, 6.0), Vector::Constant(3, 6.0)));
                   p->finalize();
                   return p;
                 },
                 0.0, Vector::Ones(5)});

  // HS51 (QLR-T1): least squares (AffineResidual), three linear equalities.
  out.push_back(
      {"HS51", 51, "QLR-T1: quadratic objective, three linear equalities",
       "AffineResidual + LinearConstraints",
       [] {
         auto p = make_problem(vec({2.5, 0.5, 2.0, -1.0, 0.5}));
         p->add_cost(std::make_shared<AffineResidual>("f", mat(4, 5, {1.0, -1.0, 0.0, 0.0, 0.0,  //
                                                                      0.0, 1.0,  1.0, 0.0, 0.0,  //
                                                                      0.0, 0.0,  0.0, 1.0, 0.0,  //
                                                                      0.0, 0.0,  0.0, 0.0, 1.0}),
                                                      vec({0.0, 2.0, 1.0, 1.0})));
         p->add_constraints(std::make_shared<LinearConstraints>("h",
                                                                mat(3, 5,
                                                                    {1.0, 3.0, 0.0, 0.0, 0.0,   //
                                                                     0.0, 0.0, 1.0, 1.0, -2.0,  //
                                                                     0.0, 1.0, 0.0, 0.0, -1.0}),
                                                                vec({4.0, 0.0, 0.0}),
                                                                vec({4.0, 0.0, 0.0})));
         p->finalize();
         return p;
       },
       0.0, Vector::Ones(5)});

  // HS52 (QLR-T1): least squares (AffineResidual), three linear equalities written as an
  // AutoDiffConstraint flagged linear; f* = 1859/349.
  out.push_back(
      {"HS52", 52, "QLR-T1: quadratic objective, three linear equalities",
       "AffineResidual + AutoDiffConstraint (linear)",
       [] {
         auto p = make_problem(Vector::Constant(5, 2.0));
         p->add_cost(std::make_shared<AffineResidual>("f", mat(4, 5, {4.0, -1.0, 0.0, 0.0, 0.0,  //
                                                                      0.0, 1.0,  1.0, 0.0, 0.0,  //
                                                                      0.0, 0.0,  0.0, 1.0, 0.0,  //
                                                                      0.0, 0.0,  0.0, 0.0, 1.0}),
                                                      vec({0.0, 2.0, 1.0, 1.0})));
         p->add_constraints(
             ad_constraint<3, 5, Hs52Constraint>("h", zeros<3>(), zeros<3>(), {}, true));
         p->finalize();
         return p;
       },
       1859.0 / 349.0, vec({-33.0, 11.0, 180.0, -158.0, 11.0}) / 349.0});

  // HS76 (QLR-P1): convex quadratic (QuadraticCost), three linear inequalities, x >= 0;
  // x* = (3/11, 23/11, 0, 6/11), f* = -103/22.
  out.push_back({"HS76", 76, "QLR-P1: quadratic objective, three linear inequalities, bounds",
                 "QuadraticCost + LinearConstraints (hand-written)",
                 [] {
                   auto p = make_problem(Vector::Zero(4), Vector::Constant(4, kInfinity),
                                         Vector::Constant(4, 0.5));
                   p->add_cost(std::make_shared<QuadraticCost>("f",
                                                               mat(4, 4,
                                                                   {2.0, 0.0, -1.0, 0.0,  //
                                                                    0.0, 1.0, 0.0, 0.0,   //
                                                                    -1.0, 0.0, 2.0, 1.0,  //
                                                                    0.0, 0.0, 1.0, 1.0}),
                                                               vec({-1.0, -3.0, 1.0, -1.0}), 0.0));
                   p->add_constraints(std::make_shared<LinearConstraints>(
                       "g",
                       mat(3, 4,
                           {1.0, 2.0, 1.0, 1.0,   //
                            3.0, 1.0, 2.0, -1.0,  //
                            0.0, 1.0, 4.0, 0.0}),
                       vec({-kInfinity, -kInfinity, 1.5}), vec({5.0, 4.0, kInfinity})));
                   p->finalize();
                   return p;
                 },
                 -103.0 / 22.0, vec({3.0 / 11.0, 23.0 / 11.0, 0.0, 6.0 / 11.0})});
}

}  // namespace ppfc::testing::hs::detail
