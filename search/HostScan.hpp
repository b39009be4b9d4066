/// \file HostScan.hpp
/// \brief Exact restricted scan of one query over host-resident data rows, the exact
///        fallback of the admissible search for indices that keep their points on the host.
#pragma once

#include <cstdint>

#include "search/ClosestPointIndex.hpp"

namespace grainlab {
namespace search {

/// \brief k nearest admissible rows of `query` among n row-major rows of length d;
///        row i has external id external_ids[i] (identity when external_ids is null).
///        admissible is asked only for rows that would enter the current k best.
///        Parallel over row chunks with a deterministic merge (order: distance, id).
///        Writes k slots (-1 / +inf where unfilled) and returns the number found.
int64_t scan_admissible_rows(const float* rows, int64_t n, int d, const int64_t* external_ids,
                             const float* query, int64_t query_row, int64_t k, const AdmissibleFn& admissible,
                             int64_t* ids, float* sqd);

}  // namespace search
}  // namespace grainlab
