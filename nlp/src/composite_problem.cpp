#include "ppfc/nlp/composite_problem.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <set>
#include <sstream>
#include <utility>

namespace ppfc::nlp {

namespace {
std::string describe(const Component& c, const char* kind) {
  return std::string(kind) + " '" + c.name() + "'";
}

// Bounds of a variable set, checked with the set named (validate_structure would only
// give a global index).
void check_variable_bounds(const std::string& set, const ConstVectorRef& lower,
                           const ConstVectorRef& upper) {
  for (Index i = 0; i < lower.size(); ++i) {
    const double lo = lower[i], up = upper[i];
    if (std::isnan(lo) || std::isnan(up) || lo > up || lo == kInfinity || up == -kInfinity) {
      std::ostringstream os;
      os << "variable set '" << set << "': bound " << i << " is invalid [" << lo << ", " << up
         << "]";
      throw ProblemError(os.str());
    }
  }
}
// The one traversal of the Hessian's blocks behind hessian_values and hessian_dense: every
// constraint set's (weighted by its multipliers) and, unless sigma is 0, every active cost
// term's (weighted by sigma). `gather(b)` loads a binding's local x; `add_whole(b, term)`
// may add a cost term's block itself (returns true: done); every other block's values are
// evaluated into the binding's buffer and handed to `add(b, pos, values)`.
template <class Binding, class Gather, class AddWhole, class Add>
void visit_hessian_blocks(std::vector<Binding>& constraint_bindings,
                          std::vector<Binding>& cost_bindings, bool exact, double sigma,
                          const ConstVectorRef& lambda, Gather&& gather, AddWhole&& add_whole,
                          Add&& add) {
  for (auto& b : constraint_bindings) {
    auto* set = static_cast<ConstraintSet*>(b.component);
    auto& pos = exact ? b.hess_exact_pos : b.hess_gn_pos;
    if (pos.empty()) continue;
    auto& local = exact ? b.hess_exact_local : b.hess_gn_local;
    gather(b);
    b.lambda_local = lambda.segment(b.row_offset, set->rows());
    set->hessian_values(b.x_local, b.lambda_local, local);
    add(b, pos, local);
  }
  if (sigma == 0.0) return;
  for (auto& b : cost_bindings) {
    auto* term = static_cast<CostTerm*>(b.component);
    auto& pos = exact ? b.hess_exact_pos : b.hess_gn_pos;
    if (!term->active() || pos.empty()) continue;
    gather(b);
    if (add_whole(b, *term)) continue;
    auto& local = exact ? b.hess_exact_local : b.hess_gn_local;
    if (exact) {
      term->hessian_values(b.x_local, sigma, local);
    } else {
      term->gauss_newton_values(b.x_local, sigma, local);
    }
    add(b, pos, local);
  }
}

}  // namespace

void CompositeProblem::require_finalized(const char* what) const {
  if (!finalized_) throw ProblemError(std::string(what) + ": call finalize() first");
}

void CompositeProblem::require_not_finalized(const char* what) const {
  if (finalized_) {
    throw ProblemError(std::string(what) + ": the problem is finalised; its structure is frozen");
  }
}

void CompositeProblem::add_variables(VariableSet set) {
  require_not_finalized("add_variables");
  if (variable_index_.count(set.name()) != 0) {
    throw ProblemError("variable set '" + set.name() + "' is added twice");
  }
  variable_index_[set.name()] = static_cast<Index>(variable_sets_.size());
  variable_sets_.push_back(std::move(set));
}

void CompositeProblem::add_constraints(std::shared_ptr<ConstraintSet> set) {
  require_not_finalized("add_constraints");
  if (!set) throw ProblemError("add_constraints: null constraint set");
  constraints_.push_back(std::move(set));
}

void CompositeProblem::add_cost(std::shared_ptr<CostTerm> term) {
  require_not_finalized("add_cost");
  if (!term) throw ProblemError("add_cost: null cost term");
  costs_.push_back(std::move(term));
}

void CompositeProblem::add_point_listener(std::shared_ptr<PointListener> listener) {
  require_not_finalized("add_point_listener");
  if (!listener) throw ProblemError("add_point_listener: null listener");
  listeners_.push_back(std::move(listener));
}

void CompositeProblem::finalize() {
  require_not_finalized("finalize");
  ProblemStructure& s = structure_;

  // Variables.
  Index n = 0;
  variable_offsets_.clear();
  for (const auto& v : variable_sets_) {
    variable_offsets_.push_back(n);
    n += v.size();
  }
  s.num_variables = n;
  s.x_lower.resize(n);
  s.x_upper.resize(n);
  s.x_initial.resize(n);
  for (std::size_t k = 0; k < variable_sets_.size(); ++k) {
    const auto& v = variable_sets_[k];
    check_variable_bounds(v.name(), v.lower(), v.upper());
    for (Index i = 0; i < v.size(); ++i) {
      if (!std::isfinite(v.initial()[i])) {
        throw ProblemError("variable set '" + v.name() + "': initial value " + std::to_string(i) +
                           " is not finite");
      }
    }
    s.x_lower.segment(variable_offsets_[k], v.size()) = v.lower();
    s.x_upper.segment(variable_offsets_[k], v.size()) = v.upper();
    s.x_initial.segment(variable_offsets_[k], v.size()) = v.initial();
  }

  std::set<std::string> names;
  auto bind = [&](Component& c, const char* kind) {
    if (!names.insert(c.name()).second) {
      throw ProblemError(describe(c, kind) + ": another component has the same name");
    }
    Binding b;
    b.component = &c;
    Index local = 0;
    std::set<std::string> seen;
    for (const auto& dep : c.dependencies()) {
      auto it = variable_index_.find(dep);
      if (it == variable_index_.end()) {
        throw ProblemError(describe(c, kind) + " depends on unknown variable set '" + dep + "'");
      }
      if (!seen.insert(dep).second) {
        throw ProblemError(describe(c, kind) + " names variable set '" + dep + "' twice");
      }
      const auto idx = static_cast<std::size_t>(it->second);
      b.dep_offset.push_back(variable_offsets_[idx]);
      b.dep_size.push_back(variable_sets_[idx].size());
      local += variable_sets_[idx].size();
    }
    c.local_size_ = local;
    b.contiguous = true;
    for (std::size_t d = 0; d + 1 < b.dep_offset.size(); ++d) {
      if (b.dep_offset[d + 1] != b.dep_offset[d] + b.dep_size[d]) b.contiguous = false;
    }
    b.dense_offset = b.dep_offset.empty() ? 0 : b.dep_offset.front();
    c.on_bind();
    b.x_local.setZero(local);
    return b;
  };

  // Constraints: rows stacked in order; the Jacobian is assembled in canonical order.
  constraint_bindings_.clear();
  Index m = 0;
  std::vector<SparsityPattern> jac_patterns;
  for (auto& set : constraints_) {
    Binding b = bind(*set, "constraint set");
    b.row_offset = m;
    SparsityPattern p = set->jacobian_sparsity();
    if (p.rows != set->rows() || p.cols != set->local_size()) {
      std::ostringstream os;
      os << describe(*set, "constraint set") << ": Jacobian pattern is " << p.rows << " x "
         << p.cols << ", expected " << set->rows() << " x " << set->local_size();
      throw ProblemError(os.str());
    }
    p.validate(describe(*set, "constraint set") + " Jacobian");
    b.declared_jacobian = p;
    b.jac_pos.resize(static_cast<std::size_t>(p.nnz()));
    b.g_local.setZero(set->rows());
    b.jac_local.setZero(p.nnz());
    b.lambda_local.setZero(set->rows());
    m += set->rows();
    constraint_bindings_.push_back(std::move(b));
    jac_patterns.push_back(std::move(p));
  }
  s.num_constraints = m;
  {
    PatternBuilder jac(m, n);
    for (std::size_t bi = 0; bi < constraint_bindings_.size(); ++bi) {
      const auto& b = constraint_bindings_[bi];
      const SparsityPattern& p = jac_patterns[bi];
      for (std::size_t k = 0; k < p.row.size(); ++k) {
        jac.add(b.row_offset + p.row[k], global_index(*b.component, p.col[k]));
      }
    }
    std::vector<Index> position;
    s.jacobian = jac.build(position);
    std::size_t input = 0;
    for (auto& b : constraint_bindings_) {
      for (auto& pos : b.jac_pos) pos = position[input++];
    }
    // An entry declared twice would be summed silently: refuse it.
    std::vector<char> seen(static_cast<std::size_t>(s.jacobian.nnz()), 0);
    for (std::size_t bi = 0; bi < constraint_bindings_.size(); ++bi) {
      for (Index pos : constraint_bindings_[bi].jac_pos) {
        if (seen[static_cast<std::size_t>(pos)]++ != 0) {
          throw ProblemError(describe(*constraint_bindings_[bi].component, "constraint set") +
                             ": Jacobian entry (" +
                             std::to_string(s.jacobian.row[static_cast<std::size_t>(pos)]) + ", " +
                             std::to_string(s.jacobian.col[static_cast<std::size_t>(pos)]) +
                             ") is declared twice");
        }
      }
    }
  }
  row_block_.assign(static_cast<std::size_t>(m), 0);
  s.linear_constraint.assign(static_cast<std::size_t>(m), false);
  s.g_lower.resize(m);
  s.g_upper.resize(m);
  for (std::size_t bi = 0; bi < constraint_bindings_.size(); ++bi) {
    const auto& b = constraint_bindings_[bi];
    auto* set = static_cast<ConstraintSet*>(b.component);
    for (Index r = 0; r < set->rows(); ++r) {
      row_block_[static_cast<std::size_t>(b.row_offset + r)] = static_cast<Index>(bi);
      s.linear_constraint[static_cast<std::size_t>(b.row_offset + r)] = set->is_linear();
    }
  }

  // Costs.
  cost_bindings_.clear();
  for (auto& term : costs_) {
    Binding b = bind(*term, "cost term");
    b.grad_local.setZero(term->local_size());
    cost_bindings_.push_back(std::move(b));
  }

  // Hessians: one canonical lower-triangle pattern per mode, with scatter maps.
  auto build_hessian = [&](HessianMode mode, SparsityPattern& out) -> bool {
    PatternBuilder hb(n, n);
    auto add_local = [&](Binding& b, const SparsityPattern& p) {
      for (Index k = 0; k < p.nnz(); ++k) {
        const auto uk = static_cast<std::size_t>(k);
        Index gr = global_index(*b.component, p.row[uk]);
        Index gc = global_index(*b.component, p.col[uk]);
        if (gr < gc) std::swap(gr, gc);  // dependency order may differ from global order
        hb.add(gr, gc);
      }
    };
    std::vector<SparsityPattern> patterns;
    for (auto& b : constraint_bindings_) {
      auto* set = static_cast<ConstraintSet*>(b.component);
      if (!set->has_hessian()) {
        if (mode == HessianMode::kExact) return false;
        patterns.emplace_back();  // Gauss-Newton ignores curvature it is not given
        continue;
      }
      patterns.push_back(set->hessian_sparsity());
      patterns.back().validate(describe(*set, "constraint set") + " Hessian", true);
      add_local(b, patterns.back());
    }
    for (auto& b : cost_bindings_) {
      auto* term = static_cast<CostTerm*>(b.component);
      const bool has = mode == HessianMode::kExact ? term->has_hessian() : term->has_gauss_newton();
      if (!has) return false;
      patterns.push_back(mode == HessianMode::kExact ? term->hessian_sparsity()
                                                     : term->gauss_newton_sparsity());
      patterns.back().validate(describe(*term, "cost term") + " Hessian", true);
      add_local(b, patterns.back());
    }
    std::vector<Index> position;
    out = hb.build(position);
    std::size_t input = 0, pi = 0;
    auto assign = [&](Binding& b) {
      const SparsityPattern& p = patterns[pi++];
      auto& pos = mode == HessianMode::kExact ? b.hess_exact_pos : b.hess_gn_pos;
      auto& local = mode == HessianMode::kExact ? b.hess_exact_local : b.hess_gn_local;
      (mode == HessianMode::kExact ? b.declared_hessian_exact : b.declared_hessian_gn) = p;
      pos.assign(position.begin() + static_cast<std::ptrdiff_t>(input),
                 position.begin() + static_cast<std::ptrdiff_t>(input) + p.nnz());
      local.setZero(p.nnz());
      input += static_cast<std::size_t>(p.nnz());
    };
    for (auto& b : constraint_bindings_) assign(b);
    for (auto& b : cost_bindings_) assign(b);
    return true;
  };
  s.has_exact_hessian = build_hessian(HessianMode::kExact, s.hessian_exact);
  s.has_gauss_newton_hessian = build_hessian(HessianMode::kGaussNewton, s.hessian_gauss_newton);
  if (!s.has_exact_hessian) s.hessian_exact = SparsityPattern{};
  if (!s.has_gauss_newton_hessian) s.hessian_gauss_newton = SparsityPattern{};

  last_x_.setConstant(n, std::numeric_limits<double>::quiet_NaN());
  point_id_ = 0;
  finalized_ = true;
  refresh_bounds();
  validate_structure(s);
}

Index CompositeProblem::global_index(const Component& c, Index l) const {
  const Binding& b = binding_of(c);
  for (std::size_t d = 0; d < b.dep_offset.size(); ++d) {
    if (l < b.dep_size[d]) return b.dep_offset[d] + l;
    l -= b.dep_size[d];
  }
  throw ProblemError("component '" + c.name() + "': local index out of range");
}

CompositeProblem::Binding& CompositeProblem::binding_of(const Component& c) const {
  for (auto& b : constraint_bindings_) {
    if (b.component == &c) return b;
  }
  for (auto& b : cost_bindings_) {
    if (b.component == &c) return b;
  }
  throw ProblemError("component '" + c.name() + "' is not part of this problem");
}

void CompositeProblem::set_stage_structure(StageStructure stages) {
  require_finalized("set_stage_structure");
  validate_stage_structure(stages, structure_);
  stages_ = std::move(stages);
}

void CompositeProblem::refresh_bounds() {
  require_finalized("refresh_bounds");
  for (auto& b : constraint_bindings_) {
    auto* set = static_cast<ConstraintSet*>(b.component);
    set->bounds(structure_.g_lower.segment(b.row_offset, set->rows()),
                structure_.g_upper.segment(b.row_offset, set->rows()));
    for (Index r = 0; r < set->rows(); ++r) {
      const double lo = structure_.g_lower[b.row_offset + r];
      const double up = structure_.g_upper[b.row_offset + r];
      if (std::isnan(lo) || std::isnan(up) || lo > up) {
        std::ostringstream os;
        os << describe(*set, "constraint set") << ": bounds of row " << r << " are invalid [" << lo
           << ", " << up << "]";
        throw ProblemError(os.str());
      }
    }
  }
}

void CompositeProblem::set_variable_bounds(const std::string& set, const ConstVectorRef& lower,
                                           const ConstVectorRef& upper) {
  auto it = variable_index_.find(set);
  if (it == variable_index_.end()) throw ProblemError("unknown variable set '" + set + "'");
  auto& v = variable_sets_[static_cast<std::size_t>(it->second)];
  if (lower.size() == v.size() && upper.size() == v.size()) {
    check_variable_bounds(set, lower, upper);
  }
  v.set_bounds(lower, upper);  // checks the sizes
  if (finalized_) {
    const Index off = variable_offsets_[static_cast<std::size_t>(it->second)];
    structure_.x_lower.segment(off, v.size()) = lower;
    structure_.x_upper.segment(off, v.size()) = upper;
  }
}

void CompositeProblem::set_initial_point(const ConstVectorRef& x) {
  require_finalized("set_initial_point");
  if (x.size() != structure_.num_variables) {
    throw ProblemError("set_initial_point: size " + std::to_string(x.size()) + ", expected " +
                       std::to_string(structure_.num_variables));
  }
  structure_.x_initial = x;
}

void CompositeProblem::invalidate_point() {
  last_x_.setConstant(std::numeric_limits<double>::quiet_NaN());
}

void CompositeProblem::verify_structure() const {
  require_finalized("verify_structure");
  auto same = [](const SparsityPattern& a, const SparsityPattern& b) {
    return a.rows == b.rows && a.cols == b.cols && a.row == b.row && a.col == b.col;
  };
  auto refuse = [](const Component& c, const char* kind, const char* what) {
    throw ProblemError(describe(c, kind) + ": " + what +
                       " pattern changed after finalize (refused: the problem's structure "
                       "is frozen; build a new problem)");
  };
  for (const auto& b : constraint_bindings_) {
    auto* set = static_cast<ConstraintSet*>(b.component);
    if (!same(set->jacobian_sparsity(), b.declared_jacobian)) {
      refuse(*set, "constraint set", "Jacobian");
    }
    if (structure_.has_exact_hessian && set->has_hessian() &&
        !same(set->hessian_sparsity(), b.declared_hessian_exact)) {
      refuse(*set, "constraint set", "Hessian");
    }
  }
  for (const auto& b : cost_bindings_) {
    auto* term = static_cast<CostTerm*>(b.component);
    if (structure_.has_exact_hessian && !same(term->hessian_sparsity(), b.declared_hessian_exact)) {
      refuse(*term, "cost term", "Hessian");
    }
    if (structure_.has_gauss_newton_hessian &&
        !same(term->gauss_newton_sparsity(), b.declared_hessian_gn)) {
      refuse(*term, "cost term", "Gauss-Newton");
    }
    if (auto* ls = dynamic_cast<LeastSquaresTerm*>(term)) {
      if (!same(ls->residual_jacobian_sparsity(), ls->jacobian_pattern())) {
        refuse(*term, "least-squares term", "residual Jacobian");
      }
    }
  }
}

Index CompositeProblem::variable_offset(const std::string& set) const {
  auto it = variable_index_.find(set);
  if (it == variable_index_.end()) throw ProblemError("unknown variable set '" + set + "'");
  Index off = 0;
  for (Index k = 0; k < it->second; ++k) off += variable_sets_[static_cast<std::size_t>(k)].size();
  return off;
}

const VariableSet& CompositeProblem::variables(const std::string& set) const {
  auto it = variable_index_.find(set);
  if (it == variable_index_.end()) throw ProblemError("unknown variable set '" + set + "'");
  return variable_sets_[static_cast<std::size_t>(it->second)];
}

CostTerm& CompositeProblem::cost(const std::string& name) const {
  for (const auto& t : costs_) {
    if (t->name() == name) return *t;
  }
  throw ProblemError("unknown cost term '" + name + "'");
}

const ProblemStructure& CompositeProblem::structure() const {
  require_finalized("structure");
  return structure_;
}

// --- evaluation ------------------------------------------------------------------------

void CompositeProblem::begin_point(const ConstVectorRef& x) {
  require_finalized("evaluation");
  if (x.size() != structure_.num_variables) {
    throw EvaluationError("evaluation at a point of size " + std::to_string(x.size()) +
                          ", expected " + std::to_string(structure_.num_variables));
  }
  if (point_id_ != 0 && std::memcmp(x.data(), last_x_.data(),
                                    sizeof(double) * static_cast<std::size_t>(x.size())) == 0) {
    return;
  }
  for (Index j = 0; j < x.size(); ++j) {
    if (!std::isfinite(x[j])) {
      throw EvaluationError("evaluation at a non-finite point: " + variable_name(j) + " = " +
                            std::to_string(x[j]));
    }
  }
  last_x_ = x;
  ++point_id_;
  for (auto& b : constraint_bindings_) b.component->point_id_ = point_id_;
  for (auto& b : cost_bindings_) b.component->point_id_ = point_id_;
  for (auto& l : listeners_) l->on_new_point(x);
}

void CompositeProblem::gather(Binding& b, const ConstVectorRef& x) const {
  Index l = 0;
  for (std::size_t d = 0; d < b.dep_offset.size(); ++d) {
    b.x_local.segment(l, b.dep_size[d]) = x.segment(b.dep_offset[d], b.dep_size[d]);
    l += b.dep_size[d];
  }
}

void CompositeProblem::gather_local(const Component& c, const ConstVectorRef& x,
                                    VectorRef local) const {
  Binding& b = binding_of(c);
  gather(b, x);
  local = b.x_local;
}

void CompositeProblem::check_finite(const Binding& b, const Vector& values,
                                    const char* what) const {
  for (Index k = 0; k < values.size(); ++k) {
    if (!std::isfinite(values[k])) {
      std::ostringstream os;
      os << "component '" << b.component->name() << "' returned " << values[k] << " in its " << what
         << " (entry " << k << ")";
      throw EvaluationError(os.str());
    }
  }
}

double CompositeProblem::objective(const ConstVectorRef& x) {
  begin_point(x);
  double f = 0.0;
  for (auto& b : cost_bindings_) {
    auto* term = static_cast<CostTerm*>(b.component);
    if (!term->active()) continue;
    gather(b, x);
    const double v = term->value(b.x_local);
    if (!std::isfinite(v)) {
      throw EvaluationError("cost term '" + term->name() + "' returned " + std::to_string(v));
    }
    f += v;
  }
  return f;
}

void CompositeProblem::cost_values(const ConstVectorRef& x, VectorRef values) {
  begin_point(x);
  for (std::size_t k = 0; k < cost_bindings_.size(); ++k) {
    auto& b = cost_bindings_[k];
    auto* term = static_cast<CostTerm*>(b.component);
    gather(b, x);
    const double v = term->active() ? term->value(b.x_local) : 0.0;
    if (!std::isfinite(v)) {
      throw EvaluationError("cost term '" + term->name() + "' returned " + std::to_string(v));
    }
    values[static_cast<Index>(k)] = v;
  }
}

void CompositeProblem::gradient(const ConstVectorRef& x, VectorRef grad) {
  begin_point(x);
  grad.setZero();
  for (auto& b : cost_bindings_) {
    auto* term = static_cast<CostTerm*>(b.component);
    if (!term->active()) continue;
    gather(b, x);
    term->gradient(b.x_local, b.grad_local);
    check_finite(b, b.grad_local, "gradient");
    Index l = 0;
    for (std::size_t d = 0; d < b.dep_offset.size(); ++d) {
      grad.segment(b.dep_offset[d], b.dep_size[d]) += b.grad_local.segment(l, b.dep_size[d]);
      l += b.dep_size[d];
    }
  }
}

void CompositeProblem::constraints(const ConstVectorRef& x, VectorRef g) {
  begin_point(x);
  for (auto& b : constraint_bindings_) {
    auto* set = static_cast<ConstraintSet*>(b.component);
    gather(b, x);
    set->evaluate(b.x_local, b.g_local);
    check_finite(b, b.g_local, "constraint values");
    g.segment(b.row_offset, set->rows()) = b.g_local;
  }
}

void CompositeProblem::jacobian_values(const ConstVectorRef& x, VectorRef values) {
  begin_point(x);
  for (auto& b : constraint_bindings_) {
    auto* set = static_cast<ConstraintSet*>(b.component);
    gather(b, x);
    set->jacobian_values(b.x_local, b.jac_local);
    check_finite(b, b.jac_local, "Jacobian");
    for (std::size_t k = 0; k < b.jac_pos.size(); ++k) {
      values[b.jac_pos[k]] = b.jac_local[static_cast<Index>(k)];
    }
  }
}

void CompositeProblem::hessian_values(HessianMode mode, const ConstVectorRef& x, double sigma,
                                      const ConstVectorRef& lambda, VectorRef values) {
  if (!structure().offers(mode) || mode == HessianMode::kNone) {
    throw ProblemError(std::string("this problem offers no ") + to_string(mode) + " Hessian");
  }
  begin_point(x);
  values.setZero();
  visit_hessian_blocks(
      constraint_bindings_, cost_bindings_, mode == HessianMode::kExact, sigma, lambda,
      [&](Binding& b) { gather(b, x); }, [](Binding&, CostTerm&) { return false; },
      [&](const Binding& b, const std::vector<Index>& pos, const Vector& local) {
        check_finite(b, local, "Hessian");
        for (std::size_t k = 0; k < pos.size(); ++k) values[pos[k]] += local[static_cast<Index>(k)];
      });
}

bool CompositeProblem::hessian_dense(HessianMode mode, const ConstVectorRef& x, double sigma,
                                     const ConstVectorRef& lambda, MatrixRef H) {
  if (!structure().offers(mode) || mode == HessianMode::kNone) {
    throw ProblemError(std::string("this problem offers no ") + to_string(mode) + " Hessian");
  }
  const Index n = structure_.num_variables;
  if (H.rows() != n || H.cols() != n) {
    throw ProblemError("hessian_dense: the matrix is " + std::to_string(H.rows()) + " x " +
                       std::to_string(H.cols()) + ", expected " + std::to_string(n) + " x " +
                       std::to_string(n));
  }
  begin_point(x);
  const bool exact = mode == HessianMode::kExact;
  const SparsityPattern& global = structure_.hessian(mode);
  // Lower triangle first; a component without a dense form is scattered from its values.
  H.setZero();
  visit_hessian_blocks(
      constraint_bindings_, cost_bindings_, exact, sigma, lambda, [&](Binding& b) { gather(b, x); },
      [&](const Binding& b, CostTerm& term) {
        const Index ls = term.local_size();
        return !exact && b.contiguous &&
               term.add_gauss_newton_dense(b.x_local, sigma,
                                           H.block(b.dense_offset, b.dense_offset, ls, ls));
      },
      [&](const Binding&, const std::vector<Index>& pos, const Vector& local) {
        for (std::size_t k = 0; k < pos.size(); ++k) {
          const auto p = static_cast<std::size_t>(pos[k]);
          H(global.row[p], global.col[p]) += local[static_cast<Index>(k)];
        }
      });
  if (!H.allFinite()) {
    // Rare: let the sparse assembly name the component (it throws); allocating is fine here.
    Vector values(global.nnz());
    hessian_values(mode, x, sigma, lambda, values);
    throw EvaluationError("the Hessian is not finite");
  }
  for (Index j = 1; j < n; ++j) {
    for (Index i = 0; i < j; ++i) H(i, j) = H(j, i);
  }
  return true;
}

std::string CompositeProblem::variable_name(Index j) const {
  for (std::size_t k = variable_sets_.size(); k-- > 0;) {
    if (j >= variable_offsets_[k]) {
      return variable_sets_[k].name() + "[" + std::to_string(j - variable_offsets_[k]) + "]";
    }
  }
  return Problem::variable_name(j);
}

std::string CompositeProblem::constraint_name(Index i) const {
  if (i < 0 || i >= static_cast<Index>(row_block_.size())) return Problem::constraint_name(i);
  const auto& b =
      constraint_bindings_[static_cast<std::size_t>(row_block_[static_cast<std::size_t>(i)])];
  return b.component->name() + "[" + std::to_string(i - b.row_offset) + "]";
}

std::string CompositeProblem::constraint_block(Index i) const {
  if (i < 0 || i >= static_cast<Index>(row_block_.size())) return Problem::constraint_block(i);
  return constraint_bindings_[static_cast<std::size_t>(row_block_[static_cast<std::size_t>(i)])]
      .component->name();
}

}  // namespace ppfc::nlp
