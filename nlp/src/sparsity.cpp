#include "ppfc/nlp/sparsity.hpp"

#include <algorithm>
#include <numeric>
#include <sstream>

namespace ppfc::nlp {

const char* to_string(HessianMode mode) {
  switch (mode) {
    case HessianMode::kExact:
      return "exact";
    case HessianMode::kGaussNewton:
      return "gauss-newton";
    case HessianMode::kNone:
      return "none";
  }
  return "?";
}

SparsityPattern SparsityPattern::dense(Index rows, Index cols) {
  SparsityPattern p;
  p.rows = rows;
  p.cols = cols;
  p.row.reserve(static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols));
  p.col.reserve(p.row.capacity());
  p.col_ptr.resize(static_cast<std::size_t>(cols) + 1, 0);
  for (Index c = 0; c < cols; ++c) {
    for (Index r = 0; r < rows; ++r) p.add(r, c);
    p.col_ptr[static_cast<std::size_t>(c) + 1] = (c + 1) * rows;
  }
  return p;
}

SparsityPattern SparsityPattern::dense_lower(Index n) {
  SparsityPattern p;
  p.rows = p.cols = n;
  p.col_ptr.resize(static_cast<std::size_t>(n) + 1, 0);
  for (Index c = 0; c < n; ++c) {
    for (Index r = c; r < n; ++r) p.add(r, c);
    p.col_ptr[static_cast<std::size_t>(c) + 1] = p.nnz();
  }
  return p;
}

void SparsityPattern::validate(const std::string& what, bool lower_triangle) const {
  if (row.size() != col.size()) {
    throw ProblemError(what + ": row and column index arrays differ in length");
  }
  for (std::size_t k = 0; k < row.size(); ++k) {
    if (row[k] < 0 || row[k] >= rows || col[k] < 0 || col[k] >= cols) {
      std::ostringstream os;
      os << what << ": entry " << k << " at (" << row[k] << ", " << col[k] << ") is outside the "
         << rows << " x " << cols << " block";
      throw ProblemError(os.str());
    }
    if (lower_triangle && row[k] < col[k]) {
      std::ostringstream os;
      os << what << ": entry " << k << " at (" << row[k] << ", " << col[k]
         << ") is above the diagonal (only the lower triangle may be given)";
      throw ProblemError(os.str());
    }
  }
}

Index PatternBuilder::add(Index r, Index c) {
  row_.push_back(r);
  col_.push_back(c);
  return static_cast<Index>(row_.size()) - 1;
}

SparsityPattern PatternBuilder::build(std::vector<Index>& position) const {
  const std::size_t n = row_.size();
  std::vector<Index> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](Index a, Index b) {
    const auto ua = static_cast<std::size_t>(a), ub = static_cast<std::size_t>(b);
    return col_[ua] != col_[ub] ? col_[ua] < col_[ub] : row_[ua] < row_[ub];
  });
  SparsityPattern p;
  p.rows = rows_;
  p.cols = cols_;
  position.assign(n, -1);
  for (std::size_t k = 0; k < n; ++k) {
    const auto i = static_cast<std::size_t>(order[k]);
    if (p.nnz() == 0 || p.row.back() != row_[i] || p.col.back() != col_[i]) {
      p.add(row_[i], col_[i]);
    }
    position[i] = p.nnz() - 1;
  }
  p.col_ptr.assign(static_cast<std::size_t>(cols_) + 1, 0);
  for (Index c : p.col) ++p.col_ptr[static_cast<std::size_t>(c) + 1];
  for (std::size_t c = 0; c < static_cast<std::size_t>(cols_); ++c) {
    p.col_ptr[c + 1] += p.col_ptr[c];
  }
  return p;
}

void scatter_to_dense(const SparsityPattern& pattern, std::span<const double> values, Matrix& dense,
                      bool symmetric_lower) {
  dense.setZero(pattern.rows, pattern.cols);
  for (std::size_t k = 0; k < pattern.row.size(); ++k) {
    dense(pattern.row[k], pattern.col[k]) += values[k];
    if (symmetric_lower && pattern.row[k] != pattern.col[k]) {
      dense(pattern.col[k], pattern.row[k]) += values[k];
    }
  }
}

}  // namespace ppfc::nlp
