#include "hs_common.hpp"

#include <algorithm>
#include <cctype>
#include <stdexcept>

namespace ppfc::testing::hs::detail {

std::unique_ptr<nlp::CompositeProblem> make_problem(Vector lower, Vector upper, Vector x0) {
  auto p = std::make_unique<nlp::CompositeProblem>();
  p->add_variables(nlp::VariableSet("x", std::move(lower), std::move(upper), std::move(x0)));
  return p;
}

std::unique_ptr<nlp::CompositeProblem> make_problem(Vector x0) {
  const Index n = x0.size();
  return make_problem(Vector::Constant(n, -kInfinity), Vector::Constant(n, kInfinity),
                      std::move(x0));
}

HsProblem make_entry(int number, std::string classification, std::string formulation, double f_star,
                     std::function<void(nlp::CompositeProblem&)> terms, Vector lower, Vector upper,
                     Vector x0, std::optional<Vector> x_star) {
  HsProblem entry;
  entry.name = "HS" + std::to_string(number);
  entry.number = number;
  entry.classification = std::move(classification);
  entry.formulation = std::move(formulation);
  entry.build = [terms = std::move(terms), lower = std::move(lower), upper = std::move(upper),
                 x0 = std::move(x0)] {
    auto p = make_problem(lower, upper, x0);
    terms(*p);
    p->finalize();
    return p;
  };
  entry.f_star = f_star;
  entry.x_star = std::move(x_star);
  return entry;
}

// --- QuadraticCost -------------------------------------------------------------------

QuadraticCost::QuadraticCost(std::string name, Matrix hessian, Vector linear, double constant)
    : CostTerm(std::move(name), {"x"}),
      h_(std::move(hessian)),
      c_(std::move(linear)),
      d_(constant) {
  if (h_.rows() != h_.cols() || h_.rows() != c_.size() || !h_.isApprox(h_.transpose())) {
    throw nlp::ProblemError("quadratic cost '" + this->name() +
                            "': H must be square, symmetric and match c");
  }
  for (Index c = 0; c < h_.cols(); ++c) {
    for (Index r = c; r < h_.rows(); ++r) {
      if (h_(r, c) != 0.0) {
        rows_.push_back(r);
        cols_.push_back(c);
      }
    }
  }
  hx_.setZero(h_.rows());
}

void QuadraticCost::on_bind() {
  if (local_size() != h_.rows()) {
    throw nlp::ProblemError("quadratic cost '" + name() + "' has " + std::to_string(h_.rows()) +
                            " variables but depends on " + std::to_string(local_size()));
  }
}

double QuadraticCost::value(const ConstVectorRef& x) {
  hx_.noalias() = h_ * x;
  return 0.5 * x.dot(hx_) + c_.dot(x) + d_;
}

void QuadraticCost::gradient(const ConstVectorRef& x, VectorRef grad) {
  grad.noalias() = h_ * x;
  grad += c_;
}

SparsityPattern QuadraticCost::hessian_sparsity() const {
  SparsityPattern p;
  p.rows = p.cols = static_cast<Index>(h_.rows());
  for (std::size_t k = 0; k < rows_.size(); ++k) p.add(rows_[k], cols_[k]);
  return p;
}

void QuadraticCost::hessian_values(const ConstVectorRef&, double factor, VectorRef values) {
  for (std::size_t k = 0; k < rows_.size(); ++k) {
    values[static_cast<Index>(k)] = factor * h_(rows_[k], cols_[k]);
  }
}

// --- LinearConstraints ---------------------------------------------------------------

LinearConstraints::LinearConstraints(std::string name, Matrix a, Vector lower, Vector upper)
    : ConstraintSet(std::move(name), static_cast<Index>(a.rows()), {"x"}),
      a_(std::move(a)),
      lower_(std::move(lower)),
      upper_(std::move(upper)) {
  if (lower_.size() != a_.rows() || upper_.size() != a_.rows()) {
    throw nlp::ProblemError("linear constraints '" + this->name() + "': bounds do not match A");
  }
  for (Index r = 0; r < a_.rows(); ++r) {
    for (Index c = 0; c < a_.cols(); ++c) {
      if (a_(r, c) != 0.0) {
        rows_.push_back(r);
        cols_.push_back(c);
      }
    }
  }
}

void LinearConstraints::bounds(VectorRef lower, VectorRef upper) const {
  lower = lower_;
  upper = upper_;
}

void LinearConstraints::evaluate(const ConstVectorRef& x, VectorRef g) {
  g.noalias() = a_ * x;
}

SparsityPattern LinearConstraints::jacobian_sparsity() const {
  SparsityPattern p;
  p.rows = static_cast<Index>(a_.rows());
  p.cols = static_cast<Index>(a_.cols());
  for (std::size_t k = 0; k < rows_.size(); ++k) p.add(rows_[k], cols_[k]);
  return p;
}

void LinearConstraints::jacobian_values(const ConstVectorRef&, VectorRef values) {
  for (std::size_t k = 0; k < rows_.size(); ++k) {
    values[static_cast<Index>(k)] = a_(rows_[k], cols_[k]);
  }
}

// --- AffineResidual ------------------------------------------------------------------

AffineResidual::AffineResidual(std::string name, Matrix a, Vector b, double weight)
    : LeastSquaresTerm(std::move(name), static_cast<Index>(a.rows()), {"x"}),
      a_(std::move(a)),
      b_(std::move(b)) {
  if (b_.size() != a_.rows()) {
    throw nlp::ProblemError("affine residual '" + this->name() + "': b does not match A");
  }
  set_weight(weight);
  for (Index c = 0; c < a_.cols(); ++c) {
    for (Index r = 0; r < a_.rows(); ++r) {
      if (a_(r, c) != 0.0) {
        rows_.push_back(r);
        cols_.push_back(c);
      }
    }
  }
}

void AffineResidual::residual(const ConstVectorRef& x, VectorRef r) {
  r.noalias() = a_ * x;
  r -= b_;
}

SparsityPattern AffineResidual::residual_jacobian_sparsity() const {
  SparsityPattern p;
  p.rows = static_cast<Index>(a_.rows());
  p.cols = static_cast<Index>(a_.cols());
  for (std::size_t k = 0; k < rows_.size(); ++k) p.add(rows_[k], cols_[k]);
  return p;
}

void AffineResidual::residual_jacobian_values(const ConstVectorRef&, VectorRef values) {
  for (std::size_t k = 0; k < rows_.size(); ++k) {
    values[static_cast<Index>(k)] = a_(rows_[k], cols_[k]);
  }
}

}  // namespace ppfc::testing::hs::detail

// --- registry ----------------------------------------------------------------------------

namespace ppfc::testing::hs {

const std::vector<HsProblem>& hs_problems() {
  static const std::vector<HsProblem> problems = [] {
    std::vector<HsProblem> all;
    detail::add_unconstrained(all);
    detail::add_equality(all);
    detail::add_linear(all);
    detail::add_mixed(all);
    detail::add_small(all);
    detail::add_medium(all);
    detail::add_scaled(all);
    detail::add_scaled_large(all);
    std::sort(all.begin(), all.end(),
              [](const HsProblem& a, const HsProblem& b) { return a.number < b.number; });
    return all;
  }();
  return problems;
}

const HsProblem& find_hs_problem(std::string_view name) {
  std::string digits(name);
  std::transform(digits.begin(), digits.end(), digits.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (digits.rfind("hs", 0) == 0) digits.erase(0, 2);
  const bool numeric = !digits.empty() && std::all_of(digits.begin(), digits.end(), [](char c) {
    return std::isdigit(static_cast<unsigned char>(c)) != 0;
  });
  if (numeric && digits.size() <= 4) {
    const int number = std::stoi(digits);
    for (const auto& p : hs_problems()) {
      if (p.number == number) return p;
    }
  }
  std::string known;
  for (const auto& p : hs_problems()) known += (known.empty() ? "" : ", ") + p.name;
  throw std::invalid_argument("unknown Hock-Schittkowski problem '" + std::string(name) +
                              "'; known: " + known);
}

}  // namespace ppfc::testing::hs
