#pragma once
// CompositeProblem: variable sets, constraint sets and cost terms assembled into one
// sparse Problem. Everything structural (offsets, global patterns, the scatter maps
// from each component's local entries to global positions) is computed in finalize();
// evaluation then gathers each component's local x, calls it, checks the values are
// finite and scatters them into the caller's arrays, allocating nothing.
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "ppfc/nlp/components.hpp"
#include "ppfc/nlp/problem.hpp"

namespace ppfc::nlp {

// Work shared by several components at the same point (e.g. the forward kinematics of
// a whole prediction). Called once per new x, before any component is evaluated.
class PointListener {
 public:
  virtual ~PointListener() = default;
  virtual void on_new_point(const ConstVectorRef& x) = 0;
};

class CompositeProblem final : public Problem {
 public:
  CompositeProblem() = default;
  // Movable (components are shared, the frozen structure moves with the problem).
  CompositeProblem(CompositeProblem&&) noexcept = default;
  CompositeProblem& operator=(CompositeProblem&&) noexcept = default;

  // --- building (before finalize) --------------------------------------------------
  void add_variables(VariableSet set);
  void add_constraints(std::shared_ptr<ConstraintSet> set);
  void add_cost(std::shared_ptr<CostTerm> term);
  void add_point_listener(std::shared_ptr<PointListener> listener);
  // Freezes the structure; throws ProblemError naming the culprit for unknown or
  // repeated names, size mismatches, out-of-range or non-triangular patterns, bad bounds.
  void finalize();
  bool finalized() const { return finalized_; }
  // Declares the stage structure (after finalize; validated against structure()).
  void set_stage_structure(StageStructure stages);
  const StageStructure* stage_structure() const override {
    return stages_.variables.empty() ? nullptr : &stages_;
  }

  // --- after finalize: values may change, structure may not --------------------------
  // Re-reads every constraint set's bounds (e.g. after the state of an MPC changed).
  void refresh_bounds();
  void set_variable_bounds(const std::string& set, const ConstVectorRef& lower,
                           const ConstVectorRef& upper);
  void set_initial_point(const ConstVectorRef& x);
  // Forgets the last evaluation point: the next evaluation runs the point listeners and
  // every component again even at the same x (call it when data the components read,
  // but that is not part of x, has changed).
  void invalidate_point();
  // Re-queries every component's patterns and throws if any changed: a changed
  // pattern is refused, never silently mis-assembled. (Allocates; not for hot paths.)
  void verify_structure() const;

  Index variable_offset(const std::string& set) const;
  const VariableSet& variables(const std::string& set) const;
  const std::vector<std::shared_ptr<CostTerm>>& costs() const { return costs_; }
  const std::vector<std::shared_ptr<ConstraintSet>>& constraint_sets() const {
    return constraints_;
  }
  CostTerm& cost(const std::string& name) const;
  // The value of every cost term at x (inactive ones give 0), in costs() order.
  void cost_values(const ConstVectorRef& x, VectorRef values);
  // Gathers the local vector of a component (for inspection and derivative checks).
  void gather_local(const Component& c, const ConstVectorRef& x, VectorRef local) const;
  // Global variable index of local index `l` of component `c`.
  Index global_index(const Component& c, Index l) const;

  // --- Problem ------------------------------------------------------------------------
  const ProblemStructure& structure() const override;
  double objective(const ConstVectorRef& x) override;
  void gradient(const ConstVectorRef& x, VectorRef grad) override;
  void constraints(const ConstVectorRef& x, VectorRef g) override;
  void jacobian_values(const ConstVectorRef& x, VectorRef values) override;
  void hessian_values(HessianMode mode, const ConstVectorRef& x, double sigma,
                      const ConstVectorRef& lambda, VectorRef values) override;
  // Components whose variables are contiguous in x add their dense local Hessian in
  // place; the others are scattered from their values.
  bool hessian_dense(HessianMode mode, const ConstVectorRef& x, double sigma,
                     const ConstVectorRef& lambda, MatrixRef H) override;
  std::string variable_name(Index j) const override;
  std::string constraint_name(Index i) const override;
  std::string constraint_block(Index i) const override;

 private:
  // Per-component frozen data.
  struct Binding {
    Component* component = nullptr;
    std::vector<Index> dep_offset;  // global offset of each dependency
    std::vector<Index> dep_size;
    Vector x_local;
    // constraint sets: first global row
    Index row_offset = 0;
    Vector g_local, jac_local, lambda_local;
    std::vector<Index> jac_pos;
    // Hessian scatter (per mode), and local buffers
    std::vector<Index> hess_exact_pos, hess_gn_pos;
    Vector hess_exact_local, hess_gn_local;
    Vector grad_local;
    // Dependencies contiguous in x (local index l is global dense_offset + l).
    bool contiguous = false;
    Index dense_offset = 0;
    // The patterns the component declared at finalize, for verify_structure().
    SparsityPattern declared_jacobian, declared_hessian_exact, declared_hessian_gn;
  };

  void require_finalized(const char* what) const;
  void require_not_finalized(const char* what) const;
  void begin_point(const ConstVectorRef& x);
  void gather(Binding& b, const ConstVectorRef& x) const;
  Binding& binding_of(const Component& c) const;
  void check_finite(const Binding& b, const Vector& values, const char* what) const;

  bool finalized_ = false;
  StageStructure stages_;
  std::vector<VariableSet> variable_sets_;
  std::vector<Index> variable_offsets_;
  std::map<std::string, Index> variable_index_;
  std::vector<std::shared_ptr<ConstraintSet>> constraints_;
  std::vector<std::shared_ptr<CostTerm>> costs_;
  std::vector<std::shared_ptr<PointListener>> listeners_;
  mutable std::vector<Binding> constraint_bindings_;
  mutable std::vector<Binding> cost_bindings_;
  ProblemStructure structure_;
  std::vector<Index> row_block_;  // constraint row -> constraint set index

  // Point identity: the last x seen, and its number.
  Vector last_x_;
  std::uint64_t point_id_ = 0;
};

}  // namespace ppfc::nlp
