/// \file LocalityOrder.cpp
/// \brief k-d tree leaf order by recursive median splits (OpenMP tasks on large ranges).
#include "search/LocalityOrder.hpp"

#include <algorithm>
#include <limits>

namespace grainlab {
namespace search {
namespace {

/// Rows sampled to pick the split dimension of a range.
constexpr int64_t kExtentSample = 2048;
/// Ranges larger than this are split in a separate task.
constexpr int64_t kTaskGrain = int64_t(1) << 15;

int widest_dimension(const float* rows, int d, const int64_t* idx, int64_t m) {
  const int64_t stride = std::max<int64_t>(1, m / kExtentSample);
  int best = 0;
  float best_extent = -1.0f;
  for (int j = 0; j < d; ++j) {
    float lo = std::numeric_limits<float>::max();
    float hi = std::numeric_limits<float>::lowest();
    for (int64_t i = 0; i < m; i += stride) {
      const float v = rows[idx[i] * d + j];
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    if (hi - lo > best_extent) {
      best_extent = hi - lo;
      best = j;
    }
  }
  return best;
}

void split(const float* rows, int d, int64_t* idx, int64_t m, int64_t leaf) {
  if (m <= leaf) return;
  const int dim = widest_dimension(rows, d, idx, m);
  const int64_t mid = m / 2;
  std::nth_element(idx, idx + mid, idx + m, [rows, d, dim](int64_t a, int64_t b) {
    const float va = rows[a * d + dim];
    const float vb = rows[b * d + dim];
    return va < vb || (va == vb && a < b);
  });
  if (m > kTaskGrain) {
#pragma omp task default(none) firstprivate(rows, d, idx, mid, leaf)
    split(rows, d, idx, mid, leaf);
#pragma omp task default(none) firstprivate(rows, d, idx, mid, m, leaf)
    split(rows, d, idx + mid, m - mid, leaf);
#pragma omp taskwait
  } else {
    split(rows, d, idx, mid, leaf);
    split(rows, d, idx + mid, m - mid, leaf);
  }
}

}  // namespace

std::vector<int64_t> locality_order(const float* rows, int64_t n, int d, int64_t leaf_size) {
  std::vector<int64_t> idx(static_cast<size_t>(n));
  for (int64_t i = 0; i < n; ++i) idx[i] = i;
  int64_t* p = idx.data();
  const int64_t leaf = std::max<int64_t>(1, leaf_size);
#pragma omp parallel default(none) shared(rows, d, p, n, leaf)
#pragma omp single
  split(rows, d, p, n, leaf);
  return idx;
}

}  // namespace search
}  // namespace grainlab
