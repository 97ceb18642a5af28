// The badly scaled Hock-Schittkowski problems HS111-HS119 (HS115 was withdrawn from the
// collection): HS111, HS112, HS113, HS114, HS116, HS117, HS118, HS119.
#include <array>
#include <cmath>

#include "hs_common.hpp"

namespace ppfc::testing::hs::detail {
namespace {

constexpr double kInf = kInfinity;

// HS111 and HS112: the free energies of a chemical equilibrium.
constexpr std::array<double, 10> kGibbs = {-6.089,  -17.164, -34.054, -5.914,  -24.721,
                                           -14.986, -24.100, -10.708, -26.662, -22.179};
// The element balances of HS111 (on exp(x)) and HS112 (on x).
Matrix element_balance() {
  return mat(3, 10, {1, 2, 2, 0, 0, 1, 0, 0, 0, 1,  //
                     0, 0, 0, 1, 2, 1, 1, 0, 0, 0,  //
                     0, 0, 1, 0, 0, 0, 1, 1, 2, 1});
}

struct Hs111Cost {
  template <class T>
  T operator()(const Eigen::Matrix<T, 10, 1>& x) const {
    using std::exp;
    using std::log;
    T sum = T(0.0);
    for (int k = 0; k < 10; ++k) sum += exp(x[k]);
    const T log_sum = log(sum);
    T f = T(0.0);
    for (int j = 0; j < 10; ++j) f += exp(x[j]) * (kGibbs[j] + x[j] - log_sum);
    return f;
  }
};
struct Hs111Constraint {
  template <class T>
  void operator()(const Eigen::Matrix<T, 10, 1>& x, Eigen::Matrix<T, 3, 1>& h) const {
    using std::exp;
    h[0] = exp(x[0]) + 2.0 * exp(x[1]) + 2.0 * exp(x[2]) + exp(x[5]) + exp(x[9]);
    h[1] = exp(x[3]) + 2.0 * exp(x[4]) + exp(x[5]) + exp(x[6]);
    h[2] = exp(x[2]) + exp(x[6]) + exp(x[7]) + 2.0 * exp(x[8]) + exp(x[9]);
  }
};

struct Hs112Cost {
  template <class T>
  T operator()(const Eigen::Matrix<T, 10, 1>& x) const {
    using std::log;
    T sum = T(0.0);
    for (int k = 0; k < 10; ++k) sum += x[k];
    T f = T(0.0);
    for (int j = 0; j < 10; ++j) f += x[j] * (kGibbs[j] + log(x[j] / sum));
    return f;
  }
};

// HS113, Wong's problem 2.
struct Hs113Cost {
  template <class T>
  T operator()(const Eigen::Matrix<T, 10, 1>& x) const {
    auto sq = [](const T& v) { return v * v; };
    return sq(x[0]) + sq(x[1]) + x[0] * x[1] - 14.0 * x[0] - 16.0 * x[1] + sq(x[2] - 10.0) +
           4.0 * sq(x[3] - 5.0) + sq(x[4] - 3.0) + 2.0 * sq(x[5] - 1.0) + 5.0 * sq(x[6]) +
           7.0 * sq(x[7] - 11.0) + 2.0 * sq(x[8] - 10.0) + sq(x[9] - 7.0) + 45.0;
  }
};
struct Hs113Linear {
  template <class T>
  void operator()(const Eigen::Matrix<T, 10, 1>& x, Eigen::Matrix<T, 3, 1>& g) const {
    g[0] = 105.0 - 4.0 * x[0] - 5.0 * x[1] + 3.0 * x[6] - 9.0 * x[7];
    g[1] = -10.0 * x[0] + 8.0 * x[1] + 17.0 * x[6] - 2.0 * x[7];
    g[2] = 8.0 * x[0] - 2.0 * x[1] - 5.0 * x[8] + 2.0 * x[9] + 12.0;
  }
};
struct Hs113Constraint {
  template <class T>
  void operator()(const Eigen::Matrix<T, 10, 1>& x, Eigen::Matrix<T, 5, 1>& g) const {
    auto sq = [](const T& v) { return v * v; };
    g[0] = -3.0 * sq(x[0] - 2.0) - 4.0 * sq(x[1] - 3.0) - 2.0 * sq(x[2]) + 7.0 * x[3] + 120.0;
    g[1] = -5.0 * sq(x[0]) - 8.0 * x[1] - sq(x[2] - 6.0) + 2.0 * x[3] + 40.0;
    g[2] = -0.5 * sq(x[0] - 8.0) - 2.0 * sq(x[1] - 4.0) - 3.0 * sq(x[4]) + x[5] + 30.0;
    g[3] = -sq(x[0]) - 2.0 * sq(x[1] - 2.0) + 2.0 * x[0] * x[1] - 14.0 * x[4] + 6.0 * x[5];
    g[4] = 3.0 * x[0] - 6.0 * x[1] - 12.0 * sq(x[8] - 8.0) + 7.0 * x[9];
  }
};

// HS114, the alkylation process (Bracken & McCormick): flows of 1e3-1e4 against
// coefficients of 1e-3.
struct Hs114Cost {
  template <class T>
  T operator()(const Eigen::Matrix<T, 10, 1>& x) const {
    return 5.04 * x[0] + 0.035 * x[1] + 10.0 * x[2] + 3.36 * x[4] - 0.063 * x[3] * x[6];
  }
};
struct Hs114Constraint {
  template <class T>
  void operator()(const Eigen::Matrix<T, 10, 1>& x, Eigen::Matrix<T, 6, 1>& g) const {
    const double a = 0.99, r = 1.0 / a - a;
    const T c5 = 1.12 * x[0] + 0.13167 * x[0] * x[7] - 0.00667 * x[0] * x[7] * x[7] - a * x[3];
    const T c6 = 57.425 + 1.098 * x[7] - 0.038 * x[7] * x[7] + 0.325 * x[5] - a * x[6];
    g[0] = c5;
    g[1] = c6;
    g[2] = -c5 + r * x[3];
    g[3] = -c6 + r * x[6];
    g[4] = 98000.0 * x[2] / (x[3] * x[8] + 1000.0 * x[2]) - x[5];  // = 0
    g[5] = (x[1] + x[4]) / x[0] - x[7];                            // = 0
  }
};

// HS116, a three-stage membrane separation.
struct Hs116Constraint {
  template <class T>
  void operator()(const Eigen::Matrix<T, 13, 1>& x, Eigen::Matrix<T, 10, 1>& g) const {
    const double a = 0.002, b = 1.262626, c = 1.231059, d = 0.03475, e = 0.975, f = 0.00975;
    g[0] = x[12] - b * x[9] + c * x[2] * x[9];
    g[1] = x[4] - d * x[1] - e * x[1] * x[4] + f * x[1] * x[1];
    g[2] = x[5] - d * x[2] - e * x[2] * x[5] + f * x[2] * x[2];
    g[3] = x[3] - d * x[0] - e * x[0] * x[3] + f * x[0] * x[0];
    g[4] = x[11] - b * x[8] + c * x[1] * x[8];
    g[5] = x[10] - b * x[7] + c * x[0] * x[7];
    g[6] = x[4] * x[6] - x[0] * x[7] - x[3] * x[6] + x[3] * x[7];
    g[7] = 1.0 - a * (x[1] * x[8] + x[4] * x[7] - x[0] * x[7] - x[5] * x[8]) - x[4] - x[5];
    g[8] = x[1] * x[8] - x[2] * x[9] - x[5] * x[8] - 500.0 * x[1] + 500.0 * x[5] + x[1] * x[9];
    g[9] = x[1] - 0.9 - a * (x[1] * x[9] - x[2] * x[9]);
  }
};

// HS117, the dual of Colville's problem 2.
struct Colville2 {
  static constexpr double a[10][5] = {
      {-16, 2, 0, 1, 0},    {0, -2, 0, 0.4, 2}, {-3.5, 0, 2, 0, 0},   {0, -2, 0, -4, -1},
      {0, -9, -2, 1, -2.8}, {2, 0, -4, 0, 0},   {-1, -1, -1, -1, -1}, {-1, -2, -3, -2, -1},
      {1, 2, 3, 4, 5},      {1, 1, 1, 1, 1}};
  static constexpr double b[10] = {-40, -2, -0.25, -4, -4, -1, -40, -60, 5, 1};
  static constexpr double c[5][5] = {{30, -20, -10, 32, -10},
                                     {-20, 39, -6, -31, 32},
                                     {-10, -6, 10, -6, -10},
                                     {32, -31, -6, 39, -20},
                                     {-10, 32, -10, -20, 30}};
  static constexpr double d[5] = {4, 8, 10, 6, 2};
  static constexpr double e[5] = {-15, -27, -36, -18, -12};
};
struct Hs117Cost {
  template <class T>
  T operator()(const Eigen::Matrix<T, 15, 1>& x) const {
    using C = Colville2;
    T f = T(0.0);
    for (int j = 0; j < 10; ++j) f -= C::b[j] * x[j];
    for (int i = 0; i < 5; ++i) {
      for (int j = 0; j < 5; ++j) f += C::c[i][j] * x[10 + i] * x[10 + j];
    }
    for (int j = 0; j < 5; ++j) f += 2.0 * C::d[j] * x[10 + j] * x[10 + j] * x[10 + j];
    return f;
  }
};
struct Hs117Constraint {
  template <class T>
  void operator()(const Eigen::Matrix<T, 15, 1>& x, Eigen::Matrix<T, 5, 1>& g) const {
    using C = Colville2;
    for (int j = 0; j < 5; ++j) {
      T v = 3.0 * C::d[j] * x[10 + j] * x[10 + j] + C::e[j];
      for (int i = 0; i < 5; ++i) v += 2.0 * C::c[i][j] * x[10 + i];
      for (int i = 0; i < 10; ++i) v -= C::a[i][j] * x[i];
      g[j] = v;
    }
  }
};

// HS119, Colville's problem 8: the upper triangle of a 0/1 coupling matrix.
constexpr std::array<std::array<int, 2>, 40> kHs119Pairs = {{
    {1, 1},  {1, 4},  {1, 7},  {1, 8},  {1, 16}, {2, 2},   {2, 3},   {2, 7},   {2, 10},  {3, 3},
    {3, 7},  {3, 9},  {3, 10}, {3, 14}, {4, 4},  {4, 7},   {4, 11},  {4, 15},  {5, 5},   {5, 6},
    {5, 10}, {5, 12}, {5, 16}, {6, 6},  {6, 8},  {6, 15},  {7, 7},   {7, 11},  {7, 13},  {8, 8},
    {8, 10}, {8, 15}, {9, 9},  {9, 12}, {9, 16}, {10, 10}, {10, 14}, {11, 11}, {11, 13}, {12, 12},
}};
constexpr std::array<std::array<int, 2>, 5> kHs119PairsTail = {{
    {12, 14},
    {13, 13},
    {13, 14},
    {14, 14},
    {15, 15},
}};
struct Hs119Cost {
  template <class T>
  T operator()(const Eigen::Matrix<T, 16, 1>& x) const {
    Eigen::Matrix<T, 16, 1> u;
    for (int i = 0; i < 16; ++i) u[i] = x[i] * x[i] + x[i] + 1.0;
    T f = u[15] * u[15];  // (16, 16)
    for (const auto& [i, j] : kHs119Pairs) f += u[i - 1] * u[j - 1];
    for (const auto& [i, j] : kHs119PairsTail) f += u[i - 1] * u[j - 1];
    return f;
  }
};

}  // namespace

void add_scaled_large(std::vector<HsProblem>& out) {
  // HS111 (GGR-P1-3): chemical equilibrium in exp(x); x0 = -2.3.
  out.push_back(make_entry(
      111, "GGR-P1: exponential objective, three exponential equalities, bounds",
      "AutoDiffCost + AutoDiffConstraint (exp)", -47.76109026,
      [](nlp::CompositeProblem& p) {
        p.add_cost(ad_cost<10, Hs111Cost>("f"));
        p.add_constraints(ad_constraint<3, 10, Hs111Constraint>("h", fixed<3>({2.0, 1.0, 1.0}),
                                                                fixed<3>({2.0, 1.0, 1.0})));
      },
      Vector::Constant(10, -100.0), Vector::Constant(10, 100.0), Vector::Constant(10, -2.3)));

  // HS112 (GLR-P1-2): HS111's equilibrium in x = exp(HS111's x), x >= 1e-6, so the same
  // f* (as corrected in 1987; the 1981 book lists -47.707579).
  out.push_back(make_entry(
      112, "GLR-P1: entropy objective, three linear equalities, bounds",
      "AutoDiffCost (log) + LinearConstraints", -47.76109086,
      [](nlp::CompositeProblem& p) {
        p.add_cost(ad_cost<10, Hs112Cost>("f"));
        p.add_constraints(std::make_shared<LinearConstraints>(
            "h", element_balance(), vec({2.0, 1.0, 1.0}), vec({2.0, 1.0, 1.0})));
      },
      Vector::Constant(10, 1e-6), Vector::Constant(10, kInf), Vector::Constant(10, 0.1)));

  // HS113 (QQR-P1-6, Wong 2): three linear and five quadratic inequalities.
  out.push_back(make_entry(
      113, "QQR-P1: quadratic objective, three linear and five quadratic inequalities",
      "AutoDiffCost + AutoDiffConstraint (linear and nonlinear sets)", 24.3062091,
      [](nlp::CompositeProblem& p) {
        p.add_cost(ad_cost<10, Hs113Cost>("f"));
        p.add_constraints(
            ad_constraint<3, 10, Hs113Linear>("l", zeros<3>(), infinities<3>(), {}, true));
        p.add_constraints(ad_constraint<5, 10, Hs113Constraint>("g", zeros<5>(), infinities<5>()));
      },
      Vector::Constant(10, -kInf), Vector::Constant(10, kInf),
      vec({2, 3, 5, 5, 1, 2, 7, 3, 6, 10})));

  // HS114 (QGR-P1-2, alkylation): four linear and four nonlinear inequalities, one
  // linear and two nonlinear equalities; f* = -1768.80696.
  out.push_back(make_entry(
      114, "QGR-P1: bilinear objective, eight inequalities, three equalities, bounds",
      "AutoDiffCost + LinearConstraints + AutoDiffConstraint (mixed rows)", -1768.80696,
      [](nlp::CompositeProblem& p) {
        p.add_cost(ad_cost<10, Hs114Cost>("f"));
        const double a = 0.99, b = 0.9;
        Matrix l = Matrix::Zero(5, 10);
        l(0, 9) = -0.222, l(0, 8) = -b;                  // 35.82 - 0.222 x10 - b x9 >= 0
        l(1, 6) = 3.0, l(1, 9) = -a;                     // -133 + 3 x7 - a x10 >= 0
        l(2, 9) = 0.222, l(2, 8) = 1.0 / b;              // -35.82 + 0.222 x10 + x9 / b >= 0
        l(3, 6) = -3.0, l(3, 9) = 1.0 / a;               // 133 - 3 x7 + x10 / a >= 0
        l(4, 3) = 1.22, l(4, 0) = -1.0, l(4, 4) = -1.0;  // 1.22 x4 - x1 - x5 = 0
        p.add_constraints(std::make_shared<LinearConstraints>(
            "l", l, vec({-35.82, 133.0, 35.82, -133.0, 0.0}), vec({kInf, kInf, kInf, kInf, 0.0})));
        Eigen::Matrix<double, 6, 1> up = infinities<6>();
        up[4] = up[5] = 0.0;
        p.add_constraints(ad_constraint<6, 10, Hs114Constraint>("g", zeros<6>(), up));
      },
      vec({1e-5, 1e-5, 1e-5, 1e-5, 1e-5, 85, 90, 3, 1.2, 145}),
      vec({2000, 16000, 120, 5000, 2000, 93, 95, 12, 4, 162}),
      vec({1745, 12000, 110, 3048, 1974, 89.2, 92.8, 8, 3.6, 145})));

  // HS116 (LQR-P1-5, three-stage membrane separation): variables from 1e-4 to 1e3. f* is
  // the corrected value; the 1981 book's 97.588409 is f at its rounded x*.
  out.push_back(make_entry(
      116, "LQR-P1: linear objective, four linear and ten bilinear inequalities, bounds",
      "QuadraticCost (linear) + LinearConstraints + AutoDiffConstraint", 97.5875096,
      [](nlp::CompositeProblem& p) {
        Vector c = Vector::Zero(13);
        c.tail(3).setOnes();
        p.add_cost(std::make_shared<QuadraticCost>("f", Matrix::Zero(13, 13), c, 0.0));
        Matrix l = Matrix::Zero(4, 13);
        l(0, 2) = 1.0, l(0, 1) = -1.0;         // x3 - x2 >= 0
        l(1, 1) = 1.0, l(1, 0) = -1.0;         // x2 - x1 >= 0
        l(2, 6) = -0.002, l(2, 7) = 0.002;     // 1 - 0.002 x7 + 0.002 x8 >= 0
        l(3, 10) = l(3, 11) = l(3, 12) = 1.0;  // 50 <= x11 + x12 + x13 <= 250
        p.add_constraints(std::make_shared<LinearConstraints>("l", l, vec({0.0, 0.0, -1.0, 50.0}),
                                                              vec({kInf, kInf, kInf, 250.0})));
        p.add_constraints(
            ad_constraint<10, 13, Hs116Constraint>("g", zeros<10>(), infinities<10>()));
      },
      vec({0.1, 0.1, 0.1, 1e-4, 0.1, 0.1, 0.1, 0.1, 500, 0.1, 1, 1e-4, 1e-4}),
      vec({1, 1, 1, 0.1, 0.9, 0.9, 1000, 1000, 1000, 500, 150, 150, 150}),
      vec({0.5, 0.8, 0.9, 0.1, 0.14, 0.5, 489, 80, 650, 450, 150, 150, 150})));

  // HS117 (PQR-P1-2, Colville 2's dual): cubic objective, five quadratic inequalities.
  out.push_back(make_entry(
      117, "PQR-P1: cubic objective, five quadratic inequalities, bounds",
      "AutoDiffCost + AutoDiffConstraint (15 variables)", 32.348679,
      [](nlp::CompositeProblem& p) {
        p.add_cost(ad_cost<15, Hs117Cost>("f"));
        p.add_constraints(ad_constraint<5, 15, Hs117Constraint>("g", zeros<5>(), infinities<5>()));
      },
      Vector::Zero(15), Vector::Constant(15, kInf),
      [] {
        Vector x0 = Vector::Constant(15, 0.001);
        x0[6] = 60.0;
        return x0;
      }()));

  // HS118 (QLR-P1-2): a convex QP, 17 linear inequalities (ramp limits, demands).
  out.push_back(make_entry(
      118, "QLR-P1: convex quadratic objective, 17 linear inequalities, bounds",
      "QuadraticCost + LinearConstraints (15 variables)", 664.8204500,
      [](nlp::CompositeProblem& p) {
        Matrix h = Matrix::Zero(15, 15);
        Vector c(15);
        for (int k = 0; k < 5; ++k) {
          h(3 * k, 3 * k) = 2e-4, h(3 * k + 1, 3 * k + 1) = 2e-4, h(3 * k + 2, 3 * k + 2) = 3e-4;
          c[3 * k] = 2.3, c[3 * k + 1] = 1.7, c[3 * k + 2] = 2.2;
        }
        p.add_cost(std::make_shared<QuadraticCost>("f", h, c, 0.0));
        Matrix a = Matrix::Zero(17, 15);
        Vector lo(17), up(17);
        for (int j = 0; j < 4; ++j) {  // ramps x_{3(j+1)+i} - x_{3j+i}
          for (int i = 0; i < 3; ++i) {
            a(3 * j + i, 3 * (j + 1) + i) = 1.0;
            a(3 * j + i, 3 * j + i) = -1.0;
            lo[3 * j + i] = -7.0;
            up[3 * j + i] = i == 1 ? 7.0 : 6.0;
          }
        }
        const double demand[5] = {60, 50, 70, 85, 100};
        for (int k = 0; k < 5; ++k) {
          a.block(12 + k, 3 * k, 1, 3).setOnes();
          lo[12 + k] = demand[k];
          up[12 + k] = kInf;
        }
        p.add_constraints(std::make_shared<LinearConstraints>("g", a, lo, up));
      },
      vec({8, 43, 3, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}),
      vec({21, 57, 16, 90, 120, 60, 90, 120, 60, 90, 120, 60, 90, 120, 60}),
      vec({20, 55, 15, 20, 60, 20, 20, 60, 20, 20, 60, 20, 20, 60, 20})));

  // HS119 (PLR-P1-1, Colville 8): quartic objective, eight linear equalities; x0 = 10 is
  // outside the box [0, 5].
  out.push_back(make_entry(
      119, "PLR-P1: quartic objective, eight linear equalities, bounds",
      "AutoDiffCost (16 variables) + LinearConstraints", 244.899698,
      [](nlp::CompositeProblem& p) {
        p.add_cost(ad_cost<16, Hs119Cost>("f"));
        Matrix b = mat(8, 8, {0.22,  0.20,  0.19,  0.25,  0.15,  0.11,  0.12,  0.13,   //
                              -1.46, 0,     -1.30, 1.82,  -1.15, 0,     0.80,  0,      //
                              1.29,  -0.89, 0,     0,     -1.16, -0.96, 0,     -0.49,  //
                              -1.10, -1.06, 0.95,  -0.54, 0,     -1.78, -0.41, 0,      //
                              0,     0,     0,     -1.43, 1.51,  0.59,  -0.33, -0.43,  //
                              0,     -1.72, -0.33, 0,     1.62,  1.24,  0.21,  -0.26,  //
                              1.12,  0,     0,     0.31,  0,     0,     1.12,  0,      //
                              0,     0.45,  0.26,  -1.10, 0.58,  0,     -1.03, 0.10});
        Matrix a(8, 16);
        a << b, Matrix::Identity(8, 8);
        a(6, 8) = -0.36;
        const Vector rhs = vec({2.5, 1.1, -3.1, -3.5, 1.3, 2.1, 2.3, -1.5});
        p.add_constraints(std::make_shared<LinearConstraints>("h", a, rhs, rhs));
      },
      Vector::Zero(16), Vector::Constant(16, 5.0), Vector::Constant(16, 10.0)));
}

}  // namespace ppfc::testing::hs::detail
