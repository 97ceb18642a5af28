// Hock-Schittkowski problems without general constraints (bounds at most):
// HS1, HS2, HS3, HS4, HS5, HS25, HS38, HS45.
#include <cmath>
#include <numbers>

#include "hs_common.hpp"

namespace ppfc::testing::hs::detail {
namespace {

// Rosenbrock's residuals r = (10 (x2 - x1^2), 1 - x1), differentiated by hand, with the
// residual Hessian (sum_i c_i hess r_i = -20 c_1 e1 e1^T).
class RosenbrockResidual final : public nlp::LeastSquaresTerm {
 public:
  RosenbrockResidual() : LeastSquaresTerm("rosenbrock", 2, {"x"}) {}
  void residual(const ConstVectorRef& x, VectorRef r) override {
    r[0] = 10.0 * (x[1] - x[0] * x[0]);
    r[1] = 1.0 - x[0];
  }
  // Column-major: (0,0), (1,0), (0,1).
  SparsityPattern residual_jacobian_sparsity() const override {
    SparsityPattern p;
    p.rows = 2;
    p.cols = 2;
    p.add(0, 0);
    p.add(1, 0);
    p.add(0, 1);
    return p;
  }
  void residual_jacobian_values(const ConstVectorRef& x, VectorRef values) override {
    values[0] = -20.0 * x[0];
    values[1] = -1.0;
    values[2] = 10.0;
  }
  bool has_residual_hessian() const override { return true; }
  SparsityPattern residual_hessian_sparsity() const override {
    SparsityPattern p;
    p.rows = p.cols = 2;
    p.add(0, 0);
    return p;
  }
  void residual_hessian_values(const ConstVectorRef&, const ConstVectorRef& c,
                               VectorRef values) override {
    values[0] = -20.0 * c[0];
  }
};

// The same residuals, written once for AutoDiffResidual.
struct RosenbrockAd {
  template <class T>
  void operator()(const Eigen::Matrix<T, 2, 1>& x, Eigen::Matrix<T, 2, 1>& r) const {
    r[0] = 10.0 * (x[1] - x[0] * x[0]);
    r[1] = 1.0 - x[0];
  }
};

struct Hs3 {
  template <class T>
  T operator()(const Eigen::Matrix<T, 2, 1>& x) const {
    return x[1] + 1e-5 * (x[1] - x[0]) * (x[1] - x[0]);
  }
};

struct Hs4 {
  template <class T>
  T operator()(const Eigen::Matrix<T, 2, 1>& x) const {
    const T a = x[0] + 1.0;
    return a * a * a / 3.0 + x[1];
  }
};

struct Hs5 {
  template <class T>
  T operator()(const Eigen::Matrix<T, 2, 1>& x) const {
    using std::sin;
    return sin(x[0] + x[1]) + (x[0] - x[1]) * (x[0] - x[1]) - 1.5 * x[0] + 2.5 * x[1] + 1.0;
  }
};

// HS25: f_i = -0.01 i + exp(-(u_i - x2)^x3 / x1), u_i = 25 + (-50 ln(0.01 i))^(2/3).
// (u_i - x2)^x3 is written exp(x3 log(u_i - x2)); u_i > 25.6 >= x2 keeps the log real.
struct Hs25 {
  template <class T>
  void operator()(const Eigen::Matrix<T, 3, 1>& x, Eigen::Matrix<T, 99, 1>& r) const {
    using std::exp;
    using std::log;
    for (int i = 1; i <= 99; ++i) {
      const double u = 25.0 + std::cbrt(std::pow(-50.0 * std::log(0.01 * i), 2.0));
      r[i - 1] = -0.01 * i + exp(-exp(x[2] * log(u - x[1])) / x[0]);
    }
  }
};

// Colville's function.
struct Hs38 {
  template <class T>
  T operator()(const Eigen::Matrix<T, 4, 1>& x) const {
    const T a = x[1] - x[0] * x[0], b = 1.0 - x[0], c = x[3] - x[2] * x[2], d = 1.0 - x[2];
    return 100.0 * a * a + b * b + 90.0 * c * c + d * d +
           10.1 * ((x[1] - 1.0) * (x[1] - 1.0) + (x[3] - 1.0) * (x[3] - 1.0)) +
           19.8 * (x[1] - 1.0) * (x[3] - 1.0);
  }
};

struct Hs45 {
  template <class T>
  T operator()(const Eigen::Matrix<T, 5, 1>& x) const {
    return 2.0 - x[0] * x[1] * x[2] * x[3] * x[4] / 120.0;
  }
};

}  // namespace

void add_unconstrained(std::vector<HsProblem>& out) {
  // HS1 (PBR-T1, Rosenbrock with a bound that is inactive at the solution). Cost: a
  // hand-written least-squares term with residual second derivatives.
  out.push_back({"HS1", 1, "PBR-T1: polynomial objective, bounds", "hand-written LeastSquaresTerm",
                 [] {
                   auto p = make_problem(vec({-kInfinity, -1.5}), vec({kInfinity, kInfinity}),
                                         vec({-2.0, 1.0}));
                   p->add_cost(std::make_shared<RosenbrockResidual>());
                   p->finalize();
                   return p;
                 },
                 0.0, vec({1.0, 1.0})});

  // HS2 (PBR-T1, Rosenbrock with an active bound x2 >= 1.5). AutoDiffResidual.
  const double hs2_x1 = 1.2243707487363524;
  out.push_back({"HS2", 2, "PBR-T1: polynomial objective, bounds (active)", "AutoDiffResidual",
                 [] {
                   auto p = make_problem(vec({-kInfinity, 1.5}), vec({kInfinity, kInfinity}),
                                         vec({-2.0, 1.0}));
                   p->add_cost(std::make_shared<nlp::AutoDiffResidual<2, 2, RosenbrockAd>>(
                       "rosenbrock", std::vector<std::string>{"x"}));
                   p->finalize();
                   return p;
                 },
                 0.050426187893607075, vec({hs2_x1, 1.5})});

  // HS3 (QBR-T1): nearly linear objective, solution on the bound x2 >= 0.
  out.push_back({"HS3", 3, "QBR-T1: quadratic objective, bounds", "AutoDiffCost",
                 [] {
                   auto p = make_problem(vec({-kInfinity, 0.0}), vec({kInfinity, kInfinity}),
                                         vec({10.0, 1.0}));
                   p->add_cost(ad_cost<2, Hs3>("f"));
                   p->finalize();
                   return p;
                 },
                 0.0, vec({0.0, 0.0})});

  // HS4 (PBR-T1): both lower bounds active; f* = 8/3.
  out.push_back(
      {"HS4", 4, "PBR-T1: polynomial objective, bounds", "AutoDiffCost",
       [] {
         auto p = make_problem(vec({1.0, 0.0}), vec({kInfinity, kInfinity}), vec({1.125, 0.125}));
         p->add_cost(ad_cost<2, Hs4>("f"));
         p->finalize();
         return p;
       },
       8.0 / 3.0, vec({1.0, 0.0})});

  // HS5 (GBR-T1, McCormick's function): interior solution
  // x* = (1/2 - pi/3, -1/2 - pi/3), f* = -sqrt(3)/2 - pi/3.
  out.push_back({"HS5", 5, "GBR-T1: general objective, bounds", "AutoDiffCost",
                 [] {
                   auto p = make_problem(vec({-1.5, -3.0}), vec({4.0, 3.0}), vec({0.0, 0.0}));
                   p->add_cost(ad_cost<2, Hs5>("f"));
                   p->finalize();
                   return p;
                 },
                 -std::sqrt(3.0) / 2.0 - std::numbers::pi / 3.0,
                 vec({0.5 - std::numbers::pi / 3.0, -0.5 - std::numbers::pi / 3.0})});

  // HS25 (SBR-T1, Holzmann's / the Gulf research problem): 99 exponential residuals.
  out.push_back({"HS25", 25, "SBR-T1: sum of squares, bounds", "AutoDiffResidual (99 x 3)",
                 [] {
                   auto p = make_problem(vec({0.1, 0.0, 0.0}), vec({100.0, 25.6, 5.0}),
                                         vec({100.0, 12.5, 3.0}));
                   p->add_cost(std::make_shared<nlp::AutoDiffResidual<99, 3, Hs25>>(
                       "gulf", std::vector<std::string>{"x"}));
                   p->finalize();
                   return p;
                 },
                 0.0, vec({50.0, 25.0, 1.5})});

  // HS38 (PBR-T1, Colville's function with bounds |x_i| <= 10).
  out.push_back({"HS38", 38, "PBR-T1: polynomial objective, bounds", "AutoDiffCost",
                 [] {
                   auto p = make_problem(Vector::Constant(4, -10.0), Vector::Constant(4, 10.0),
                                         vec({-3.0, -1.0, -3.0, -1.0}));
                   p->add_cost(ad_cost<4, Hs38>("colville"));
                   p->finalize();
                   return p;
                 },
                 0.0, vec({1.0, 1.0, 1.0, 1.0})});

  // HS45 (PBR-T1): every upper bound x_i <= i active at the solution.
  out.push_back({"HS45", 45, "PBR-T1: polynomial objective, bounds", "AutoDiffCost",
                 [] {
                   auto p = make_problem(Vector::Zero(5), vec({1.0, 2.0, 3.0, 4.0, 5.0}),
                                         Vector::Constant(5, 2.0));
                   p->add_cost(ad_cost<5, Hs45>("f"));
                   p->finalize();
                   return p;
                 },
                 1.0, vec({1.0, 2.0, 3.0, 4.0, 5.0})});
}

}  // namespace ppfc::testing::hs::detail
