#pragma once
// Derivatives of expressions and their compilation into a flat instruction tape.
//
// Derivatives are symbolic: gradient() runs the reverse (adjoint) sweep over the graph
// and returns the adjoints as expressions, so a second sweep over one gradient entry
// gives a row of the Hessian (reverse over reverse, as symbolic differentiation of the
// reverse sweep). Zero adjoints are never built, so the sparsity of a gradient, a
// Jacobian or a Hessian is the exact structural one.
//
// A Tape compiles any number of output expressions once into a sequence of instructions
// over one work array (inputs x, p, w; constants; one slot per instruction), merging
// identical subexpressions (same operation on the same slots). Evaluation copies the
// inputs in, runs the instructions and copies the outputs out: no allocation. External
// functions (expr_external.hpp) are one instruction each for their value and their
// Jacobian, writing into the work array where the nodes that read them find them.
#include <cstdint>
#include <memory>
#include <unordered_map>
#include <vector>

#include "ppfc/nlp/expr.hpp"
#include "ppfc/nlp/sparsity.hpp"
#include "ppfc/nlp/types.hpp"

namespace ppfc::nlp {

class ExternalFunction;
struct ExternalCall;

// Nonzero entries of a symbolic gradient, sorted by variable index.
struct SparseGradient {
  std::vector<int> index;
  std::vector<Expr> value;
};

// d y / d x_j for every decision variable x_j that y structurally depends on.
SparseGradient gradient(const Expr& y);
// True if e contains a decision variable (so e is not constant in x).
bool depends_on_variables(const Expr& e);

// Lower triangle of the Hessian of sum_k w_k y_k (w_k: multiplier symbol k), entries as
// (row, col, expression) with row >= col, sorted by row then column.
struct SparseHessian {
  std::vector<int> row, col;
  std::vector<Expr> value;
};
SparseHessian lagrangian_hessian(const std::vector<Expr>& y);

class Tape {
 public:
  Tape() = default;
  // Compiles `outputs` for inputs x (num_variables), p (num_parameters) and w
  // (num_multipliers); throws std::invalid_argument for a symbol out of range.
  Tape(const std::vector<Expr>& outputs, int num_variables, int num_parameters,
       int num_multipliers);

  // out[k] = outputs[k](x, p, w). Pointers may be null when the size is zero.
  void evaluate(const double* x, const double* p, const double* w, double* out);

  std::size_t instructions() const { return code_.size(); }
  std::size_t outputs() const { return out_slot_.size(); }

 private:
  struct Instruction {
    ExprOp op;
    int a, b;
    double c;
  };
  // An external call: its function, argument slots, input buffer and the first slots of
  // its value and Jacobian (row-major) blocks in the work array (-1: not used).
  struct CallRecord {
    std::shared_ptr<ExternalFunction> function;
    std::vector<int> arg_slot;
    std::vector<double> u;
    std::size_t num_outputs = 0;
    int value_slot = -1, jacobian_slot = -1;
  };
  static CallRecord make_record(const ExternalCall& c,
                                const std::unordered_map<const ExprNode*, int>& slot);
  static void call_external(CallRecord& r, ExprOp op, double* v);
  int nx_ = 0, np_ = 0, nw_ = 0;
  int first_temp_ = 0;  // slot of the first instruction's result
  std::vector<Instruction> code_;
  std::vector<double> work_;
  std::vector<int> out_slot_;
  std::vector<CallRecord> calls_;
};

}  // namespace ppfc::nlp
