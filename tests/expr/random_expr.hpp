#pragma once
// Random expressions over every elementary function, each paired with its value
// computed independently in double (std:: functions), for the derivative and tape tests.
#include <cmath>
#include <functional>
#include <random>
#include <vector>

#include "ppfc/nlp/expr.hpp"
#include "ppfc/nlp/types.hpp"

namespace ppfc::nlp::test {

struct Pair {
  Expr e;
  std::function<double(const Vector&)> f;
};

// The elementary functions, each applied where it is smooth at random points (arguments
// shifted into the domain; abs, min and max away from their kinks almost surely).
inline constexpr int kFunctions = 21;

class RandomExpressions {
 public:
  // smooth: without min and max, whose second derivatives vanish on one side of the kink.
  RandomExpressions(int num_variables, unsigned seed, bool smooth = false)
      : n_(num_variables), rng_(seed), smooth_(smooth) {
    // One node per variable, as Opti makes them (x0 - x0 then cancels structurally).
    for (int j = 0; j < n_; ++j) vars_.push_back(Expr::variable(j));
  }

  Pair leaf() {
    const int j = std::uniform_int_distribution<int>(0, n_ - 1)(rng_);
    return {vars_[static_cast<std::size_t>(j)], [j](const Vector& x) { return x[j]; }};
  }
  // Function k applied to random subexpressions of the given depth.
  Pair apply(int k, int depth) {
    Pair a = make(depth), b = make(depth);
    auto fa = a.f, fb = b.f;
    switch (k) {
      case 0:
        return {a.e + b.e, [=](const Vector& x) { return fa(x) + fb(x); }};
      case 1:
        return {a.e - b.e, [=](const Vector& x) { return fa(x) - fb(x); }};
      case 2:
        return {a.e * b.e, [=](const Vector& x) { return fa(x) * fb(x); }};
      case 3:
        return {a.e / (2.0 + sin(b.e)),
                [=](const Vector& x) { return fa(x) / (2.0 + std::sin(fb(x))); }};
      case 4:
        return {-a.e, [=](const Vector& x) { return -fa(x); }};
      case 5:
        return {pow(1.5 + tanh(a.e), 2.5),
                [=](const Vector& x) { return std::pow(1.5 + std::tanh(fa(x)), 2.5); }};
      case 6:
        return {pow(1.5 + tanh(a.e), cos(b.e)),
                [=](const Vector& x) { return std::pow(1.5 + std::tanh(fa(x)), std::cos(fb(x))); }};
      case 7:
        return {sqrt(1.0 + square(a.e)),
                [=](const Vector& x) { return std::sqrt(1.0 + fa(x) * fa(x)); }};
      case 8:
        return {exp(0.3 * a.e), [=](const Vector& x) { return std::exp(0.3 * fa(x)); }};
      case 9:
        return {log(2.0 + sin(a.e)),
                [=](const Vector& x) { return std::log(2.0 + std::sin(fa(x))); }};
      case 10:
        return {sin(a.e), [=](const Vector& x) { return std::sin(fa(x)); }};
      case 11:
        return {cos(a.e), [=](const Vector& x) { return std::cos(fa(x)); }};
      case 12:
        return {tan(0.3 * sin(a.e)),
                [=](const Vector& x) { return std::tan(0.3 * std::sin(fa(x))); }};
      case 13:
        return {atan(a.e), [=](const Vector& x) { return std::atan(fa(x)); }};
      case 14:
        return {atan2(a.e, 2.0 + square(b.e)),
                [=](const Vector& x) { return std::atan2(fa(x), 2.0 + fb(x) * fb(x)); }};
      case 15:
        return {tanh(a.e), [=](const Vector& x) { return std::tanh(fa(x)); }};
      case 16:
        return {square(a.e), [=](const Vector& x) { return fa(x) * fa(x); }};
      case 17:
        return {abs(a.e), [=](const Vector& x) { return std::abs(fa(x)); }};
      case 18:
        return {min(a.e, b.e), [=](const Vector& x) { return std::min(fa(x), fb(x)); }};
      case 19:
        return {max(a.e, b.e), [=](const Vector& x) { return std::max(fa(x), fb(x)); }};
      default:
        return {pow(a.e, 3.0) * 0.5, [=](const Vector& x) { return 0.5 * std::pow(fa(x), 3.0); }};
    }
  }
  Pair make(int depth) {
    if (depth <= 0) return leaf();
    int k = std::uniform_int_distribution<int>(0, kFunctions - 1)(rng_);
    while (smooth_ && (k == 18 || k == 19))
      k = std::uniform_int_distribution<int>(0, kFunctions - 1)(rng_);
    return apply(k, depth - 1);
  }

 private:
  int n_;
  std::mt19937 rng_;
  bool smooth_;
  std::vector<Expr> vars_;
};

}  // namespace ppfc::nlp::test
