#pragma once
// A hand-written convex QP as an nlp::Problem, for gpsqp's tests and benchmarks:
//   min 1/2 x'Px + q'x  s.t.  gl <= A x <= gu,  xl <= x <= xu
// with the sparsity of A and of the lower triangle of P taken from their nonzeros.
#include <random>
#include <utility>
#include <vector>

#include "ppfc/nlp/problem.hpp"
#include "ppfc/nlp/sparsity.hpp"

namespace ppfc::testing {

class QpProblem final : public nlp::Problem {
 public:
  QpProblem(nlp::Matrix p, nlp::Vector q, nlp::Matrix a, nlp::Vector gl, nlp::Vector gu,
            nlp::Vector xl, nlp::Vector xu, nlp::Vector x0)
      : p_(std::move(p)), q_(std::move(q)), a_(std::move(a)) {
    const auto n = static_cast<nlp::Index>(q_.size());
    const auto m = static_cast<nlp::Index>(a_.rows());
    s_.num_variables = n;
    s_.num_constraints = m;
    s_.x_lower = std::move(xl);
    s_.x_upper = std::move(xu);
    s_.g_lower = std::move(gl);
    s_.g_upper = std::move(gu);
    s_.x_initial = std::move(x0);
    s_.linear_constraint = std::vector<bool>(static_cast<std::size_t>(m), true);
    s_.jacobian.rows = m;
    s_.jacobian.cols = n;
    s_.jacobian.col_ptr.push_back(0);
    for (nlp::Index j = 0; j < n; ++j) {
      for (nlp::Index i = 0; i < m; ++i) {
        if (a_(i, j) != 0.0) s_.jacobian.add(i, j);
      }
      s_.jacobian.col_ptr.push_back(s_.jacobian.nnz());
    }
    s_.hessian_exact.rows = s_.hessian_exact.cols = n;
    s_.hessian_exact.col_ptr.push_back(0);
    for (nlp::Index j = 0; j < n; ++j) {
      for (nlp::Index i = j; i < n; ++i) {
        if (p_(i, j) != 0.0) s_.hessian_exact.add(i, j);
      }
      s_.hessian_exact.col_ptr.push_back(s_.hessian_exact.nnz());
    }
    s_.hessian_gauss_newton = s_.hessian_exact;
    s_.has_exact_hessian = true;
    s_.has_gauss_newton_hessian = true;
  }

  const nlp::ProblemStructure& structure() const override { return s_; }
  // Declares stages (nlp/stages.hpp): the variables per stage, rows to their last stage.
  void set_stages(std::vector<std::vector<nlp::Index>> variables,
                  std::vector<nlp::Index> global = {}) {
    stages_.variables = std::move(variables);
    stages_.global = std::move(global);
    nlp::assign_rows_to_stages(stages_, s_);
    nlp::validate_stage_structure(stages_, s_);
  }
  const nlp::StageStructure* stage_structure() const override {
    return stages_.variables.empty() ? nullptr : &stages_;
  }
  nlp::ProblemStructure& mutable_structure() { return s_; }
  nlp::Vector& linear_term() { return q_; }
  const nlp::Matrix& hessian() const { return p_; }
  nlp::Matrix& mutable_hessian() { return p_; }
  const nlp::Matrix& constraint_matrix() const { return a_; }

  double objective(const nlp::ConstVectorRef& x) override {
    return 0.5 * x.dot(p_ * x) + q_.dot(x);
  }
  void gradient(const nlp::ConstVectorRef& x, nlp::VectorRef grad) override {
    grad.noalias() = p_ * x;
    grad += q_;
  }
  void constraints(const nlp::ConstVectorRef& x, nlp::VectorRef g) override {
    g.noalias() = a_ * x;
  }
  void jacobian_values(const nlp::ConstVectorRef&, nlp::VectorRef values) override {
    for (nlp::Index k = 0; k < s_.jacobian.nnz(); ++k) {
      values[k] = a_(s_.jacobian.row[static_cast<std::size_t>(k)],
                     s_.jacobian.col[static_cast<std::size_t>(k)]);
    }
  }
  void hessian_values(nlp::HessianMode, const nlp::ConstVectorRef&, double sigma,
                      const nlp::ConstVectorRef&, nlp::VectorRef values) override {
    for (nlp::Index k = 0; k < s_.hessian_exact.nnz(); ++k) {
      values[k] = sigma * p_(s_.hessian_exact.row[static_cast<std::size_t>(k)],
                             s_.hessian_exact.col[static_cast<std::size_t>(k)]);
    }
  }

 private:
  nlp::Matrix p_;
  nlp::Vector q_;
  nlp::Matrix a_;
  nlp::ProblemStructure s_;
  nlp::StageStructure stages_;
};

}  // namespace ppfc::testing
