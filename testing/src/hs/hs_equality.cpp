// Hock-Schittkowski problems with nonlinear equality constraints only:
// HS6, HS7, HS26, HS27, HS39, HS40.
#include <cmath>

#include "hs_common.hpp"

namespace ppfc::testing::hs::detail {
namespace {

struct Hs6Constraint {
  template <class T>
  void operator()(const Eigen::Matrix<T, 2, 1>& x, Eigen::Matrix<T, 1, 1>& g) const {
    g[0] = 10.0 * (x[1] - x[0] * x[0]);
  }
};

struct Hs7Cost {
  template <class T>
  T operator()(const Eigen::Matrix<T, 2, 1>& x) const {
    using std::log;
    return log(1.0 + x[0] * x[0]) - x[1];
  }
};
struct Hs7Constraint {
  template <class T>
  void operator()(const Eigen::Matrix<T, 2, 1>& x, Eigen::Matrix<T, 1, 1>& g) const {
    const T a = 1.0 + x[0] * x[0];
    g[0] = a * a + x[1] * x[1];
  }
};

struct Hs26Cost {
  template <class T>
  T operator()(const Eigen::Matrix<T, 3, 1>& x) const {
    const T a = x[0] - x[1], b = x[1] - x[2];
    return a * a + b * b * b * b;
  }
};
struct Hs26Constraint {
  template <class T>
  void operator()(const Eigen::Matrix<T, 3, 1>& x, Eigen::Matrix<T, 1, 1>& g) const {
    g[0] = (1.0 + x[1] * x[1]) * x[0] + x[2] * x[2] * x[2] * x[2];
  }
};

struct Hs27Residual {
  template <class T>
  void operator()(const Eigen::Matrix<T, 3, 1>& x, Eigen::Matrix<T, 2, 1>& r) const {
    r[0] = 0.1 * (x[0] - 1.0);
    r[1] = x[1] - x[0] * x[0];
  }
};
struct Hs27Constraint {
  template <class T>
  void operator()(const Eigen::Matrix<T, 3, 1>& x, Eigen::Matrix<T, 1, 1>& g) const {
    g[0] = x[0] + x[2] * x[2];
  }
};

struct Hs39Constraint {
  template <class T>
  void operator()(const Eigen::Matrix<T, 4, 1>& x, Eigen::Matrix<T, 2, 1>& g) const {
    g[0] = x[1] - x[0] * x[0] * x[0] - x[2] * x[2];
    g[1] = x[0] * x[0] - x[1] - x[3] * x[3];
  }
};

struct Hs40Cost {
  template <class T>
  T operator()(const Eigen::Matrix<T, 4, 1>& x) const {
    return -x[0] * x[1] * x[2] * x[3];
  }
};
struct Hs40Constraint {
  template <class T>
  void operator()(const Eigen::Matrix<T, 4, 1>& x, Eigen::Matrix<T, 3, 1>& g) const {
    g[0] = x[0] * x[0] * x[0] + x[1] * x[1];
    g[1] = x[0] * x[0] * x[3] - x[2];
    g[2] = x[3] * x[3] - x[1];
  }
};

}  // namespace

void add_equality(std::vector<HsProblem>& out) {
  // HS6 (QQR-T1): f = (1 - x1)^2 as an affine least-squares term (hand-written),
  // 10 (x2 - x1^2) = 0 by AutoDiffConstraint.
  out.push_back({"HS6", 6, "QQR-T1: quadratic objective, one quadratic equality",
                 "AffineResidual + AutoDiffConstraint",
                 [] {
                   auto p = make_problem(vec({-1.2, 1.0}));
                   Matrix a(1, 2);
                   a << 1.0, 0.0;
                   p->add_cost(std::make_shared<AffineResidual>("f", a, vec({1.0})));
                   p->add_constraints(
                       ad_constraint<1, 2, Hs6Constraint>("h", zeros<1>(), zeros<1>()));
                   p->finalize();
                   return p;
                 },
                 0.0, vec({1.0, 1.0})});

  // HS7 (GPR-T1): f = ln(1 + x1^2) - x2, (1 + x1^2)^2 + x2^2 = 4; f* = -sqrt(3).
  out.push_back({"HS7", 7, "GPR-T1: general objective, one polynomial equality",
                 "AutoDiffCost + AutoDiffConstraint",
                 [] {
                   auto p = make_problem(vec({2.0, 2.0}));
                   p->add_cost(ad_cost<2, Hs7Cost>("f"));
                   p->add_constraints(
                       ad_constraint<1, 2, Hs7Constraint>("h", fixed<1>({4.0}), fixed<1>({4.0})));
                   p->finalize();
                   return p;
                 },
                 -std::sqrt(3.0), vec({0.0, std::sqrt(3.0)})});

  // HS26 (PPR-T1): degenerate solution (f* = 0 is approached slowly).
  out.push_back({"HS26", 26, "PPR-T1: polynomial objective, one polynomial equality",
                 "AutoDiffCost + AutoDiffConstraint",
                 [] {
                   auto p = make_problem(vec({-2.6, 2.0, 2.0}));
                   p->add_cost(ad_cost<3, Hs26Cost>("f"));
                   p->add_constraints(
                       ad_constraint<1, 3, Hs26Constraint>("h", fixed<1>({3.0}), fixed<1>({3.0})));
                   p->finalize();
                   return p;
                 },
                 0.0, vec({1.0, 1.0, 1.0})});

  // HS27 (PQR-T1): f = 0.01 (x1 - 1)^2 + (x2 - x1^2)^2 as AutoDiffResidual,
  // x1 + x3^2 + 1 = 0; f* = 0.04.
  out.push_back({"HS27", 27, "PQR-T1: polynomial objective, one quadratic equality",
                 "AutoDiffResidual + AutoDiffConstraint",
                 [] {
                   auto p = make_problem(vec({2.0, 2.0, 2.0}));
                   p->add_cost(std::make_shared<nlp::AutoDiffResidual<2, 3, Hs27Residual>>(
                       "f", std::vector<std::string>{"x"}));
                   p->add_constraints(ad_constraint<1, 3, Hs27Constraint>("h", fixed<1>({-1.0}),
                                                                          fixed<1>({-1.0})));
                   p->finalize();
                   return p;
                 },
                 0.04, vec({-1.0, 1.0, 0.0})});

  // HS39 (LPR-T1): linear objective -x1 (a QuadraticCost with H = 0: an empty Hessian
  // pattern), two polynomial equalities.
  out.push_back({"HS39", 39, "LPR-T1: linear objective, two polynomial equalities",
                 "QuadraticCost (H = 0) + AutoDiffConstraint",
                 [] {
                   auto p = make_problem(Vector::Constant(4, 2.0));
                   p->add_cost(std::make_shared<QuadraticCost>("f", Matrix::Zero(4, 4),
                                                               vec({-1.0, 0.0, 0.0, 0.0}), 0.0));
                   p->add_constraints(
                       ad_constraint<2, 4, Hs39Constraint>("h", zeros<2>(), zeros<2>()));
                   p->finalize();
                   return p;
                 },
                 -1.0, vec({1.0, 1.0, 0.0, 0.0})});

  // HS40 (PPR-T1): f = -x1 x2 x3 x4, three polynomial equalities; f* = -1/4.
  out.push_back({"HS40", 40, "PPR-T1: polynomial objective, three polynomial equalities",
                 "AutoDiffCost + AutoDiffConstraint",
                 [] {
                   auto p = make_problem(Vector::Constant(4, 0.8));
                   p->add_cost(ad_cost<4, Hs40Cost>("f"));
                   p->add_constraints(ad_constraint<3, 4, Hs40Constraint>(
                       "h", fixed<3>({1.0, 0.0, 0.0}), fixed<3>({1.0, 0.0, 0.0})));
                   p->finalize();
                   return p;
                 },
                 -0.25,
                 vec({std::pow(2.0, -1.0 / 3.0), std::pow(2.0, -0.5), std::pow(2.0, -11.0 / 12.0),
                      std::pow(2.0, -0.25)})});
}

}  // namespace ppfc::testing::hs::detail
