/// \file HostScan.cpp
/// \brief Exact restricted scan over host rows (OpenMP over row chunks).
#include "search/HostScan.hpp"

#include <omp.h>

#include <vector>

#include "search/Distance.hpp"
#include "search/TopK.hpp"

namespace grainlab {
namespace search {
namespace {

template <int D>
void scan_chunk(const float* rows, int64_t begin, int64_t end, int d, const int64_t* external_ids,
                const float* query, int64_t query_row, const AdmissibleFn& admissible, TopKRow& row) {
  for (int64_t i = begin; i < end; ++i) {
    const float dist = squared_distance_t<D>(query, rows + i * d, d);
    const int64_t id = external_ids != nullptr ? external_ids[i] : i;
    if (row.accepts(dist, id) && admissible(query_row, id)) row.insert(dist, id);
  }
}

}  // namespace

int64_t scan_admissible_rows(const float* rows, int64_t n, int d, const int64_t* external_ids,
                             const float* query, int64_t query_row, int64_t k, const AdmissibleFn& admissible,
                             int64_t* ids, float* sqd) {
  const int nt = omp_get_max_threads();
  std::vector<int64_t> part_ids(static_cast<size_t>(nt * k), -1);
  std::vector<float> part_d(static_cast<size_t>(nt * k));
#pragma omp parallel num_threads(nt)
  {
    const int t = omp_get_thread_num();
    const int nthreads = omp_get_num_threads();
    const int64_t begin = n * t / nthreads;
    const int64_t end = n * (t + 1) / nthreads;
    TopKRow row(k, part_ids.data() + t * k, part_d.data() + t * k);
    dispatch_dims(d, [&](auto dim) {
      scan_chunk<decltype(dim)::value>(rows, begin, end, d, external_ids, query, query_row, admissible, row);
    });
  }
  TopKRow merged(k, ids, sqd);
  for (int t = 0; t < nt; ++t)
    for (int64_t j = 0; j < k; ++j) {
      const int64_t id = part_ids[static_cast<size_t>(t * k + j)];
      if (id >= 0 && merged.accepts(part_d[static_cast<size_t>(t * k + j)], id))
        merged.insert(part_d[static_cast<size_t>(t * k + j)], id);
    }
  return merged.count();
}

}  // namespace search
}  // namespace grainlab
