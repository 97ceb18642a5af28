// Symbolic reverse sweeps and the instruction tape.
#include "ppfc/nlp/expr_tape.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "ppfc/nlp/expr_external.hpp"

namespace ppfc::nlp {

double apply_unary(ExprOp op, double a, double c);  // expr.cpp
double apply_binary(ExprOp op, double a, double b);

namespace {

// Nodes reachable from the roots, children before parents.
std::vector<Expr> post_order(const std::vector<Expr>& roots) {
  std::vector<Expr> order;
  std::unordered_map<const ExprNode*, bool> seen;  // false: entered, true: emitted
  std::vector<std::pair<Expr, bool>> stack;
  for (auto it = roots.rbegin(); it != roots.rend(); ++it) stack.emplace_back(*it, false);
  while (!stack.empty()) {
    auto [e, expanded] = stack.back();
    stack.pop_back();
    if (expanded) {
      order.push_back(e);
      continue;
    }
    if (seen.count(e.get()) != 0) continue;
    seen[e.get()] = true;
    stack.emplace_back(e, true);
    const int n = arity(e.op());
    if (n == 2) stack.emplace_back(e.b(), false);
    if (n >= 1) stack.emplace_back(e.a(), false);
    if (e.node().call) {
      const std::vector<Expr>& args = e.node().call->args;
      for (auto it = args.rbegin(); it != args.rend(); ++it) stack.emplace_back(*it, false);
    }
  }
  return order;
}

// The partial derivatives of node e with respect to its operands.
void partials(const Expr& e, Expr& da, Expr& db) {
  const Expr a = arity(e.op()) >= 1 ? e.a() : Expr();
  const Expr b = arity(e.op()) == 2 ? e.b() : Expr();
  switch (e.op()) {
    case ExprOp::kAdd:
      da = 1.0;
      db = 1.0;
      return;
    case ExprOp::kSub:
      da = 1.0;
      db = -1.0;
      return;
    case ExprOp::kMul:
      da = b;
      db = a;
      return;
    case ExprOp::kDiv:
      da = 1.0 / b;
      db = -e / b;
      return;
    case ExprOp::kNeg:
      da = -1.0;
      return;
    case ExprOp::kPowConst: {
      const double c = e.node().value;
      da = c * pow(a, c - 1.0);
      return;
    }
    case ExprOp::kPow:
      da = b * pow(a, b - 1.0);
      db = e * log(a);
      return;
    case ExprOp::kSqrt:
      da = 0.5 / e;
      return;
    case ExprOp::kExp:
      da = e;
      return;
    case ExprOp::kLog:
      da = 1.0 / a;
      return;
    case ExprOp::kSin:
      da = cos(a);
      return;
    case ExprOp::kCos:
      da = -sin(a);
      return;
    case ExprOp::kTan:
      da = 1.0 + square(e);
      return;
    case ExprOp::kAtan:
      da = 1.0 / (1.0 + square(a));
      return;
    case ExprOp::kAtan2: {
      const Expr r2 = square(a) + square(b);
      da = b / r2;
      db = -a / r2;
      return;
    }
    case ExprOp::kTanh:
      da = 1.0 - square(e);
      return;
    case ExprOp::kSquare:
      da = 2.0 * a;
      return;
    case ExprOp::kAbs:
      da = sign(a);
      return;
    case ExprOp::kMin:
      da = step(b - a);
      db = 1.0 - da;
      return;
    case ExprOp::kMax:
      da = step(a - b);
      db = 1.0 - da;
      return;
    default:
      da = 0.0;
      db = 0.0;
      return;  // sign, step: piecewise constant
  }
}

// Chain rule through an external output k: adjoint(u_j) += adjoint(y_k) dF_k/du_j.
void propagate_external(const Expr& e, const Expr& adjoint_e,
                        const std::unordered_map<const ExprNode*, std::size_t>& position,
                        std::vector<Expr>& adjoint, std::vector<bool>& reached) {
  const ExprNode& n = e.node();
  if (n.op == ExprOp::kExternalJacobian) {
    throw std::logic_error("external function '" + n.call->function->name() +
                           "' has no second derivatives (use the Gauss-Newton Hessian)");
  }
  const std::vector<Expr>& args = n.call->args;
  for (std::size_t j = 0; j < args.size(); ++j) {
    if (!n.call->function->jacobian_nonzero(n.index, static_cast<int>(j))) continue;
    const Expr d = adjoint_e * Expr::external(n.call, n.index, static_cast<int>(j));
    const std::size_t ia = position.at(args[j].get());
    adjoint[ia] = reached[ia] ? adjoint[ia] + d : d;
    reached[ia] = true;
  }
}

}  // namespace

SparseGradient gradient(const Expr& y) {
  const std::vector<Expr> order = post_order({y});
  std::unordered_map<const ExprNode*, std::size_t> position;
  position.reserve(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) position[order[k].get()] = k;
  std::vector<Expr> adjoint(order.size(), Expr(0.0));
  std::vector<bool> reached(order.size(), false);
  adjoint.back() = 1.0;
  reached.back() = true;
  std::vector<std::pair<int, Expr>> found;
  for (std::size_t k = order.size(); k-- > 0;) {
    if (!reached[k] || adjoint[k].is_zero()) continue;
    const Expr& e = order[k];
    if (e.node().call) {
      propagate_external(e, adjoint[k], position, adjoint, reached);
      continue;
    }
    const int n = arity(e.op());
    if (n == 0) {
      if (e.op() == ExprOp::kVariable) found.emplace_back(e.node().index, adjoint[k]);
      continue;
    }
    Expr da, db;
    partials(e, da, db);
    const std::size_t ia = position.at(e.node().a.get());
    adjoint[ia] = reached[ia] ? adjoint[ia] + adjoint[k] * da : adjoint[k] * da;
    reached[ia] = true;
    if (n == 2) {
      const std::size_t ib = position.at(e.node().b.get());
      adjoint[ib] = reached[ib] ? adjoint[ib] + adjoint[k] * db : adjoint[k] * db;
      reached[ib] = true;
    }
  }
  // Two leaves with the same index (a variable built twice) add up.
  std::sort(found.begin(), found.end(),
            [](const auto& l, const auto& r) { return l.first < r.first; });
  SparseGradient g;
  for (auto& [j, d] : found) {
    if (!g.index.empty() && g.index.back() == j) {
      g.value.back() = g.value.back() + d;
    } else {
      g.index.push_back(j);
      g.value.push_back(d);
    }
  }
  // Sums can cancel to a structural zero (x - x); drop those.
  SparseGradient nz;
  for (std::size_t k = 0; k < g.index.size(); ++k) {
    if (g.value[k].is_zero()) continue;
    nz.index.push_back(g.index[k]);
    nz.value.push_back(g.value[k]);
  }
  return nz;
}

bool depends_on_variables(const Expr& e) {
  for (const Expr& n : post_order({e})) {
    if (n.op() == ExprOp::kVariable) return true;
  }
  return false;
}

SparseHessian lagrangian_hessian(const std::vector<Expr>& y) {
  std::vector<Expr> terms;
  for (std::size_t k = 0; k < y.size(); ++k) {
    terms.push_back(Expr::multiplier(static_cast<int>(k)) * y[k]);
  }
  const SparseGradient g = gradient(sum(terms));
  SparseHessian h;
  for (std::size_t r = 0; r < g.index.size(); ++r) {
    const SparseGradient row = gradient(g.value[r]);
    for (std::size_t k = 0; k < row.index.size() && row.index[k] <= g.index[r]; ++k) {
      h.row.push_back(g.index[r]);
      h.col.push_back(row.index[k]);
      h.value.push_back(row.value[k]);
    }
  }
  return h;
}

// --- the tape -------------------------------------------------------------------------
namespace {
struct Key {
  ExprOp op;
  int a, b;
  std::uint64_t c;
  bool operator==(const Key&) const = default;
};
struct KeyHash {
  std::size_t operator()(const Key& k) const {
    std::size_t h = static_cast<std::size_t>(k.op);
    h = h * 1000003u ^ static_cast<std::size_t>(k.a);
    h = h * 1000003u ^ static_cast<std::size_t>(k.b);
    h = h * 1000003u ^ static_cast<std::size_t>(k.c);
    return h;
  }
};
}  // namespace

Tape::Tape(const std::vector<Expr>& outputs, int num_variables, int num_parameters,
           int num_multipliers)
    : nx_(num_variables), np_(num_parameters), nw_(num_multipliers) {
  const std::vector<Expr> order = post_order(outputs);
  std::unordered_map<const ExprNode*, int> slot;
  std::unordered_map<std::uint64_t, int> constant_slot;
  std::unordered_map<Key, int, KeyHash> merged;
  std::vector<double> constants;
  std::vector<Instruction> code;
  std::vector<int> code_node;  // instruction -> its own temporary number
  const int inputs = nx_ + np_ + nw_;
  // Constants and temporaries are numbered apart first (constants come after the
  // inputs, temporaries after the constants), then resolved.
  constexpr int kTempBit = 1 << 30;
  auto leaf_slot = [&](const Expr& e) {
    const ExprNode& n = e.node();
    auto check = [&](int size, const char* what) {
      if (n.index < 0 || n.index >= size) {
        throw std::invalid_argument(std::string("tape: ") + what + " index " +
                                    std::to_string(n.index) + " out of range (" +
                                    std::to_string(size) + ")");
      }
    };
    switch (n.op) {
      case ExprOp::kVariable:
        check(nx_, "variable");
        return n.index;
      case ExprOp::kParameter:
        check(np_, "parameter");
        return nx_ + n.index;
      case ExprOp::kMultiplier:
        check(nw_, "multiplier");
        return nx_ + np_ + n.index;
      default: {
        const std::uint64_t bits = std::bit_cast<std::uint64_t>(n.value);
        auto [it, added] =
            constant_slot.try_emplace(bits, inputs + static_cast<int>(constants.size()));
        if (added) constants.push_back(n.value);
        return it->second;
      }
    }
  };
  // External outputs live in blocks after the temporaries (numbered apart, kBlockBit):
  // the call instruction writes them there, their nodes read them in place.
  constexpr int kBlockBit = 1 << 29;
  int block_size = 0;
  std::unordered_map<const ExternalCall*, int> record_of;
  std::vector<CallRecord> calls;
  for (const Expr& e : order) {
    if (const ExternalCall* c = e.node().call.get()) {
      auto [rit, radded] = record_of.try_emplace(c, static_cast<int>(calls.size()));
      if (radded) calls.push_back(make_record(*c, slot));
      CallRecord& r = calls[static_cast<std::size_t>(rit->second)];
      const bool jacobian = e.op() == ExprOp::kExternalJacobian;
      int& first = jacobian ? r.jacobian_slot : r.value_slot;
      if (first < 0) {  // the first use: the call, after its arguments (post order)
        first = kBlockBit | block_size;
        block_size += static_cast<int>(jacobian ? r.u.size() * r.num_outputs : r.num_outputs);
        code.push_back({e.op(), rit->second, -1, 0.0});
      }
      const int entry = jacobian ? e.node().index * static_cast<int>(r.u.size()) + e.node().column
                                 : e.node().index;
      slot[e.get()] = first + entry;
      continue;
    }
    const int n = arity(e.op());
    if (n == 0) {
      slot[e.get()] = leaf_slot(e);
      continue;
    }
    Key key{e.op(), slot.at(e.node().a.get()), n == 2 ? slot.at(e.node().b.get()) : -1,
            e.op() == ExprOp::kPowConst ? std::bit_cast<std::uint64_t>(e.node().value) : 0u};
    auto [it, added] = merged.try_emplace(key, kTempBit | static_cast<int>(code.size()));
    if (added) code.push_back({key.op, key.a, key.b, e.node().value});
    slot[e.get()] = it->second;
  }
  first_temp_ = inputs + static_cast<int>(constants.size());
  const int first_block = first_temp_ + static_cast<int>(code.size());
  auto resolve = [&](int s) {
    if ((s & kTempBit) != 0) return first_temp_ + (s & ~kTempBit);
    if ((s & kBlockBit) != 0) return first_block + (s & ~kBlockBit);
    return s;
  };
  for (Instruction& ins : code) {
    if (ins.op == ExprOp::kExternal || ins.op == ExprOp::kExternalJacobian) continue;
    ins.a = resolve(ins.a);
    if (ins.b >= 0) ins.b = resolve(ins.b);
  }
  for (CallRecord& r : calls) {
    for (int& s : r.arg_slot) s = resolve(s);
    if (r.value_slot >= 0) r.value_slot = resolve(r.value_slot);
    if (r.jacobian_slot >= 0) r.jacobian_slot = resolve(r.jacobian_slot);
  }
  code_ = std::move(code);
  calls_ = std::move(calls);
  work_.assign(static_cast<std::size_t>(first_block + block_size), 0.0);
  std::copy(constants.begin(), constants.end(), work_.begin() + inputs);
  for (const Expr& e : outputs) out_slot_.push_back(resolve(slot.at(e.get())));
}

Tape::CallRecord Tape::make_record(const ExternalCall& c,
                                   const std::unordered_map<const ExprNode*, int>& slot) {
  CallRecord r;
  r.function = c.function;
  for (const Expr& arg : c.args) r.arg_slot.push_back(slot.at(arg.get()));
  r.u.assign(static_cast<std::size_t>(c.function->num_inputs()), 0.0);
  r.num_outputs = static_cast<std::size_t>(c.function->num_outputs());
  return r;
}

// F's value or Jacobian at the arguments' slots, written into its block of the work array.
void Tape::call_external(CallRecord& r, ExprOp op, double* v) {
  for (std::size_t j = 0; j < r.arg_slot.size(); ++j) r.u[j] = v[r.arg_slot[j]];
  if (op == ExprOp::kExternalJacobian) {
    r.function->jacobian(r.u.data(), v + r.jacobian_slot);
  } else {
    r.function->eval(r.u.data(), v + r.value_slot);
  }
}

void Tape::evaluate(const double* x, const double* p, const double* w, double* out) {
  double* v = work_.data();
  // (Null pointers with size zero must not reach memmove.)
  if (nx_ > 0) std::copy(x, x + nx_, v);
  if (np_ > 0) std::copy(p, p + np_, v + nx_);
  if (nw_ > 0) std::copy(w, w + nw_, v + nx_ + np_);
  double* t = v + first_temp_;
  for (const Instruction& ins : code_) {
    if (ins.op == ExprOp::kExternal || ins.op == ExprOp::kExternalJacobian) {
      call_external(calls_[static_cast<std::size_t>(ins.a)], ins.op, v);
      *t++ = 0.0;
      continue;
    }
    const double a = v[ins.a];
    switch (ins.op) {
      case ExprOp::kAdd:
        *t = a + v[ins.b];
        break;
      case ExprOp::kSub:
        *t = a - v[ins.b];
        break;
      case ExprOp::kMul:
        *t = a * v[ins.b];
        break;
      case ExprOp::kDiv:
        *t = a / v[ins.b];
        break;
      case ExprOp::kNeg:
        *t = -a;
        break;
      case ExprOp::kSquare:
        *t = a * a;
        break;
      case ExprOp::kPow:
      case ExprOp::kAtan2:
      case ExprOp::kMin:
      case ExprOp::kMax:
        *t = apply_binary(ins.op, a, v[ins.b]);
        break;
      default:
        *t = apply_unary(ins.op, a, ins.c);
        break;
    }
    ++t;
  }
  for (std::size_t k = 0; k < out_slot_.size(); ++k) out[k] = v[out_slot_[k]];
}

}  // namespace ppfc::nlp
