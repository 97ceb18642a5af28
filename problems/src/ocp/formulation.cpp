// The formulation's names and its memory estimate: the NLP structure of a formulation
// is sized from hp, n and the cost terms before anything is allocated, so that a
// horizon that would not fit is refused with a clear error instead of std::bad_alloc;
// the sparse formulation's stage structure (nlp/stages.hpp).
#include <cstdio>
#include <stdexcept>
#include <string>
#include <utility>

#include "limits.hpp"
#include "ppfc/problems/ocp.hpp"

namespace ppfc::problems {

const char* to_string(Formulation f) {
  return f == Formulation::kCondensed ? "condensed" : "sparse";
}

Formulation formulation_from_string(const std::string& name) {
  if (name == "condensed") return Formulation::kCondensed;
  if (name == "sparse") return Formulation::kSparse;
  throw std::invalid_argument("unknown formulation '" + name + "' (known: condensed, sparse)");
}

namespace {

// Input blocks (n columns each) one stage residual depends on, as StageCost lays them out:
// through the condensed prediction q_i, q'_i depend on u_1..u_i (eq. 2); in the sparse
// form a stage reads its own u_i, u_{i-1}, q_i, q'_i blocks only.
double blocks_at(Formulation f, unsigned reads, int i) {
  const bool uprev = (reads & kReadsUPrev) != 0u && i >= 2;
  const bool u = (reads & kReadsU) != 0u;
  const bool q = (reads & kReadsQ) != 0u, qd = (reads & kReadsQd) != 0u;
  if (f == Formulation::kCondensed) return q || qd ? i : (u ? 1 : 0) + (uprev ? 1 : 0);
  return (uprev ? 1 : 0) + (u ? 1 : 0) + (q ? 1 : 0) + (qd ? 1 : 0);
}

}  // namespace

double estimate_formulation_bytes(const OcpOptions& o, int n,
                                  const std::vector<WeightedResidual>& terms) {
  // Bytes per stored entry: a Jacobian or Hessian entry is two indices and a value (plus
  // its scatter position); a Gauss-Newton pair of a least-squares term (every pair of
  // entries in one residual row, components.cpp) is three indices.
  constexpr double kPerEntry = 32.0, kPerPair = 24.0;
  const double hp = o.hp;
  double entries = 0.0, pairs = 0.0;
  for (const auto& t : terms) {
    const int dim = t.residual->dimension(n);
    const bool diagonal = t.residual->diagonal_partials();
    for (int i = 1; i <= o.hp; ++i) {
      const double b = blocks_at(o.formulation, t.residual->reads(), i);
      const double rows = dim, cols = diagonal ? b : n * b;  // per residual row
      entries += rows * cols;
      pairs += rows * cols * (cols + 1.0) / 2.0;
    }
  }
  const double vars = n * hp * (o.formulation == Formulation::kCondensed ? 1.0 : 3.0);
  if (o.formulation == Formulation::kCondensed) {
    entries += n * hp * (hp + 1.0);              // q_i, q'_i limit rows over u_1..u_i
    entries += 2.0 * vars * (vars + 1.0) / 2.0;  // dense lower Hessian, Gauss-Newton and exact
  } else {
    entries += 2.0 * n * hp * 4.0;     // dynamics rows: q, q' of stage i and i-1, u_i
    entries += 2.0 * 10.0 * n * vars;  // block-banded Hessians
  }
  return kPerEntry * entries + kPerPair * pairs;
}

void check_formulation_memory(const OcpOptions& o, int n,
                              const std::vector<WeightedResidual>& terms) {
  const double bytes = estimate_formulation_bytes(o, n, terms);
  if (bytes <= o.memory_limit_mib * 1024.0 * 1024.0) return;
  auto gib = [](double b) {
    char text[32];
    std::snprintf(text, sizeof text, "%.3g GiB", b / (1024.0 * 1024.0 * 1024.0));
    return std::string(text);
  };
  std::string advice = "shorten the horizon or raise ocp.memory_limit_mib";
  if (o.formulation == Formulation::kCondensed) {
    OcpOptions sparse = o;
    sparse.formulation = Formulation::kSparse;
    advice = "use the sparse formulation (ocp.formulation = \"sparse\": about " +
             gib(estimate_formulation_bytes(sparse, n, terms)) +
             " here), shorten the horizon or raise ocp.memory_limit_mib";
  }
  throw std::invalid_argument("PPFC OCP: the " + std::string(to_string(o.formulation)) +
                              " formulation at hp = " + std::to_string(o.hp) + " (" +
                              std::to_string(n) + " joints) would need about " + gib(bytes) +
                              " (estimated from the sizes), above ocp.memory_limit_mib = " +
                              std::to_string(static_cast<long>(o.memory_limit_mib)) + " MiB; " +
                              advice);
}

void PpfcOcp::declare_stages() {
  // Stage i = (u_{i+1}, q_{i+1}, q'_{i+1}); the slacks sigma read every stage's position
  // rows: global variables (they come last).
  if (options_.formulation != Formulation::kSparse) return;
  const int hp = options_.hp;
  nlp::StageStructure stages;
  stages.variables.resize(static_cast<std::size_t>(hp));
  for (int i = 0; i < hp; ++i) {
    auto& v = stages.variables[static_cast<std::size_t>(i)];
    for (int a = 0; a < n_; ++a) v.push_back(n_ * i + a);
    for (int j = 0; j < 2 * n_; ++j) v.push_back(n_ * hp + 2 * n_ * i + j);
  }
  if (detail::has_position_slacks(*this)) {
    for (int j = 0; j < 2 * n_; ++j) stages.global.push_back(3 * n_ * hp + j);
  }
  nlp::assign_rows_to_stages(stages, problem_->structure());
  problem_->set_stage_structure(std::move(stages));
}

}  // namespace ppfc::problems
