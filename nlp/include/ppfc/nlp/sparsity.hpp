#pragma once
// Sparsity patterns in triplet form, sorted column-major, so that one value array is
// at once Ipopt's triplet values and a CSC matrix's values (col_ptr + row index).
#include <span>
#include <vector>

#include "ppfc/nlp/types.hpp"

namespace ppfc::nlp {

// A set of (row, col) positions of a rows x cols matrix. Components declare theirs in
// any order; the problem's global patterns are canonical (sorted by column, then row,
// no duplicates) and carry column pointers.
struct SparsityPattern {
  Index rows = 0;
  Index cols = 0;
  std::vector<Index> row;
  std::vector<Index> col;
  std::vector<Index> col_ptr;  // size cols + 1 when canonical, empty otherwise

  Index nnz() const { return static_cast<Index>(row.size()); }
  void add(Index r, Index c) {
    row.push_back(r);
    col.push_back(c);
  }
  bool is_canonical() const { return !col_ptr.empty() || (cols == 0 && row.empty()); }

  // Every entry of a dense rows x cols block (column-major order).
  static SparsityPattern dense(Index rows, Index cols);
  // The lower triangle (row >= col) of a dense n x n block.
  static SparsityPattern dense_lower(Index n);

  // Throws ProblemError (prefixed by `what`) if an entry is out of range, or, when
  // `lower_triangle`, above the diagonal.
  void validate(const std::string& what, bool lower_triangle = false) const;
};

// Builds a canonical pattern from entries gathered from many places. For every input
// entry it records the position in the canonical pattern where its value goes (several
// inputs may share one position: their values are summed).
class PatternBuilder {
 public:
  PatternBuilder(Index rows, Index cols) : rows_(rows), cols_(cols) {}
  // Adds an entry; returns its input number (0, 1, 2, ...).
  Index add(Index r, Index c);
  // Sorts and deduplicates; `position[input]` is the canonical index of each input.
  SparsityPattern build(std::vector<Index>& position) const;

 private:
  Index rows_;
  Index cols_;
  std::vector<Index> row_;
  std::vector<Index> col_;
};

// Dense view helpers (tests, small dense solvers): values in `pattern` order.
// `symmetric_lower` mirrors a lower-triangle pattern into a full symmetric matrix.
void scatter_to_dense(const SparsityPattern& pattern, std::span<const double> values, Matrix& dense,
                      bool symmetric_lower = false);

}  // namespace ppfc::nlp
