/// \file TopK.hpp
/// \brief The k best (squared distance, id) pairs of one query, kept sorted in place
///        in a caller-owned output row (distance, then lower id first).
#pragma once

#include <cstdint>
#include <limits>

namespace grainlab {
namespace search {

/// \brief Sorted insertion into an output row of length k (ids, squared distances).
///        The row starts empty (count 0); unused slots hold -1 / +infinity.
class TopKRow {
 public:
  TopKRow(int64_t k, int64_t* ids, float* sqd) : k_(k), ids_(ids), sqd_(sqd) {
    for (int64_t j = 0; j < k_; ++j) {
      ids_[j] = -1;
      sqd_[j] = std::numeric_limits<float>::infinity();
    }
  }
  /// \brief Whether (d, id) would enter the row.
  bool accepts(float d, int64_t id) const { return count_ < k_ || before(d, id, sqd_[k_ - 1], ids_[k_ - 1]); }
  /// \brief Insert (d, id), dropping the worst entry when the row is full.
  void insert(float d, int64_t id) {
    int64_t j = count_ < k_ ? count_++ : k_ - 1;
    while (j > 0 && before(d, id, sqd_[j - 1], ids_[j - 1])) {
      sqd_[j] = sqd_[j - 1];
      ids_[j] = ids_[j - 1];
      --j;
    }
    sqd_[j] = d;
    ids_[j] = id;
  }
  /// \brief Number of filled entries.
  int64_t count() const { return count_; }
  /// \brief Whether k entries are filled.
  bool full() const { return count_ == k_; }

 private:
  static bool before(float d, int64_t id, float d_other, int64_t id_other) {
    return d < d_other || (d == d_other && id < id_other);
  }
  int64_t k_;
  int64_t* ids_;
  float* sqd_;
  int64_t count_ = 0;
};

}  // namespace search
}  // namespace grainlab
