// HS models in eight to sixteen variables (several badly scaled), in the modelling layer.
#include <array>
#include <numbers>
#include <utility>

#include "hs_opti_common.hpp"

namespace ppfc::testing::hs::detail {
namespace {

constexpr std::array<std::pair<double, int>, 30> kHs105Data = {{
    {95, 1},   {105, 1},  {110, 4},  {115, 4}, {120, 15}, {125, 15}, {130, 15}, {135, 13},
    {140, 21}, {145, 12}, {150, 17}, {155, 4}, {160, 20}, {165, 8},  {170, 17}, {175, 8},
    {180, 6},  {185, 6},  {190, 7},  {195, 4}, {200, 3},  {205, 3},  {210, 8},  {215, 1},
    {220, 6},  {230, 5},  {235, 1},  {240, 7}, {245, 1},  {250, 2},
}};
constexpr double kGibbs[10] = {-6.089,  -17.164, -34.054, -5.914,  -24.721,
                               -14.986, -24.100, -10.708, -26.662, -22.179};
// Element balance of HS111/HS112: rows H, N, O.
constexpr double kBalance[3][10] = {
    {1, 2, 2, 0, 0, 1, 0, 0, 0, 1}, {0, 0, 0, 1, 2, 1, 1, 0, 0, 0}, {0, 0, 1, 0, 0, 0, 1, 1, 2, 1}};
constexpr double kBalanceRhs[3] = {2, 1, 1};

void add_105_to_110(std::vector<OptiModel>& out) {
  out.push_back({"HS105", [](Opti& o, const ExprVector& x) {
                   auto bell = [](const Expr& w, const Expr& mu, const Expr& s, double y) {
                     return w / s * exp(-square(y - mu) / (2 * square(s)));
                   };
                   std::vector<Expr> terms;
                   for (const auto& [y, count] : kHs105Data) {
                     const Expr a = bell(x[0], x[2], x[5], y), b = bell(x[1], x[3], x[6], y);
                     const Expr c = bell(1 - x[0] - x[1], x[4], x[7], y);
                     terms.push_back(-count * log((a + b + c) / std::sqrt(2 * std::numbers::pi)));
                   }
                   o.minimize(nlp::sum(terms));
                   o.subject_to(x[0] + x[1] <= 1.0);
                 }});
  out.push_back({"HS106", [](Opti& o, const ExprVector& x) {
                   o.minimize(x[0] + x[1] + x[2]);
                   o.subject_to(0.0025 * (x[3] + x[5]) <= 1.0);
                   o.subject_to(0.0025 * (x[4] + x[6] - x[3]) <= 1.0);
                   o.subject_to(0.01 * (x[7] - x[4]) <= 1.0);
                   o.subject_to(x[0] * x[5] - 833.33252 * x[3] - 100 * x[0] + 83333.333 >= 0.0);
                   o.subject_to(x[1] * x[6] - 1250 * x[4] - x[1] * x[3] + 1250 * x[3] >= 0.0);
                   o.subject_to(x[2] * x[7] - 1250000 - x[2] * x[4] + 2500 * x[4] >= 0.0);
                 }});
  out.push_back(
      {"HS107", [](Opti& o, const ExprVector& x) {
         const double c = 48.4 / 50.176 * std::sin(0.25), d = 48.4 / 50.176 * std::cos(0.25);
         const Expr y1 = sin(x[7]), y2 = cos(x[7]), y3 = sin(x[8]), y4 = cos(x[8]);
         const Expr y5 = sin(x[7] - x[8]), y6 = cos(x[7] - x[8]);
         const Expr v55 = square(x[4]), v66 = square(x[5]), v77 = square(x[6]);
         const Expr v56 = x[4] * x[5], v57 = x[4] * x[6], v67 = x[5] * x[6];
         o.minimize(3000 * x[0] + 1000 * pow(x[0], 3.0) + 2000 * x[1] + 666.667 * pow(x[1], 3.0));
         o.subject_to(
             0.4 - x[0] + 2 * c * v55 - v56 * (d * y1 + c * y2) - v57 * (d * y3 + c * y4) == 0.0);
         o.subject_to(
             0.4 - x[1] + 2 * c * v66 + v56 * (d * y1 - c * y2) + v67 * (d * y5 - c * y6) == 0.0);
         o.subject_to(0.8 + 2 * c * v77 + v57 * (d * y3 - c * y4) - v67 * (d * y5 + c * y6) == 0.0);
         o.subject_to(
             0.2 - x[2] + 2 * d * v55 + v56 * (c * y1 - d * y2) + v57 * (c * y3 - d * y4) == 0.0);
         o.subject_to(
             0.2 - x[3] + 2 * d * v66 - v56 * (c * y1 + d * y2) - v67 * (c * y5 + d * y6) == 0.0);
         o.subject_to(-0.337 + 2 * d * v77 - v57 * (c * y3 + d * y4) + v67 * (c * y5 - d * y6) ==
                      0.0);
       }});
  out.push_back({"HS108", [](Opti& o, const ExprVector& x) {
                   o.minimize(-0.5 * (x[0] * x[3] - x[1] * x[2] + x[2] * x[8] - x[4] * x[8] +
                                      x[4] * x[7] - x[5] * x[6]));
                   auto disc = [&](const Expr& a, const Expr& b) {
                     o.subject_to(square(a) + square(b) <= 1.0);
                   };
                   disc(x[2], x[3]);
                   o.subject_to(square(x[8]) <= 1.0);
                   disc(x[4], x[5]);
                   disc(x[0], x[1] - x[8]);
                   disc(x[0] - x[4], x[1] - x[5]);
                   disc(x[0] - x[6], x[1] - x[7]);
                   disc(x[2] - x[4], x[3] - x[5]);
                   disc(x[2] - x[6], x[3] - x[7]);
                   disc(x[6], x[7] - x[8]);
                   o.subject_to(x[0] * x[3] - x[1] * x[2] >= 0.0);
                   o.subject_to(x[2] * x[8] >= 0.0);
                   o.subject_to(-x[4] * x[8] >= 0.0);
                   o.subject_to(x[4] * x[7] - x[5] * x[6] >= 0.0);
                 }});
  out.push_back({"HS110", [](Opti& o, const ExprVector& x) {
                   Expr prod = 1.0;
                   std::vector<Expr> terms;
                   for (int i = 0; i < 10; ++i) {
                     terms.push_back(square(log(x[i] - 2)) + square(log(10 - x[i])));
                     prod *= x[i];
                   }
                   o.minimize(nlp::sum(terms) - pow(prod, 0.2));
                 }});
}

void add_111_to_114(std::vector<OptiModel>& out) {
  out.push_back({"HS111", [](Opti& o, const ExprVector& x) {
                   ExprVector e(10);
                   for (int j = 0; j < 10; ++j) e[j] = exp(x[j]);
                   const Expr log_sum = log(e.sum());
                   std::vector<Expr> terms;
                   for (int j = 0; j < 10; ++j)
                     terms.push_back(e[j] * (kGibbs[j] + x[j] - log_sum));
                   o.minimize(nlp::sum(terms));
                   for (int r = 0; r < 3; ++r) {
                     Expr row = 0.0;
                     for (int j = 0; j < 10; ++j) row += kBalance[r][j] * e[j];
                     o.subject_to(row == kBalanceRhs[r]);
                   }
                 }});
  out.push_back({"HS112", [](Opti& o, const ExprVector& x) {
                   const Expr total = x.sum();
                   std::vector<Expr> terms;
                   for (int j = 0; j < 10; ++j)
                     terms.push_back(x[j] * (kGibbs[j] + log(x[j] / total)));
                   o.minimize(nlp::sum(terms));
                   for (int r = 0; r < 3; ++r) {
                     Expr row = 0.0;
                     for (int j = 0; j < 10; ++j) row += kBalance[r][j] * x[j];
                     o.subject_to(row == kBalanceRhs[r]);
                   }
                 }});
  out.push_back(
      {"HS113", [](Opti& o, const ExprVector& x) {
         o.minimize(square(x[0]) + square(x[1]) + x[0] * x[1] - 14 * x[0] - 16 * x[1] +
                    square(x[2] - 10) + 4 * square(x[3] - 5) + square(x[4] - 3) +
                    2 * square(x[5] - 1) + 5 * square(x[6]) + 7 * square(x[7] - 11) +
                    2 * square(x[8] - 10) + square(x[9] - 7) + 45);
         o.subject_to(105 - 4 * x[0] - 5 * x[1] + 3 * x[6] - 9 * x[7] >= 0.0);
         o.subject_to(-10 * x[0] + 8 * x[1] + 17 * x[6] - 2 * x[7] >= 0.0);
         o.subject_to(8 * x[0] - 2 * x[1] - 5 * x[8] + 2 * x[9] + 12 >= 0.0);
         o.subject_to(-3 * square(x[0] - 2) - 4 * square(x[1] - 3) - 2 * square(x[2]) + 7 * x[3] +
                          120 >=
                      0.0);
         o.subject_to(-5 * square(x[0]) - 8 * x[1] - square(x[2] - 6) + 2 * x[3] + 40 >= 0.0);
         o.subject_to(
             -0.5 * square(x[0] - 8) - 2 * square(x[1] - 4) - 3 * square(x[4]) + x[5] + 30 >= 0.0);
         o.subject_to(
             -square(x[0]) - 2 * square(x[1] - 2) + 2 * x[0] * x[1] - 14 * x[4] + 6 * x[5] >= 0.0);
         o.subject_to(3 * x[0] - 6 * x[1] - 12 * square(x[8] - 8) + 7 * x[9] >= 0.0);
       }});
  out.push_back(
      {"HS114", [](Opti& o, const ExprVector& x) {
         const double a = 0.99, b = 0.9, r = 1 / a - a;
         o.minimize(5.04 * x[0] + 0.035 * x[1] + 10 * x[2] + 3.36 * x[4] - 0.063 * x[3] * x[6]);
         o.subject_to(35.82 - 0.222 * x[9] - b * x[8] >= 0.0);
         o.subject_to(-133 + 3 * x[6] - a * x[9] >= 0.0);
         o.subject_to(-35.82 + 0.222 * x[9] + x[8] / b >= 0.0);
         o.subject_to(133 - 3 * x[6] + x[9] / a >= 0.0);
         o.subject_to(1.22 * x[3] - x[0] - x[4] == 0.0);
         const Expr c5 =
             1.12 * x[0] + 0.13167 * x[0] * x[7] - 0.00667 * x[0] * square(x[7]) - a * x[3];
         const Expr c6 = 57.425 + 1.098 * x[7] - 0.038 * square(x[7]) + 0.325 * x[5] - a * x[6];
         o.subject_to(c5 >= 0.0);
         o.subject_to(c6 >= 0.0);
         o.subject_to(-c5 + r * x[3] >= 0.0);
         o.subject_to(-c6 + r * x[6] >= 0.0);
         o.subject_to(98000 * x[2] / (x[3] * x[8] + 1000 * x[2]) - x[5] == 0.0);
         o.subject_to((x[1] + x[4]) / x[0] - x[7] == 0.0);
       }});
}

void add_116_to_119(std::vector<OptiModel>& out) {
  out.push_back(
      {"HS116", [](Opti& o, const ExprVector& x) {
         const double a = 0.002, b = 1.262626, c = 1.231059, d = 0.03475, e = 0.975, f = 0.00975;
         o.minimize(x[10] + x[11] + x[12]);
         o.subject_to(x[2] - x[1] >= 0.0);
         o.subject_to(x[1] - x[0] >= 0.0);
         o.subject_to(1 - 0.002 * x[6] + 0.002 * x[7] >= 0.0);
         o.subject_to((50.0 <= x[10] + x[11] + x[12]) <= 250.0);
         o.subject_to(x[12] - b * x[9] + c * x[2] * x[9] >= 0.0);
         o.subject_to(x[4] - d * x[1] - e * x[1] * x[4] + f * square(x[1]) >= 0.0);
         o.subject_to(x[5] - d * x[2] - e * x[2] * x[5] + f * square(x[2]) >= 0.0);
         o.subject_to(x[3] - d * x[0] - e * x[0] * x[3] + f * square(x[0]) >= 0.0);
         o.subject_to(x[11] - b * x[8] + c * x[1] * x[8] >= 0.0);
         o.subject_to(x[10] - b * x[7] + c * x[0] * x[7] >= 0.0);
         o.subject_to(x[4] * x[6] - x[0] * x[7] - x[3] * x[6] + x[3] * x[7] >= 0.0);
         o.subject_to(
             1 - a * (x[1] * x[8] + x[4] * x[7] - x[0] * x[7] - x[5] * x[8]) - x[4] - x[5] >= 0.0);
         o.subject_to(x[1] * x[8] - x[2] * x[9] - x[5] * x[8] - 500 * x[1] + 500 * x[5] +
                          x[1] * x[9] >=
                      0.0);
         o.subject_to(x[1] - 0.9 - a * (x[1] * x[9] - x[2] * x[9]) >= 0.0);
       }});
  out.push_back({"HS117", [](Opti& o, const ExprVector& x) {
                   static constexpr double a[10][5] = {{-16, 2, 0, 1, 0},    {0, -2, 0, 0.4, 2},
                                                       {-3.5, 0, 2, 0, 0},   {0, -2, 0, -4, -1},
                                                       {0, -9, -2, 1, -2.8}, {2, 0, -4, 0, 0},
                                                       {-1, -1, -1, -1, -1}, {-1, -2, -3, -2, -1},
                                                       {1, 2, 3, 4, 5},      {1, 1, 1, 1, 1}};
                   static constexpr double b[10] = {-40, -2, -0.25, -4, -4, -1, -40, -60, 5, 1};
                   static constexpr double c[5][5] = {{30, -20, -10, 32, -10},
                                                      {-20, 39, -6, -31, 32},
                                                      {-10, -6, 10, -6, -10},
                                                      {32, -31, -6, 39, -20},
                                                      {-10, 32, -10, -20, 30}};
                   static constexpr double d[5] = {4, 8, 10, 6, 2};
                   static constexpr double e[5] = {-15, -27, -36, -18, -12};
                   std::vector<Expr> f;
                   for (int j = 0; j < 10; ++j) f.push_back(-b[j] * x[j]);
                   for (int i = 0; i < 5; ++i) {
                     for (int j = 0; j < 5; ++j) f.push_back(c[i][j] * x[10 + i] * x[10 + j]);
                     f.push_back(2 * d[i] * pow(x[10 + i], 3.0));
                   }
                   o.minimize(nlp::sum(f));
                   for (int j = 0; j < 5; ++j) {
                     Expr g = 3 * d[j] * square(x[10 + j]) + e[j];
                     for (int i = 0; i < 5; ++i) g += 2 * c[i][j] * x[10 + i];
                     for (int i = 0; i < 10; ++i) g -= a[i][j] * x[i];
                     o.subject_to(g >= 0.0);
                   }
                 }});
  out.push_back({"HS118", [](Opti& o, const ExprVector& x) {
                   std::vector<Expr> f;
                   for (int k = 0; k < 5; ++k) {
                     f.push_back(2.3 * x[3 * k] + 1e-4 * square(x[3 * k]) + 1.7 * x[3 * k + 1] +
                                 1e-4 * square(x[3 * k + 1]) + 2.2 * x[3 * k + 2] +
                                 1.5e-4 * square(x[3 * k + 2]));
                   }
                   o.minimize(nlp::sum(f));
                   for (int j = 0; j < 4; ++j) {
                     for (int i = 0; i < 3; ++i) {
                       o.subject_to((-7.0 <= x[3 * (j + 1) + i] - x[3 * j + i]) <=
                                    (i == 1 ? 7.0 : 6.0));
                     }
                   }
                   const double demand[5] = {60, 50, 70, 85, 100};
                   for (int k = 0; k < 5; ++k) {
                     o.subject_to(x[3 * k] + x[3 * k + 1] + x[3 * k + 2] >= demand[k]);
                   }
                 }});
  out.push_back(
      {"HS119", [](Opti& o, const ExprVector& x) {
         static constexpr int pairs[45][2] = {
             {1, 1},   {1, 4},   {1, 7},   {1, 8},   {1, 16},  {2, 2},   {2, 3},   {2, 7},
             {2, 10},  {3, 3},   {3, 7},   {3, 9},   {3, 10},  {3, 14},  {4, 4},   {4, 7},
             {4, 11},  {4, 15},  {5, 5},   {5, 6},   {5, 10},  {5, 12},  {5, 16},  {6, 6},
             {6, 8},   {6, 15},  {7, 7},   {7, 11},  {7, 13},  {8, 8},   {8, 10},  {8, 15},
             {9, 9},   {9, 12},  {9, 16},  {10, 10}, {10, 14}, {11, 11}, {11, 13}, {12, 12},
             {12, 14}, {13, 13}, {13, 14}, {14, 14}, {15, 15}};
         static constexpr double b[8][8] = {{0.22, 0.20, 0.19, 0.25, 0.15, 0.11, 0.12, 0.13},
                                            {-1.46, 0, -1.30, 1.82, -1.15, 0, 0.80, 0},
                                            {1.29, -0.89, 0, 0, -1.16, -0.96, 0, -0.49},
                                            {-1.10, -1.06, 0.95, -0.54, 0, -1.78, -0.41, 0},
                                            {0, 0, 0, -1.43, 1.51, 0.59, -0.33, -0.43},
                                            {0, -1.72, -0.33, 0, 1.62, 1.24, 0.21, -0.26},
                                            {1.12, 0, 0, 0.31, 0, 0, 1.12, 0},
                                            {0, 0.45, 0.26, -1.10, 0.58, 0, -1.03, 0.10}};
         static constexpr double rhs[8] = {2.5, 1.1, -3.1, -3.5, 1.3, 2.1, 2.3, -1.5};
         ExprVector u(16);
         for (int i = 0; i < 16; ++i) u[i] = square(x[i]) + x[i] + 1;
         std::vector<Expr> f{square(u[15])};
         for (const auto& p : pairs) f.push_back(u[p[0] - 1] * u[p[1] - 1]);
         o.minimize(nlp::sum(f));
         for (int r = 0; r < 8; ++r) {
           Expr g = x[8 + r];
           for (int j = 0; j < 8; ++j) g += b[r][j] * x[j];
           if (r == 6) g -= 0.36 * x[8];
           o.subject_to(g == rhs[r]);
         }
       }});
}

}  // namespace

void add_opti_large(std::vector<OptiModel>& out) {
  add_105_to_110(out);
  add_111_to_114(out);
  add_116_to_119(out);
}

}  // namespace ppfc::testing::hs::detail
