#include "ppfc/nlp/stages.hpp"

#include <algorithm>
#include <string>

#include "ppfc/nlp/problem.hpp"

namespace ppfc::nlp {

namespace {

[[noreturn]] void fail(const std::string& what) {
  throw ProblemError("stage structure: " + what);
}

// Stage of each index; kGlobal for the global variables.
constexpr Index kGlobal = -2;

std::vector<Index> stage_of(const std::vector<std::vector<Index>>& lists, Index size,
                            const char* what, const std::vector<Index>& global = {}) {
  std::vector<Index> stage(static_cast<std::size_t>(size), -1);
  for (const Index i : global) {
    if (i < 0 || i >= size) fail("global variable index " + std::to_string(i) + " out of range");
    stage[static_cast<std::size_t>(i)] = kGlobal;
  }
  for (std::size_t k = 0; k < lists.size(); ++k) {
    for (const Index i : lists[k]) {
      if (i < 0 || i >= size)
        fail(std::string(what) + " index " + std::to_string(i) + " out of range");
      auto& st = stage[static_cast<std::size_t>(i)];
      if (st >= 0 || st == kGlobal) {
        fail(std::string(what) + " " + std::to_string(i) + " is in stages " + std::to_string(st) +
             " and " + std::to_string(k));
      }
      st = static_cast<Index>(k);
    }
  }
  for (Index i = 0; i < size; ++i) {
    if (stage[static_cast<std::size_t>(i)] == -1)
      fail(std::string(what) + " " + std::to_string(i) + " is in no stage");
  }
  return stage;
}

}  // namespace

void assign_rows_to_stages(StageStructure& stages, const ProblemStructure& s) {
  const auto var_stage = stage_of(stages.variables, s.num_variables, "variable", stages.global);
  std::vector<Index> row_stage(static_cast<std::size_t>(s.num_constraints), 0);
  for (Index e = 0; e < s.jacobian.nnz(); ++e) {
    auto& st = row_stage[static_cast<std::size_t>(s.jacobian.row[static_cast<std::size_t>(e)])];
    st = std::max(st,
                  var_stage[static_cast<std::size_t>(s.jacobian.col[static_cast<std::size_t>(e)])]);
  }
  stages.rows.assign(stages.variables.size(), {});
  for (Index r = 0; r < s.num_constraints; ++r) {
    stages.rows[static_cast<std::size_t>(row_stage[static_cast<std::size_t>(r)])].push_back(r);
  }
}

void validate_stage_structure(const StageStructure& stages, const ProblemStructure& s) {
  if (stages.variables.empty()) fail("no stages");
  if (stages.rows.size() != stages.variables.size())
    fail("rows and variables differ in stage count");
  const auto var_stage = stage_of(stages.variables, s.num_variables, "variable", stages.global);
  std::vector<char> reads_stage(static_cast<std::size_t>(s.num_constraints), 0);
  const auto row_stage = stage_of(stages.rows, s.num_constraints, "row");
  const auto& jac = s.jacobian;
  for (Index e = 0; e < jac.nnz(); ++e) {
    const Index r = jac.row[static_cast<std::size_t>(e)], c = jac.col[static_cast<std::size_t>(e)];
    const Index k = row_stage[static_cast<std::size_t>(r)],
                kv = var_stage[static_cast<std::size_t>(c)];
    if (kv == kGlobal) continue;
    reads_stage[static_cast<std::size_t>(r)] = 1;
    if (kv != k && kv != k - 1) {
      fail("row " + std::to_string(r) + " of stage " + std::to_string(k) + " reads variable " +
           std::to_string(c) + " of stage " + std::to_string(kv));
    }
  }
  for (Index r = 0; r < s.num_constraints; ++r) {
    if (reads_stage[static_cast<std::size_t>(r)] == 0)
      fail("row " + std::to_string(r) + " reads no stage variable");
  }
  for (const HessianMode mode : {HessianMode::kExact, HessianMode::kGaussNewton}) {
    if (!s.offers(mode)) continue;
    const auto& h = s.hessian(mode);
    for (Index e = 0; e < h.nnz(); ++e) {
      const Index a = var_stage[static_cast<std::size_t>(h.row[static_cast<std::size_t>(e)])];
      const Index b = var_stage[static_cast<std::size_t>(h.col[static_cast<std::size_t>(e)])];
      if (a != kGlobal && b != kGlobal && (a - b > 1 || b - a > 1)) {
        fail("Hessian entry (" + std::to_string(h.row[static_cast<std::size_t>(e)]) + ", " +
             std::to_string(h.col[static_cast<std::size_t>(e)]) + ") couples stages " +
             std::to_string(a) + " and " + std::to_string(b));
      }
    }
  }
}

}  // namespace ppfc::nlp
