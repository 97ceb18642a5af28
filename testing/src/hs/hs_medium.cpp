// Hock-Schittkowski problems in four to eight variables: HS41, HS42, HS53, HS60, HS61,
// HS63, HS64, HS66, HS72, HS77, HS79, HS83, HS93, HS104. HS64, HS72 and HS83 are badly
// scaled (variables or constraint coefficients spanning several orders of magnitude).
#include <cmath>

#include "hs_common.hpp"

namespace ppfc::testing::hs::detail {
namespace {

constexpr double kInf = kInfinity;

struct Hs41Cost {
  template <class T>
  T operator()(const Eigen::Matrix<T, 4, 1>& x) const {
    return 2.0 - x[0] * x[1] * x[2];
  }
};

struct Hs42Constraint {
  template <class T>
  void operator()(const Eigen::Matrix<T, 4, 1>& x, Eigen::Matrix<T, 1, 1>& g) const {
    g[0] = x[2] * x[2] + x[3] * x[3];
  }
};

struct Hs60Cost {
  template <class T>
  T operator()(const Eigen::Matrix<T, 3, 1>& x) const {
    const T a = x[0] - 1.0, b = x[0] - x[1], c = x[1] - x[2];
    return a * a + b * b + c * c * c * c;
  }
};
struct Hs60Constraint {
  template <class T>
  void operator()(const Eigen::Matrix<T, 3, 1>& x, Eigen::Matrix<T, 1, 1>& g) const {
    const T x3s = x[2] * x[2];
    g[0] = x[0] * (1.0 + x[1] * x[1]) + x3s * x3s;
  }
};

struct Hs61Constraint {
  template <class T>
  void operator()(const Eigen::Matrix<T, 3, 1>& x, Eigen::Matrix<T, 2, 1>& g) const {
    g[0] = 3.0 * x[0] - 2.0 * x[1] * x[1];
    g[1] = 4.0 * x[0] - x[2] * x[2];
  }
};

struct Hs63Cost {
  template <class T>
  T operator()(const Eigen::Matrix<T, 3, 1>& x) const {
    return 1000.0 - x[0] * x[0] - 2.0 * x[1] * x[1] - x[2] * x[2] - x[0] * x[1] - x[0] * x[2];
  }
};
struct SquaredNorm3 {
  template <class T>
  void operator()(const Eigen::Matrix<T, 3, 1>& x, Eigen::Matrix<T, 1, 1>& g) const {
    g[0] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
  }
};

struct Hs64Cost {
  template <class T>
  T operator()(const Eigen::Matrix<T, 3, 1>& x) const {
    return 5.0 * x[0] + 50000.0 / x[0] + 20.0 * x[1] + 72000.0 / x[1] + 10.0 * x[2] +
           144000.0 / x[2];
  }
};
struct Hs64Constraint {
  template <class T>
  void operator()(const Eigen::Matrix<T, 3, 1>& x, Eigen::Matrix<T, 1, 1>& g) const {
    g[0] = 1.0 - 4.0 / x[0] - 32.0 / x[1] - 120.0 / x[2];
  }
};

struct ExpChain {
  template <class T>
  void operator()(const Eigen::Matrix<T, 3, 1>& x, Eigen::Matrix<T, 2, 1>& g) const {
    using std::exp;
    g[0] = x[1] - exp(x[0]);
    g[1] = x[2] - exp(x[1]);
  }
};

struct Hs72Constraint {
  template <class T>
  void operator()(const Eigen::Matrix<T, 4, 1>& x, Eigen::Matrix<T, 2, 1>& g) const {
    g[0] = 0.0401 - 4.0 / x[0] - 2.25 / x[1] - 1.0 / x[2] - 0.25 / x[3];
    g[1] = 0.010085 - 0.16 / x[0] - 0.36 / x[1] - 0.64 / x[2] - 0.64 / x[3];
  }
};

struct Hs77Cost {
  template <class T>
  T operator()(const Eigen::Matrix<T, 5, 1>& x) const {
    const T a = x[0] - 1.0, b = x[0] - x[1], c = x[2] - 1.0, d = x[3] - 1.0, e = x[4] - 1.0;
    const T d2 = d * d, e2 = e * e;
    return a * a + b * b + c * c + d2 * d2 + e2 * e2 * e2;
  }
};
struct Hs77Constraint {
  template <class T>
  void operator()(const Eigen::Matrix<T, 5, 1>& x, Eigen::Matrix<T, 2, 1>& g) const {
    using std::sin;
    const T x3s = x[2] * x[2];
    g[0] = x[0] * x[0] * x[3] + sin(x[3] - x[4]) - 2.0 * std::sqrt(2.0);
    g[1] = x[1] + x3s * x3s * x[3] * x[3] - 8.0 - std::sqrt(2.0);
  }
};

struct Hs79Cost {
  template <class T>
  T operator()(const Eigen::Matrix<T, 5, 1>& x) const {
    const T a = x[0] - 1.0, b = x[0] - x[1], c = x[1] - x[2], d = x[2] - x[3], e = x[3] - x[4];
    const T d2 = d * d, e2 = e * e;
    return a * a + b * b + c * c + d2 * d2 + e2 * e2;
  }
};
struct Hs79Constraint {
  template <class T>
  void operator()(const Eigen::Matrix<T, 5, 1>& x, Eigen::Matrix<T, 3, 1>& g) const {
    const double r2 = std::sqrt(2.0);
    g[0] = x[0] + x[1] * x[1] + x[2] * x[2] * x[2] - 2.0 - 3.0 * r2;
    g[1] = x[1] - x[2] * x[2] + x[3] + 2.0 - 2.0 * r2;
    g[2] = x[0] * x[4] - 2.0;
  }
};

// HS83, Colville's problem 3.
struct Hs83Cost {
  template <class T>
  T operator()(const Eigen::Matrix<T, 5, 1>& x) const {
    return 5.3578547 * x[2] * x[2] + 0.8356891 * x[0] * x[4] + 37.293239 * x[0] - 40792.141;
  }
};
struct Hs83Constraint {
  template <class T>
  void operator()(const Eigen::Matrix<T, 5, 1>& x, Eigen::Matrix<T, 3, 1>& g) const {
    g[0] = 85.334407 + 0.0056858 * x[1] * x[4] + 0.0006262 * x[0] * x[3] - 0.0022053 * x[2] * x[4];
    g[1] = 80.51249 + 0.0071317 * x[1] * x[4] + 0.0029955 * x[0] * x[1] + 0.0021813 * x[2] * x[2];
    g[2] = 9.300961 + 0.0047026 * x[2] * x[4] + 0.0012547 * x[0] * x[2] + 0.0019085 * x[2] * x[3];
  }
};

// HS93, a transformer design.
struct Hs93Cost {
  template <class T>
  T operator()(const Eigen::Matrix<T, 6, 1>& x) const {
    const T s = x[0] + x[1] + x[2], t = x[0] + 1.57 * x[1] + x[3];
    return 0.0204 * x[0] * x[3] * s + 0.0187 * x[1] * x[2] * t +
           0.0607 * x[0] * x[3] * x[4] * x[4] * s + 0.0437 * x[1] * x[2] * x[5] * x[5] * t;
  }
};
struct Hs93Constraint {
  template <class T>
  void operator()(const Eigen::Matrix<T, 6, 1>& x, Eigen::Matrix<T, 2, 1>& g) const {
    const T s = x[0] + x[1] + x[2], t = x[0] + 1.57 * x[1] + x[3];
    g[0] = 0.001 * x[0] * x[1] * x[2] * x[3] * x[4] * x[5] - 2.07;
    g[1] = 1.0 - 0.00062 * x[0] * x[3] * x[4] * x[4] * s - 0.00058 * x[1] * x[2] * x[5] * x[5] * t;
  }
};

// HS104, a reactor design (signomial).
struct Hs104Cost {
  template <class T>
  T operator()(const Eigen::Matrix<T, 8, 1>& x) const {
    return 0.4 * power(x[0], 0.67) * power(x[6], -0.67) +
           0.4 * power(x[1], 0.67) * power(x[7], -0.67) + 10.0 - x[0] - x[1];
  }
};
struct Hs104Constraint {
  template <class T>
  void operator()(const Eigen::Matrix<T, 8, 1>& x, Eigen::Matrix<T, 5, 1>& g) const {
    g[0] = 1.0 - 0.0588 * x[4] * x[6] - 0.1 * x[0];
    g[1] = 1.0 - 0.0588 * x[5] * x[7] - 0.1 * x[0] - 0.1 * x[1];
    g[2] = 1.0 - 4.0 * x[2] / x[4] - 2.0 / (power(x[2], 0.71) * x[4]) -
           0.0588 * x[6] / power(x[2], 1.3);
    g[3] = 1.0 - 4.0 * x[3] / x[5] - 2.0 / (power(x[3], 0.71) * x[5]) -
           0.0588 * x[7] / power(x[3], 1.3);
    g[4] = Hs104Cost{}(x);  // the objective itself is bounded: 0.1 <= f <= 4.2
  }
};

}  // namespace

void add_medium(std::vector<HsProblem>& out) {
  const double r2 = std::sqrt(2.0);

  // HS41 (PLR-T1-1): one linear equality, bounds violated by x0; f* = 52/27.
  out.push_back(make_entry(
      41, "PLR-T1: cubic objective, one linear equality, bounds",
      "AutoDiffCost + LinearConstraints", 52.0 / 27.0,
      [](nlp::CompositeProblem& p) {
        p.add_cost(ad_cost<4, Hs41Cost>("f"));
        p.add_constraints(std::make_shared<LinearConstraints>("h", mat(1, 4, {1.0, 2.0, 2.0, -1.0}),
                                                              vec({0.0}), vec({0.0})));
      },
      Vector::Zero(4), vec({1.0, 1.0, 1.0, 2.0}), Vector::Constant(4, 2.0),
      vec({2.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0, 2.0})));

  // HS42 (QQR-T1-2): a linear and a quadratic equality; f* = 28 - 10 sqrt 2.
  out.push_back(make_entry(
      42, "QQR-T1: quadratic objective, one linear and one quadratic equality",
      "AffineResidual + LinearConstraints + AutoDiffConstraint", 28.0 - 10.0 * r2,
      [](nlp::CompositeProblem& p) {
        p.add_cost(std::make_shared<AffineResidual>("f", Matrix::Identity(4, 4),
                                                    vec({1.0, 2.0, 3.0, 4.0})));
        p.add_constraints(std::make_shared<LinearConstraints>("l", mat(1, 4, {1.0, 0.0, 0.0, 0.0}),
                                                              vec({2.0}), vec({2.0})));
        p.add_constraints(
            ad_constraint<1, 4, Hs42Constraint>("h", fixed<1>({2.0}), fixed<1>({2.0})));
      },
      Vector::Constant(4, -kInf), Vector::Constant(4, kInf), Vector::Ones(4),
      vec({2.0, 2.0, 0.6 * r2, 0.8 * r2})));

  // HS53 (QLR-T1-1): HS52's objective and constraints with bounds; f* = 176/43.
  out.push_back(make_entry(
      53, "QLR-T1: quadratic objective, three linear equalities, bounds",
      "AffineResidual + LinearConstraints", 176.0 / 43.0,
      [](nlp::CompositeProblem& p) {
        p.add_cost(std::make_shared<AffineResidual>(
            "f", mat(4, 5, {1, -1, 0, 0, 0, 0, 1, 1, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 1}),
            vec({0.0, 2.0, 1.0, 1.0})));
        p.add_constraints(std::make_shared<LinearConstraints>(
            "h", mat(3, 5, {1, 3, 0, 0, 0, 0, 0, 1, 1, -2, 0, 1, 0, 0, -1}), Vector::Zero(3),
            Vector::Zero(3)));
      },
      Vector::Constant(5, -10.0), Vector::Constant(5, 10.0), Vector::Constant(5, 2.0),
      Vector(vec({-33.0, 11.0, 27.0, -5.0, 11.0}) / 43.0)));

  // HS60 (PPR-T1-6): one polynomial equality, bounds.
  out.push_back(make_entry(
      60, "PPR-T1: polynomial objective, one polynomial equality, bounds",
      "AutoDiffCost + AutoDiffConstraint", 0.0325682002513,
      [r2](nlp::CompositeProblem& p) {
        p.add_cost(ad_cost<3, Hs60Cost>("f"));
        const double c = 4.0 + 3.0 * r2;
        p.add_constraints(ad_constraint<1, 3, Hs60Constraint>("h", fixed<1>({c}), fixed<1>({c})));
      },
      Vector::Constant(3, -10.0), Vector::Constant(3, 10.0), Vector::Constant(3, 2.0)));

  // HS61 (QQR-T1-2): two quadratic equalities.
  out.push_back(make_entry(
      61, "QQR-T1: quadratic objective, two quadratic equalities",
      "QuadraticCost + AutoDiffConstraint", -143.6461422,
      [](nlp::CompositeProblem& p) {
        p.add_cost(std::make_shared<QuadraticCost>(
            "f", mat(3, 3, {8.0, 0.0, 0.0, 0.0, 4.0, 0.0, 0.0, 0.0, 4.0}),
            vec({-33.0, 16.0, -24.0}), 0.0));
        p.add_constraints(
            ad_constraint<2, 3, Hs61Constraint>("h", fixed<2>({7.0, 11.0}), fixed<2>({7.0, 11.0})));
      },
      Vector::Constant(3, -kInf), Vector::Constant(3, kInf), Vector::Zero(3)));

  // HS63 (QQR-T1-4): a linear and a quadratic equality, x >= 0.
  out.push_back(make_entry(
      63, "QQR-T1: quadratic objective, one linear and one quadratic equality, bounds",
      "AutoDiffCost + LinearConstraints + AutoDiffConstraint", 961.7151721,
      [](nlp::CompositeProblem& p) {
        p.add_cost(ad_cost<3, Hs63Cost>("f"));
        p.add_constraints(std::make_shared<LinearConstraints>("l", mat(1, 3, {8.0, 14.0, 7.0}),
                                                              vec({56.0}), vec({56.0})));
        p.add_constraints(
            ad_constraint<1, 3, SquaredNorm3>("h", fixed<1>({25.0}), fixed<1>({25.0})));
      },
      Vector::Zero(3), Vector::Constant(3, kInf), Vector::Constant(3, 2.0)));

  // HS64 (PPR-T1-7): terms from 5 x to 144000 / x; x0 is infeasible.
  out.push_back(make_entry(
      64, "PPR-T1: badly scaled signomial objective, one signomial inequality, bounds",
      "AutoDiffCost + AutoDiffConstraint", 6299.842428,
      [](nlp::CompositeProblem& p) {
        p.add_cost(ad_cost<3, Hs64Cost>("f"));
        p.add_constraints(ad_constraint<1, 3, Hs64Constraint>("g", zeros<1>(), infinities<1>()));
      },
      Vector::Constant(3, 1e-5), Vector::Constant(3, kInf), Vector::Ones(3)));

  // HS66 (LGR-T1-1): HS34's exponential chain with another linear objective.
  out.push_back(make_entry(
      66, "LGR-T1: linear objective, two exponential inequalities, bounds",
      "QuadraticCost (linear) + AutoDiffConstraint", 0.5181632741,
      [](nlp::CompositeProblem& p) {
        p.add_cost(
            std::make_shared<QuadraticCost>("f", Matrix::Zero(3, 3), vec({-0.8, 0.0, 0.2}), 0.0));
        p.add_constraints(ad_constraint<2, 3, ExpChain>("g", zeros<2>(), infinities<2>()));
      },
      Vector::Zero(3), vec({100.0, 100.0, 10.0}), vec({0.0, 1.05, 2.9}),
      vec({0.1841264879, 1.202167873, 3.327322322})));

  // HS72 (LPR-T1-1): bounds up to 4e5, constraint coefficients down to 1e-2.
  out.push_back(make_entry(
      72, "LPR-T1: linear objective, two badly scaled signomial inequalities, bounds",
      "QuadraticCost (linear) + AutoDiffConstraint", 727.67937,
      [](nlp::CompositeProblem& p) {
        p.add_cost(std::make_shared<QuadraticCost>("f", Matrix::Zero(4, 4), Vector::Ones(4), 1.0));
        p.add_constraints(ad_constraint<2, 4, Hs72Constraint>("g", zeros<2>(), infinities<2>()));
      },
      Vector::Constant(4, 0.001), vec({4e5, 3e5, 2e5, 1e5}), Vector::Ones(4)));

  // HS77 (PGR-T1-2): two trigonometric/polynomial equalities.
  out.push_back(make_entry(
      77, "PGR-T1: polynomial objective, two nonlinear equalities",
      "AutoDiffCost + AutoDiffConstraint", 0.24150513,
      [](nlp::CompositeProblem& p) {
        p.add_cost(ad_cost<5, Hs77Cost>("f"));
        p.add_constraints(ad_constraint<2, 5, Hs77Constraint>("h", zeros<2>(), zeros<2>()));
      },
      Vector::Constant(5, -kInf), Vector::Constant(5, kInf), Vector::Constant(5, 2.0)));

  // HS79 (PPR-T1-4): three polynomial equalities.
  out.push_back(make_entry(
      79, "PPR-T1: polynomial objective, three polynomial equalities",
      "AutoDiffCost + AutoDiffConstraint", 0.0787768209,
      [](nlp::CompositeProblem& p) {
        p.add_cost(ad_cost<5, Hs79Cost>("f"));
        p.add_constraints(ad_constraint<3, 5, Hs79Constraint>("h", zeros<3>(), zeros<3>()));
      },
      Vector::Constant(5, -kInf), Vector::Constant(5, kInf), Vector::Constant(5, 2.0)));

  // HS83 (QQR-T1-5, Colville 3): constraint coefficients of 1e-3 against a constant 4e4.
  out.push_back(make_entry(
      83, "QQR-T1: quadratic objective, three two-sided quadratic inequalities, bounds",
      "AutoDiffCost + AutoDiffConstraint (two-sided rows)", -30665.53867,
      [](nlp::CompositeProblem& p) {
        p.add_cost(ad_cost<5, Hs83Cost>("f"));
        p.add_constraints(ad_constraint<3, 5, Hs83Constraint>("g", fixed<3>({0.0, 90.0, 20.0}),
                                                              fixed<3>({92.0, 110.0, 25.0})));
      },
      vec({78.0, 33.0, 27.0, 27.0, 27.0}), vec({102.0, 45.0, 45.0, 45.0, 45.0}),
      vec({78.0, 33.0, 27.0, 27.0, 27.0})));

  // HS93 (PPR-T1-5): a transformer design.
  out.push_back(make_entry(
      93, "PPR-T1: polynomial objective, two polynomial inequalities, bounds",
      "AutoDiffCost + AutoDiffConstraint", 135.075961,
      [](nlp::CompositeProblem& p) {
        p.add_cost(ad_cost<6, Hs93Cost>("f"));
        p.add_constraints(ad_constraint<2, 6, Hs93Constraint>("g", zeros<2>(), infinities<2>()));
      },
      Vector::Zero(6), Vector::Constant(6, kInf), vec({5.54, 4.4, 12.02, 11.82, 0.702, 0.852})));

  // HS104 (PPR-T1-8): a reactor design; the objective is also a bounded row.
  out.push_back(make_entry(
      104, "PPR-T1: signomial objective, five signomial inequalities, bounds",
      "AutoDiffCost + AutoDiffConstraint (powers as exp/log)", 3.9511634396,
      [](nlp::CompositeProblem& p) {
        p.add_cost(ad_cost<8, Hs104Cost>("f"));
        Eigen::Matrix<double, 5, 1> lo = zeros<5>(), up = infinities<5>();
        lo[4] = 0.1;
        up[4] = 4.2;
        p.add_constraints(ad_constraint<5, 8, Hs104Constraint>("g", lo, up));
      },
      Vector::Constant(8, 0.1), Vector::Constant(8, 10.0),
      vec({6.0, 3.0, 0.4, 0.2, 6.0, 6.0, 1.0, 0.5})));
}

}  // namespace ppfc::testing::hs::detail
