// HS models in two to five variables, in the modelling layer.
#include "hs_opti_common.hpp"

namespace ppfc::testing::hs::detail {

void add_opti_small(std::vector<OptiModel>& out) {
  auto rosenbrock = [](Opti& o, const ExprVector& x) {
    o.minimize(100 * square(x[1] - square(x[0])) + square(1 - x[0]));
  };
  out.push_back({"HS1", rosenbrock});
  out.push_back({"HS2", rosenbrock});
  out.push_back(
      {"HS3", [](Opti& o, const ExprVector& x) { o.minimize(x[1] + 1e-5 * square(x[1] - x[0])); }});
  out.push_back(
      {"HS4", [](Opti& o, const ExprVector& x) { o.minimize(pow(x[0] + 1, 3.0) / 3 + x[1]); }});
  out.push_back({"HS5", [](Opti& o, const ExprVector& x) {
                   o.minimize(sin(x[0] + x[1]) + square(x[0] - x[1]) - 1.5 * x[0] + 2.5 * x[1] + 1);
                 }});
  out.push_back({"HS6", [](Opti& o, const ExprVector& x) {
                   o.minimize(square(1 - x[0]));
                   o.subject_to(10 * (x[1] - square(x[0])) == 0.0);
                 }});
  out.push_back({"HS7", [](Opti& o, const ExprVector& x) {
                   o.minimize(log(1 + square(x[0])) - x[1]);
                   o.subject_to(square(1 + square(x[0])) + square(x[1]) == 4.0);
                 }});
  out.push_back({"HS15", [](Opti& o, const ExprVector& x) {
                   o.minimize(100 * square(x[1] - square(x[0])) + square(1 - x[0]));
                   o.subject_to(x[0] * x[1] >= 1.0);
                   o.subject_to(x[0] + square(x[1]) >= 0.0);
                 }});
  out.push_back({"HS18", [](Opti& o, const ExprVector& x) {
                   o.minimize(0.01 * square(x[0]) + square(x[1]));
                   o.subject_to(x[0] * x[1] >= 25.0);
                   o.subject_to(square(x[0]) + square(x[1]) >= 25.0);
                 }});
  out.push_back({"HS19", [](Opti& o, const ExprVector& x) {
                   o.minimize(pow(x[0] - 10, 3.0) + pow(x[1] - 20, 3.0));
                   o.subject_to(square(x[0] - 5) + square(x[1] - 5) >= 100.0);
                   o.subject_to(square(x[1] - 5) + square(x[0] - 6) <= 82.81);
                 }});
  out.push_back({"HS21", [](Opti& o, const ExprVector& x) {
                   o.minimize(0.01 * square(x[0]) + square(x[1]) - 100);
                   o.subject_to(10 * x[0] - x[1] >= 10.0);
                 }});
  out.push_back({"HS23", [](Opti& o, const ExprVector& x) {
                   o.minimize(square(x[0]) + square(x[1]));
                   o.subject_to(x[0] + x[1] >= 1.0);
                   o.subject_to(square(x[0]) + square(x[1]) >= 1.0);
                   o.subject_to(9 * square(x[0]) + square(x[1]) >= 9.0);
                   o.subject_to(square(x[0]) - x[1] >= 0.0);
                   o.subject_to(square(x[1]) - x[0] >= 0.0);
                 }});
  out.push_back({"HS25", [](Opti& o, const ExprVector& x) {
                   std::vector<Expr> r2;
                   for (int i = 1; i <= 99; ++i) {
                     const double u = 25 + std::cbrt(std::pow(-50 * std::log(0.01 * i), 2.0));
                     r2.push_back(square(-0.01 * i + exp(-pow(u - x[1], x[2]) / x[0])));
                   }
                   o.minimize(nlp::sum(r2));
                 }});
  out.push_back({"HS26", [](Opti& o, const ExprVector& x) {
                   o.minimize(square(x[0] - x[1]) + pow(x[1] - x[2], 4.0));
                   o.subject_to((1 + square(x[1])) * x[0] + pow(x[2], 4.0) == 3.0);
                 }});
  out.push_back({"HS27", [](Opti& o, const ExprVector& x) {
                   o.minimize(0.01 * square(x[0] - 1) + square(x[1] - square(x[0])));
                   o.subject_to(x[0] + square(x[2]) == -1.0);
                 }});
  out.push_back({"HS28", [](Opti& o, const ExprVector& x) {
                   o.minimize(square(x[0] + x[1]) + square(x[1] + x[2]));
                   o.subject_to(x[0] + 2 * x[1] + 3 * x[2] == 1.0);
                 }});
  out.push_back({"HS29", [](Opti& o, const ExprVector& x) {
                   o.minimize(-x[0] * x[1] * x[2]);
                   o.subject_to(square(x[0]) + 2 * square(x[1]) + 4 * square(x[2]) <= 48.0);
                 }});
  out.push_back({"HS31", [](Opti& o, const ExprVector& x) {
                   o.minimize(9 * square(x[0]) + square(x[1]) + 9 * square(x[2]));
                   o.subject_to(x[0] * x[1] >= 1.0);
                 }});
  out.push_back({"HS33", [](Opti& o, const ExprVector& x) {
                   o.minimize((x[0] - 1) * (x[0] - 2) * (x[0] - 3) + x[2]);
                   o.subject_to(square(x[2]) - square(x[1]) - square(x[0]) >= 0.0);
                   o.subject_to(nlp::sumsqr(x) >= 4.0);
                 }});
  out.push_back({"HS34", [](Opti& o, const ExprVector& x) {
                   o.minimize(-x[0]);
                   o.subject_to(x[1] - exp(x[0]) >= 0.0);
                   o.subject_to(x[2] - exp(x[1]) >= 0.0);
                 }});
  out.push_back({"HS35", [](Opti& o, const ExprVector& x) {
                   o.minimize(9 - 8 * x[0] - 6 * x[1] - 4 * x[2] + 2 * square(x[0]) +
                              2 * square(x[1]) + square(x[2]) + 2 * x[0] * x[1] + 2 * x[0] * x[2]);
                   o.subject_to(x[0] + x[1] + 2 * x[2] <= 3.0);
                 }});
  out.push_back({"HS36", [](Opti& o, const ExprVector& x) {
                   o.minimize(-x[0] * x[1] * x[2]);
                   o.subject_to(x[0] + 2 * x[1] + 2 * x[2] <= 72.0);
                 }});
  out.push_back({"HS37", [](Opti& o, const ExprVector& x) {
                   o.minimize(-x[0] * x[1] * x[2]);
                   o.subject_to((0.0 <= x[0] + 2 * x[1] + 2 * x[2]) <= 72.0);
                 }});
  out.push_back({"HS38", [](Opti& o, const ExprVector& x) {
                   o.minimize(100 * square(x[1] - square(x[0])) + square(1 - x[0]) +
                              90 * square(x[3] - square(x[2])) + square(1 - x[2]) +
                              10.1 * (square(x[1] - 1) + square(x[3] - 1)) +
                              19.8 * (x[1] - 1) * (x[3] - 1));
                 }});
  out.push_back({"HS39", [](Opti& o, const ExprVector& x) {
                   o.minimize(-x[0]);
                   o.subject_to(x[1] - pow(x[0], 3.0) - square(x[2]) == 0.0);
                   o.subject_to(square(x[0]) - x[1] - square(x[3]) == 0.0);
                 }});
  out.push_back({"HS40", [](Opti& o, const ExprVector& x) {
                   o.minimize(-x[0] * x[1] * x[2] * x[3]);
                   o.subject_to(pow(x[0], 3.0) + square(x[1]) == 1.0);
                   o.subject_to(square(x[0]) * x[3] - x[2] == 0.0);
                   o.subject_to(square(x[3]) - x[1] == 0.0);
                 }});
  out.push_back({"HS44", [](Opti& o, const ExprVector& x) {
                   o.minimize(x[0] - x[1] - x[2] - x[0] * x[2] + x[0] * x[3] + x[1] * x[2] -
                              x[1] * x[3]);
                   o.subject_to(x[0] + 2 * x[1] <= 8.0);
                   o.subject_to(4 * x[0] + x[1] <= 12.0);
                   o.subject_to(3 * x[0] + 4 * x[1] <= 12.0);
                   o.subject_to(2 * x[2] + x[3] <= 8.0);
                   o.subject_to(x[2] + 2 * x[3] <= 8.0);
                   o.subject_to(x[2] + x[3] <= 5.0);
                 }});
  out.push_back({"HS45", [](Opti& o, const ExprVector& x) {
                   o.minimize(2 - x[0] * x[1] * x[2] * x[3] * x[4] / 120);
                 }});
  out.push_back({"HS48", [](Opti& o, const ExprVector& x) {
                   o.minimize(square(x[0] - 1) + square(x[1] - x[2]) + square(x[3] - x[4]));
                   o.subject_to(x.sum() == 5.0);
                   o.subject_to(x[2] - 2 * (x[3] + x[4]) == -3.0);
                 }});
  out.push_back({"HS49", [](Opti& o, const ExprVector& x) {
                   o.minimize(square(x[0] - x[1]) + square(x[2] - 1) + pow(x[3] - 1, 4.0) +
                              pow(x[4] - 1, 6.0));
                   o.subject_to(x[0] + x[1] + x[2] + 4 * x[3] == 7.0);
                   o.subject_to(x[2] + 5 * x[4] == 6.0);
                 }});
  out.push_back({"HS50", [](Opti& o, const ExprVector& x) {
                   o.minimize(square(x[0] - x[1]) + square(x[1] - x[2]) + pow(x[2] - x[3], 4.0) +
                              pow(x[3] - x[4], 4.0));
                   for (int i = 0; i < 3; ++i) {
                     o.subject_to(x[i] + 2 * x[i + 1] + 3 * x[i + 2] == 6.0);
                   }
                 }});
  out.push_back({"HS51", [](Opti& o, const ExprVector& x) {
                   o.minimize(square(x[0] - x[1]) + square(x[1] + x[2] - 2) + square(x[3] - 1) +
                              square(x[4] - 1));
                   o.subject_to(x[0] + 3 * x[1] == 4.0);
                   o.subject_to(x[2] + x[3] - 2 * x[4] == 0.0);
                   o.subject_to(x[1] - x[4] == 0.0);
                 }});
  out.push_back({"HS52", [](Opti& o, const ExprVector& x) {
                   o.minimize(square(4 * x[0] - x[1]) + square(x[1] + x[2] - 2) + square(x[3] - 1) +
                              square(x[4] - 1));
                   o.subject_to(x[0] + 3 * x[1] == 0.0);
                   o.subject_to(x[2] + x[3] - 2 * x[4] == 0.0);
                   o.subject_to(x[1] - x[4] == 0.0);
                 }});
  out.push_back({"HS76", [](Opti& o, const ExprVector& x) {
                   o.minimize(square(x[0]) + 0.5 * square(x[1]) + square(x[2]) +
                              0.5 * square(x[3]) - x[0] * x[2] + x[2] * x[3] - x[0] - 3 * x[1] +
                              x[2] - x[3]);
                   o.subject_to(x[0] + 2 * x[1] + x[2] + x[3] <= 5.0);
                   o.subject_to(3 * x[0] + x[1] + 2 * x[2] - x[3] <= 4.0);
                   o.subject_to(x[1] + 4 * x[2] >= 1.5);
                 }});
}

}  // namespace ppfc::testing::hs::detail
