// The badly scaled Hock-Schittkowski problems HS105-HS110 (variables, terms and
// multipliers spanning several orders of magnitude): HS105, HS106, HS107, HS108, HS110.
#include <array>
#include <cmath>
#include <numbers>
#include <utility>

#include "hs_common.hpp"

namespace ppfc::testing::hs::detail {
namespace {

constexpr double kInf = kInfinity;

// HS105's 235 observations (Hock & Schittkowski 1981, appendix), as runs of equal
// values: (value, count).
constexpr std::array<std::pair<double, int>, 30> kHs105Data = {{
    {95, 1},   {105, 1},  {110, 4},  {115, 4}, {120, 15}, {125, 15}, {130, 15}, {135, 13},
    {140, 21}, {145, 12}, {150, 17}, {155, 4}, {160, 20}, {165, 8},  {170, 17}, {175, 8},
    {180, 6},  {185, 6},  {190, 7},  {195, 4}, {200, 3},  {205, 3},  {210, 8},  {215, 1},
    {220, 6},  {230, 5},  {235, 1},  {240, 7}, {245, 1},  {250, 2},
}};

// HS105: the negative log-likelihood of a mixture of three normal distributions
// (weights x1, x2, 1 - x1 - x2, means x3..x5, deviations x6..x8).
struct Hs105Cost {
  template <class T>
  T operator()(const Eigen::Matrix<T, 8, 1>& x) const {
    using std::exp;
    using std::log;
    const double inv_sqrt_2pi = 1.0 / std::sqrt(2.0 * std::numbers::pi);
    T f = T(0.0);
    for (const auto& [y, count] : kHs105Data) {
      const T a = x[0] / x[5] * exp(-(y - x[2]) * (y - x[2]) / (2.0 * x[5] * x[5]));
      const T b = x[1] / x[6] * exp(-(y - x[3]) * (y - x[3]) / (2.0 * x[6] * x[6]));
      const T c = (1.0 - x[1] - x[0]) / x[7] * exp(-(y - x[4]) * (y - x[4]) / (2.0 * x[7] * x[7]));
      f -= static_cast<double>(count) * log((a + b + c) * inv_sqrt_2pi);
    }
    return f;
  }
};

// HS106's three bilinear rows (a heat exchanger design).
struct Hs106Constraint {
  template <class T>
  void operator()(const Eigen::Matrix<T, 8, 1>& x, Eigen::Matrix<T, 3, 1>& g) const {
    g[0] = x[0] * x[5] - 833.33252 * x[3] - 100.0 * x[0] + 83333.333;
    g[1] = x[1] * x[6] - 1250.0 * x[4] - x[1] * x[3] + 1250.0 * x[3];
    g[2] = x[2] * x[7] - 1250000.0 - x[2] * x[4] + 2500.0 * x[4];
  }
};

// HS107: static power scheduling; x8, x9 are voltage angles.
struct Hs107Cost {
  template <class T>
  T operator()(const Eigen::Matrix<T, 9, 1>& x) const {
    return 3000.0 * x[0] + 1000.0 * x[0] * x[0] * x[0] + 2000.0 * x[1] +
           666.667 * x[1] * x[1] * x[1];
  }
};
struct Hs107Constraint {
  template <class T>
  void operator()(const Eigen::Matrix<T, 9, 1>& x, Eigen::Matrix<T, 6, 1>& h) const {
    using std::cos;
    using std::sin;
    const double c = 48.4 / 50.176 * std::sin(0.25), d = 48.4 / 50.176 * std::cos(0.25);
    const T y1 = sin(x[7]), y2 = cos(x[7]), y3 = sin(x[8]), y4 = cos(x[8]);
    const T y5 = sin(x[7] - x[8]), y6 = cos(x[7] - x[8]);
    const T v55 = x[4] * x[4], v66 = x[5] * x[5], v77 = x[6] * x[6];
    const T v56 = x[4] * x[5], v57 = x[4] * x[6], v67 = x[5] * x[6];
    h[0] = 0.4 - x[0] + 2.0 * c * v55 - v56 * (d * y1 + c * y2) - v57 * (d * y3 + c * y4);
    h[1] = 0.4 - x[1] + 2.0 * c * v66 + v56 * (d * y1 - c * y2) + v67 * (d * y5 - c * y6);
    h[2] = 0.8 + 2.0 * c * v77 + v57 * (d * y3 - c * y4) - v67 * (d * y5 + c * y6);
    h[3] = 0.2 - x[2] + 2.0 * d * v55 + v56 * (c * y1 - d * y2) + v57 * (c * y3 - d * y4);
    h[4] = 0.2 - x[3] + 2.0 * d * v66 - v56 * (c * y1 + d * y2) - v67 * (c * y5 + d * y6);
    h[5] = -0.337 + 2.0 * d * v77 - v57 * (c * y3 + d * y4) + v67 * (c * y5 - d * y6);
  }
};

// HS108: the largest hexagon of diameter 1 (area = -f).
struct Hs108Cost {
  template <class T>
  T operator()(const Eigen::Matrix<T, 9, 1>& x) const {
    return -0.5 *
           (x[0] * x[3] - x[1] * x[2] + x[2] * x[8] - x[4] * x[8] + x[4] * x[7] - x[5] * x[6]);
  }
};
struct Hs108Constraint {
  template <class T>
  void operator()(const Eigen::Matrix<T, 9, 1>& x, Eigen::Matrix<T, 13, 1>& g) const {
    auto sq = [](const T& v) { return v * v; };
    g[0] = 1.0 - sq(x[2]) - sq(x[3]);
    g[1] = 1.0 - sq(x[8]);
    g[2] = 1.0 - sq(x[4]) - sq(x[5]);
    g[3] = 1.0 - sq(x[0]) - sq(x[1] - x[8]);
    g[4] = 1.0 - sq(x[0] - x[4]) - sq(x[1] - x[5]);
    g[5] = 1.0 - sq(x[0] - x[6]) - sq(x[1] - x[7]);
    g[6] = 1.0 - sq(x[2] - x[4]) - sq(x[3] - x[5]);
    g[7] = 1.0 - sq(x[2] - x[6]) - sq(x[3] - x[7]);
    g[8] = 1.0 - sq(x[6]) - sq(x[7] - x[8]);
    g[9] = x[0] * x[3] - x[1] * x[2];
    g[10] = x[2] * x[8];
    g[11] = -x[4] * x[8];
    g[12] = x[4] * x[7] - x[5] * x[6];
  }
};

// HS110: squared logarithms minus the product of ten variables (up to 1e10) to the power
// 0.2.
struct Hs110Cost {
  template <class T>
  T operator()(const Eigen::Matrix<T, 10, 1>& x) const {
    using std::log;
    T sum = T(0.0), prod = T(1.0);
    for (int i = 0; i < 10; ++i) {
      const T a = log(x[i] - 2.0), b = log(10.0 - x[i]);
      sum += a * a + b * b;
      prod *= x[i];
    }
    return sum - power(prod, 0.2);
  }
};

}  // namespace

void add_scaled(std::vector<HsProblem>& out) {
  // HS105 (GLR-P1-1): maximum likelihood, 235 observations; means near 100-250 against
  // weights in (0, 1). f* is Schittkowski's (1987) corrected value; the 1981 book lists
  // 1138.416240, which its own x* does not reach with these data (f(x*) = 1136.67).
  out.push_back(make_entry(
      105, "GLR-P1: log-likelihood objective, one linear inequality, bounds",
      "AutoDiffCost (235 data) + LinearConstraints", 1136.307235,
      [](nlp::CompositeProblem& p) {
        p.add_cost(ad_cost<8, Hs105Cost>("f"));
        p.add_constraints(std::make_shared<LinearConstraints>(
            "g", mat(1, 8, {1, 1, 0, 0, 0, 0, 0, 0}), vec({-kInf}), vec({1.0})));
      },
      vec({0.001, 0.001, 100, 130, 170, 5, 5, 5}), vec({0.499, 0.499, 180, 210, 240, 25, 25, 25}),
      vec({0.1, 0.2, 100, 125, 175, 11.2, 13.2, 15.8})));

  // HS106 (LQR-P1-1): heat exchanger design; variables from 10 to 1e4, row constants to
  // 1.25e6, multipliers from 1e-2 to 1e3. f* as corrected in 1987 (1981: 7049.330923,
  // from a rounded x*).
  out.push_back(make_entry(
      106, "LQR-P1: linear objective, three linear and three bilinear inequalities, bounds",
      "QuadraticCost (linear) + LinearConstraints + AutoDiffConstraint", 7049.248020528,
      [](nlp::CompositeProblem& p) {
        p.add_cost(std::make_shared<QuadraticCost>("f", Matrix::Zero(8, 8),
                                                   vec({1, 1, 1, 0, 0, 0, 0, 0}), 0.0));
        p.add_constraints(std::make_shared<LinearConstraints>(
            "l", mat(3, 8, {0, 0, 0, 0.0025,  0,      0.0025, 0,      0,  //
                            0, 0, 0, -0.0025, 0.0025, 0,      0.0025, 0,  //
                            0, 0, 0, 0,       -0.01,  0,      0,      0.01}),
            Vector::Constant(3, -kInf), Vector::Ones(3)));
        p.add_constraints(ad_constraint<3, 8, Hs106Constraint>("g", zeros<3>(), infinities<3>()));
      },
      vec({100, 1000, 1000, 10, 10, 10, 10, 10}),
      vec({10000, 10000, 10000, 1000, 1000, 1000, 1000, 1000}),
      vec({5000, 5000, 5000, 200, 350, 150, 225, 425})));

  // HS107 (PGR-P1-1): static power scheduling, six trigonometric equalities.
  out.push_back(make_entry(
      107, "PGR-P1: cubic objective, six trigonometric equalities, bounds",
      "AutoDiffCost + AutoDiffConstraint (9 variables)", 5055.011803,
      [](nlp::CompositeProblem& p) {
        p.add_cost(ad_cost<9, Hs107Cost>("f"));
        p.add_constraints(ad_constraint<6, 9, Hs107Constraint>("h", zeros<6>(), zeros<6>()));
      },
      vec({0, 0, -kInf, -kInf, 0.90909, 0.90909, 0.90909, -kInf, -kInf}),
      vec({kInf, kInf, kInf, kInf, 1.0909, 1.0909, 1.0909, kInf, kInf}),
      vec({0.8, 0.8, 0.2, 0.2, 1.0454, 1.0454, 1.0454, 0, 0})));

  // HS108 (QQR-P1-1): the largest hexagon of unit diameter; f* = -sqrt(3) / 2.
  out.push_back(make_entry(
      108, "QQR-P1: bilinear objective, thirteen quadratic inequalities, one bound",
      "AutoDiffCost + AutoDiffConstraint (13 rows)", -0.8660254038,
      [](nlp::CompositeProblem& p) {
        p.add_cost(ad_cost<9, Hs108Cost>("f"));
        p.add_constraints(
            ad_constraint<13, 9, Hs108Constraint>("g", zeros<13>(), infinities<13>()));
      },
      vec({-kInf, -kInf, -kInf, -kInf, -kInf, -kInf, -kInf, -kInf, 0.0}), Vector::Constant(9, kInf),
      Vector::Ones(9)));

  // HS110 (GBR-P1-1): ten variables in (2.001, 9.999).
  out.push_back(make_entry(
      110, "GBR-P1: logarithmic objective, bounds", "AutoDiffCost (log, powers as exp/log)",
      -45.77846971, [](nlp::CompositeProblem& p) { p.add_cost(ad_cost<10, Hs110Cost>("f")); },
      Vector::Constant(10, 2.001), Vector::Constant(10, 9.999), Vector::Constant(10, 9.0)));
}

}  // namespace ppfc::testing::hs::detail
