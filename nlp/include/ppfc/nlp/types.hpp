#pragma once
// Basic types of the NLP layer.
#include <Eigen/Core>

#include <limits>
#include <stdexcept>
#include <string>

namespace ppfc::nlp {

// Index type of every sparse structure; the same as Ipopt's so its arrays need no copy.
using Index = int;
using Vector = Eigen::VectorXd;
using Matrix = Eigen::MatrixXd;
using VectorRef = Eigen::Ref<Vector>;
using ConstVectorRef = Eigen::Ref<const Vector>;
using MatrixRef = Eigen::Ref<Matrix>;

// Infinite bound. Any bound with |value| >= kInfinity is treated as absent.
inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Thrown for an ill-formed problem description (sizes, bounds, names, sparsity).
class ProblemError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Thrown when a callback returns NaN/Inf or is evaluated at a non-finite point.
class EvaluationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Which second-order information a solver asks of a problem.
enum class HessianMode {
  kExact,        // Hessian of the Lagrangian, exact
  kGaussNewton,  // 2 J^T W J for least-squares terms, exact curvature elsewhere
  kNone,         // none: the solver builds a quasi-Newton approximation
};

const char* to_string(HessianMode mode);

}  // namespace ppfc::nlp
