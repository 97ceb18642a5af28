// Hock-Schittkowski problems in two and three variables with nonlinear inequalities:
// HS15, HS18, HS19, HS23, HS29, HS31, HS33, HS34.
#include <cmath>

#include "hs_common.hpp"

namespace ppfc::testing::hs::detail {
namespace {

constexpr double kInf = kInfinity;

struct Rosenbrock {
  template <class T>
  T operator()(const Eigen::Matrix<T, 2, 1>& x) const {
    const T a = x[1] - x[0] * x[0], b = 1.0 - x[0];
    return 100.0 * a * a + b * b;
  }
};
struct Hs15Constraint {
  template <class T>
  void operator()(const Eigen::Matrix<T, 2, 1>& x, Eigen::Matrix<T, 2, 1>& g) const {
    g[0] = x[0] * x[1] - 1.0;
    g[1] = x[0] + x[1] * x[1];
  }
};

struct Hs18Cost {
  template <class T>
  T operator()(const Eigen::Matrix<T, 2, 1>& x) const {
    return 0.01 * x[0] * x[0] + x[1] * x[1];
  }
};
struct Hs18Constraint {
  template <class T>
  void operator()(const Eigen::Matrix<T, 2, 1>& x, Eigen::Matrix<T, 2, 1>& g) const {
    g[0] = x[0] * x[1] - 25.0;
    g[1] = x[0] * x[0] + x[1] * x[1] - 25.0;
  }
};

struct Hs19Cost {
  template <class T>
  T operator()(const Eigen::Matrix<T, 2, 1>& x) const {
    const T a = x[0] - 10.0, b = x[1] - 20.0;
    return a * a * a + b * b * b;
  }
};
struct Hs19Constraint {
  template <class T>
  void operator()(const Eigen::Matrix<T, 2, 1>& x, Eigen::Matrix<T, 2, 1>& g) const {
    const T a = x[0] - 5.0, b = x[1] - 5.0, c = x[0] - 6.0;
    g[0] = a * a + b * b - 100.0;
    g[1] = 82.81 - b * b - c * c;
  }
};

struct Hs23Constraint {
  template <class T>
  void operator()(const Eigen::Matrix<T, 2, 1>& x, Eigen::Matrix<T, 4, 1>& g) const {
    g[0] = x[0] * x[0] + x[1] * x[1] - 1.0;
    g[1] = 9.0 * x[0] * x[0] + x[1] * x[1] - 9.0;
    g[2] = x[0] * x[0] - x[1];
    g[3] = x[1] * x[1] - x[0];
  }
};

struct Hs29Cost {
  template <class T>
  T operator()(const Eigen::Matrix<T, 3, 1>& x) const {
    return -x[0] * x[1] * x[2];
  }
};
struct Hs29Constraint {
  template <class T>
  void operator()(const Eigen::Matrix<T, 3, 1>& x, Eigen::Matrix<T, 1, 1>& g) const {
    g[0] = 48.0 - x[0] * x[0] - 2.0 * x[1] * x[1] - 4.0 * x[2] * x[2];
  }
};

struct Hs31Constraint {
  template <class T>
  void operator()(const Eigen::Matrix<T, 3, 1>& x, Eigen::Matrix<T, 1, 1>& g) const {
    g[0] = x[0] * x[1] - 1.0;
  }
};

struct Hs33Cost {
  template <class T>
  T operator()(const Eigen::Matrix<T, 3, 1>& x) const {
    return (x[0] - 1.0) * (x[0] - 2.0) * (x[0] - 3.0) + x[2];
  }
};
struct Hs33Constraint {
  template <class T>
  void operator()(const Eigen::Matrix<T, 3, 1>& x, Eigen::Matrix<T, 2, 1>& g) const {
    g[0] = x[2] * x[2] - x[1] * x[1] - x[0] * x[0];
    g[1] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] - 4.0;
  }
};

// HS34 and HS66 share x2 >= exp(x1), x3 >= exp(x2).
struct ExpChain {
  template <class T>
  void operator()(const Eigen::Matrix<T, 3, 1>& x, Eigen::Matrix<T, 2, 1>& g) const {
    using std::exp;
    g[0] = x[1] - exp(x[0]);
    g[1] = x[2] - exp(x[1]);
  }
};

}  // namespace

void add_small(std::vector<HsProblem>& out) {
  // HS15 (PQR-T1-1): Rosenbrock's function, two quadratic inequalities, x1 <= 1/2.
  out.push_back(make_entry(
      15, "PQR-T1: Rosenbrock's function, two quadratic inequalities, one bound",
      "AutoDiffCost + AutoDiffConstraint", 306.5,
      [](nlp::CompositeProblem& p) {
        p.add_cost(ad_cost<2, Rosenbrock>("f"));
        p.add_constraints(ad_constraint<2, 2, Hs15Constraint>("g", zeros<2>(), infinities<2>()));
      },
      vec({-kInf, -kInf}), vec({0.5, kInf}), vec({-2.0, 1.0}), vec({0.5, 2.0})));

  // HS18 (QQR-T1-4): x* = (sqrt 250, sqrt 2.5), f* = 5.
  out.push_back(make_entry(
      18, "QQR-T1: quadratic objective, two quadratic inequalities, bounds",
      "AutoDiffCost + AutoDiffConstraint", 5.0,
      [](nlp::CompositeProblem& p) {
        p.add_cost(ad_cost<2, Hs18Cost>("f"));
        p.add_constraints(ad_constraint<2, 2, Hs18Constraint>("g", zeros<2>(), infinities<2>()));
      },
      vec({2.0, 0.0}), vec({50.0, 50.0}), vec({2.0, 2.0}),
      vec({std::sqrt(250.0), std::sqrt(2.5)})));

  // HS19 (PQR-T1-5): cubic objective between two circles.
  out.push_back(make_entry(
      19, "PQR-T1: cubic objective, two quadratic inequalities, bounds",
      "AutoDiffCost + AutoDiffConstraint", -6961.81381,
      [](nlp::CompositeProblem& p) {
        p.add_cost(ad_cost<2, Hs19Cost>("f"));
        p.add_constraints(ad_constraint<2, 2, Hs19Constraint>("g", zeros<2>(), infinities<2>()));
      },
      vec({13.0, 0.0}), vec({100.0, 100.0}), vec({20.1, 5.84}), vec({14.095, 0.84296079})));

  // HS23 (QQR-T1-9): one linear and four quadratic inequalities in two sets; f* = 2.
  out.push_back(make_entry(
      23, "QQR-T1: quadratic objective, one linear and four quadratic inequalities, bounds",
      "QuadraticCost + LinearConstraints + AutoDiffConstraint", 2.0,
      [](nlp::CompositeProblem& p) {
        p.add_cost(std::make_shared<QuadraticCost>("f", 2.0 * Matrix::Identity(2, 2),
                                                   Vector::Zero(2), 0.0));
        p.add_constraints(std::make_shared<LinearConstraints>("l", mat(1, 2, {1.0, 1.0}),
                                                              vec({1.0}), vec({kInf})));
        p.add_constraints(ad_constraint<4, 2, Hs23Constraint>("g", zeros<4>(), infinities<4>()));
      },
      Vector::Constant(2, -50.0), Vector::Constant(2, 50.0), vec({3.0, 1.0}), vec({1.0, 1.0})));

  // HS29 (PQR-T1-5): the largest box in an ellipsoid; f* = -16 sqrt 2.
  out.push_back(make_entry(
      29, "PQR-T1: cubic objective, one quadratic inequality", "AutoDiffCost + AutoDiffConstraint",
      -16.0 * std::sqrt(2.0),
      [](nlp::CompositeProblem& p) {
        p.add_cost(ad_cost<3, Hs29Cost>("f"));
        p.add_constraints(ad_constraint<1, 3, Hs29Constraint>("g", zeros<1>(), infinities<1>()));
      },
      Vector::Constant(3, -kInf), Vector::Constant(3, kInf), Vector::Ones(3),
      vec({4.0, 2.0 * std::sqrt(2.0), 2.0})));

  // HS31 (QQR-T1-7): f* = 6 at (1/sqrt 3, sqrt 3, 0).
  out.push_back(make_entry(
      31, "QQR-T1: quadratic objective, one quadratic inequality, bounds",
      "QuadraticCost + AutoDiffConstraint", 6.0,
      [](nlp::CompositeProblem& p) {
        p.add_cost(std::make_shared<QuadraticCost>(
            "f", mat(3, 3, {18.0, 0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 18.0}), Vector::Zero(3), 0.0));
        p.add_constraints(ad_constraint<1, 3, Hs31Constraint>("g", zeros<1>(), infinities<1>()));
      },
      vec({-10.0, 1.0, -10.0}), vec({10.0, 10.0, 1.0}), Vector::Ones(3),
      vec({1.0 / std::sqrt(3.0), std::sqrt(3.0), 0.0})));

  // HS33 (PQR-T1-8): f* = sqrt 2 - 6 at (0, sqrt 2, sqrt 2).
  out.push_back(make_entry(
      33, "PQR-T1: cubic objective, two quadratic inequalities, bounds",
      "AutoDiffCost + AutoDiffConstraint", std::sqrt(2.0) - 6.0,
      [](nlp::CompositeProblem& p) {
        p.add_cost(ad_cost<3, Hs33Cost>("f"));
        p.add_constraints(ad_constraint<2, 3, Hs33Constraint>("g", zeros<2>(), infinities<2>()));
      },
      Vector::Zero(3), vec({kInf, kInf, 5.0}), vec({0.0, 0.0, 3.0}),
      vec({0.0, std::sqrt(2.0), std::sqrt(2.0)})));

  // HS34 (LGR-T1-1): maximise x1 under x2 >= e^x1, x3 >= e^x2, x3 <= 10; f* = -ln ln 10.
  out.push_back(make_entry(
      34, "LGR-T1: linear objective, two exponential inequalities, bounds",
      "QuadraticCost (linear) + AutoDiffConstraint", -std::log(std::log(10.0)),
      [](nlp::CompositeProblem& p) {
        p.add_cost(
            std::make_shared<QuadraticCost>("f", Matrix::Zero(3, 3), vec({-1.0, 0.0, 0.0}), 0.0));
        p.add_constraints(ad_constraint<2, 3, ExpChain>("g", zeros<2>(), infinities<2>()));
      },
      Vector::Zero(3), vec({100.0, 100.0, 10.0}), vec({0.0, 1.05, 2.9}),
      vec({std::log(std::log(10.0)), std::log(10.0), 10.0})));
}

}  // namespace ppfc::testing::hs::detail
