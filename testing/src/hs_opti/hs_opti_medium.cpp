// HS models with mixed constraints and in four to eight variables, in the modelling layer.
#include "hs_opti_common.hpp"

namespace ppfc::testing::hs::detail {

void add_opti_medium(std::vector<OptiModel>& out) {
  const double r2 = std::sqrt(2.0);
  out.push_back({"HS10", [](Opti& o, const ExprVector& x) {
                   o.minimize(x[0] - x[1]);
                   o.subject_to(-3 * square(x[0]) + 2 * x[0] * x[1] - square(x[1]) + 1 >= 0.0);
                 }});
  out.push_back({"HS11", [](Opti& o, const ExprVector& x) {
                   o.minimize(square(x[0] - 5) + square(x[1]) - 25);
                   o.subject_to(x[1] - square(x[0]) >= 0.0);
                 }});
  out.push_back({"HS12", [](Opti& o, const ExprVector& x) {
                   o.minimize(0.5 * square(x[0]) + square(x[1]) - x[0] * x[1] - 7 * x[0] -
                              7 * x[1]);
                   o.subject_to(4 * square(x[0]) + square(x[1]) <= 25.0);
                 }});
  out.push_back({"HS14", [](Opti& o, const ExprVector& x) {
                   o.minimize(square(x[0] - 2) + square(x[1] - 1));
                   o.subject_to(x[0] - 2 * x[1] == -1.0);
                   o.subject_to(-0.25 * square(x[0]) - square(x[1]) + 1 >= 0.0);
                 }});
  out.push_back({"HS41", [](Opti& o, const ExprVector& x) {
                   o.minimize(2 - x[0] * x[1] * x[2]);
                   o.subject_to(x[0] + 2 * x[1] + 2 * x[2] - x[3] == 0.0);
                 }});
  out.push_back({"HS42", [](Opti& o, const ExprVector& x) {
                   o.minimize(square(x[0] - 1) + square(x[1] - 2) + square(x[2] - 3) +
                              square(x[3] - 4));
                   o.subject_to(x[0] == 2.0);
                   o.subject_to(square(x[2]) + square(x[3]) == 2.0);
                 }});
  out.push_back({"HS43", [](Opti& o, const ExprVector& x) {
                   const Expr s0 = square(x[0]), s1 = square(x[1]), s2 = square(x[2]),
                              s3 = square(x[3]);
                   o.minimize(s0 + s1 + 2 * s2 + s3 - 5 * x[0] - 5 * x[1] - 21 * x[2] + 7 * x[3]);
                   o.subject_to(8 - s0 - s1 - s2 - s3 - x[0] + x[1] - x[2] + x[3] >= 0.0);
                   o.subject_to(10 - s0 - 2 * s1 - s2 - 2 * s3 + x[0] + x[3] >= 0.0);
                   o.subject_to(5 - 2 * s0 - s1 - s2 - 2 * x[0] + x[1] + x[3] >= 0.0);
                 }});
  out.push_back({"HS53", [](Opti& o, const ExprVector& x) {
                   o.minimize(square(x[0] - x[1]) + square(x[1] + x[2] - 2) + square(x[3] - 1) +
                              square(x[4] - 1));
                   o.subject_to(x[0] + 3 * x[1] == 0.0);
                   o.subject_to(x[2] + x[3] - 2 * x[4] == 0.0);
                   o.subject_to(x[1] - x[4] == 0.0);
                 }});
  out.push_back({"HS60", [r2](Opti& o, const ExprVector& x) {
                   o.minimize(square(x[0] - 1) + square(x[0] - x[1]) + pow(x[1] - x[2], 4.0));
                   o.subject_to(x[0] * (1 + square(x[1])) + pow(x[2], 4.0) == 4 + 3 * r2);
                 }});
  out.push_back({"HS61", [](Opti& o, const ExprVector& x) {
                   o.minimize(4 * square(x[0]) + 2 * square(x[1]) + 2 * square(x[2]) - 33 * x[0] +
                              16 * x[1] - 24 * x[2]);
                   o.subject_to(3 * x[0] - 2 * square(x[1]) == 7.0);
                   o.subject_to(4 * x[0] - square(x[2]) == 11.0);
                 }});
  out.push_back({"HS63", [](Opti& o, const ExprVector& x) {
                   o.minimize(1000 - square(x[0]) - 2 * square(x[1]) - square(x[2]) - x[0] * x[1] -
                              x[0] * x[2]);
                   o.subject_to(8 * x[0] + 14 * x[1] + 7 * x[2] == 56.0);
                   o.subject_to(nlp::sumsqr(x) == 25.0);
                 }});
  out.push_back({"HS64", [](Opti& o, const ExprVector& x) {
                   o.minimize(5 * x[0] + 50000 / x[0] + 20 * x[1] + 72000 / x[1] + 10 * x[2] +
                              144000 / x[2]);
                   o.subject_to(1 - 4 / x[0] - 32 / x[1] - 120 / x[2] >= 0.0);
                 }});
  out.push_back({"HS65", [](Opti& o, const ExprVector& x) {
                   o.minimize(square(x[0] - x[1]) + square(x[0] + x[1] - 10) / 9 +
                              square(x[2] - 5));
                   o.subject_to(48 - nlp::sumsqr(x) >= 0.0);
                 }});
  out.push_back({"HS66", [](Opti& o, const ExprVector& x) {
                   o.minimize(0.2 * x[2] - 0.8 * x[0]);
                   o.subject_to(x[1] - exp(x[0]) >= 0.0);
                   o.subject_to(x[2] - exp(x[1]) >= 0.0);
                 }});
  out.push_back({"HS71", [](Opti& o, const ExprVector& x) {
                   o.minimize(x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2]);
                   o.subject_to(x[0] * x[1] * x[2] * x[3] >= 25.0);
                   o.subject_to(nlp::sumsqr(x) == 40.0);
                 }});
  out.push_back({"HS72", [](Opti& o, const ExprVector& x) {
                   o.minimize(1 + x.sum());
                   o.subject_to(4 / x[0] + 2.25 / x[1] + 1 / x[2] + 0.25 / x[3] <= 0.0401);
                   o.subject_to(0.16 / x[0] + 0.36 / x[1] + 0.64 / x[2] + 0.64 / x[3] <= 0.010085);
                 }});
  out.push_back({"HS77", [r2](Opti& o, const ExprVector& x) {
                   o.minimize(square(x[0] - 1) + square(x[0] - x[1]) + square(x[2] - 1) +
                              pow(x[3] - 1, 4.0) + pow(x[4] - 1, 6.0));
                   o.subject_to(square(x[0]) * x[3] + sin(x[3] - x[4]) == 2 * r2);
                   o.subject_to(x[1] + pow(x[2], 4.0) * square(x[3]) == 8 + r2);
                 }});
  out.push_back({"HS79", [r2](Opti& o, const ExprVector& x) {
                   o.minimize(square(x[0] - 1) + square(x[0] - x[1]) + square(x[1] - x[2]) +
                              pow(x[2] - x[3], 4.0) + pow(x[3] - x[4], 4.0));
                   o.subject_to(x[0] + square(x[1]) + pow(x[2], 3.0) == 2 + 3 * r2);
                   o.subject_to(x[1] - square(x[2]) + x[3] == -2 + 2 * r2);
                   o.subject_to(x[0] * x[4] == 2.0);
                 }});
  out.push_back(
      {"HS83", [](Opti& o, const ExprVector& x) {
         o.minimize(5.3578547 * square(x[2]) + 0.8356891 * x[0] * x[4] + 37.293239 * x[0] -
                    40792.141);
         o.subject_to((0.0 <= 85.334407 + 0.0056858 * x[1] * x[4] + 0.0006262 * x[0] * x[3] -
                                  0.0022053 * x[2] * x[4]) <= 92.0);
         o.subject_to((90.0 <= 80.51249 + 0.0071317 * x[1] * x[4] + 0.0029955 * x[0] * x[1] +
                                   0.0021813 * square(x[2])) <= 110.0);
         o.subject_to((20.0 <= 9.300961 + 0.0047026 * x[2] * x[4] + 0.0012547 * x[0] * x[2] +
                                   0.0019085 * x[2] * x[3]) <= 25.0);
       }});
  out.push_back({"HS93", [](Opti& o, const ExprVector& x) {
                   const Expr s = x[0] + x[1] + x[2], t = x[0] + 1.57 * x[1] + x[3];
                   o.minimize(0.0204 * x[0] * x[3] * s + 0.0187 * x[1] * x[2] * t +
                              0.0607 * x[0] * x[3] * square(x[4]) * s +
                              0.0437 * x[1] * x[2] * square(x[5]) * t);
                   o.subject_to(0.001 * x[0] * x[1] * x[2] * x[3] * x[4] * x[5] >= 2.07);
                   o.subject_to(0.00062 * x[0] * x[3] * square(x[4]) * s +
                                    0.00058 * x[1] * x[2] * square(x[5]) * t <=
                                1.0);
                 }});
  out.push_back({"HS100", [](Opti& o, const ExprVector& x) {
                   o.minimize(square(x[0] - 10) + 5 * square(x[1] - 12) + pow(x[2], 4.0) +
                              3 * square(x[3] - 11) + 10 * pow(x[4], 6.0) + 7 * square(x[5]) +
                              pow(x[6], 4.0) - 4 * x[5] * x[6] - 10 * x[5] - 8 * x[6]);
                   o.subject_to(2 * square(x[0]) + 3 * pow(x[1], 4.0) + x[2] + 4 * square(x[3]) +
                                    5 * x[4] <=
                                127.0);
                   o.subject_to(7 * x[0] + 3 * x[1] + 10 * square(x[2]) + x[3] - x[4] <= 282.0);
                   o.subject_to(23 * x[0] + square(x[1]) + 6 * square(x[5]) - 8 * x[6] <= 196.0);
                   o.subject_to(4 * square(x[0]) + square(x[1]) - 3 * x[0] * x[1] +
                                    2 * square(x[2]) + 5 * x[5] - 11 * x[6] <=
                                0.0);
                 }});
  out.push_back({"HS104", [](Opti& o, const ExprVector& x) {
                   const Expr f = 0.4 * pow(x[0], 0.67) * pow(x[6], -0.67) +
                                  0.4 * pow(x[1], 0.67) * pow(x[7], -0.67) + 10 - x[0] - x[1];
                   o.minimize(f);
                   o.subject_to(0.0588 * x[4] * x[6] + 0.1 * x[0] <= 1.0);
                   o.subject_to(0.0588 * x[5] * x[7] + 0.1 * x[0] + 0.1 * x[1] <= 1.0);
                   o.subject_to(4 * x[2] / x[4] + 2 / (pow(x[2], 0.71) * x[4]) +
                                    0.0588 * x[6] / pow(x[2], 1.3) <=
                                1.0);
                   o.subject_to(4 * x[3] / x[5] + 2 / (pow(x[3], 0.71) * x[5]) +
                                    0.0588 * x[7] / pow(x[3], 1.3) <=
                                1.0);
                   o.subject_to((0.1 <= f) <= 4.2);
                 }});
}

}  // namespace ppfc::testing::hs::detail
