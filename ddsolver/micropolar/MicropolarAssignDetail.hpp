/// \file MicropolarAssignDetail.hpp
/// \brief Internal constants and the replacement rule shared by the micropolar assigners
///        (MicropolarAssigners.cpp: unrestricted; MicropolarAdmissibleAssign.cpp: energy
///        history); not meant for callers of the assigners.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "ddsolver/core/Assigner.hpp"

namespace grainlab {
namespace dd {
namespace micropolar_detail {

/// \brief Bound on the float32 error of a squared distance of the index, relative to
///        |q'|^2 + |p'|^2 (coordinate rounding ~6e-8 and the |q|^2 + |p|^2 - 2 q.p expansion
///        of up to 37 float terms stay below 3e-6): candidate lists are certified with it.
constexpr double kFloatDistanceMargin = 1e-5;

/// \brief A query whose candidate list would exceed 1/kScanFraction of the data scans all points.
constexpr int64_t kScanFraction = 32;

/// \brief Largest number of (query, candidate) pairs of one index call.
constexpr int64_t kMaxBatchPairs = int64_t(1) << 24;

/// \brief The replacement rule of both continua (core/Assigner.hpp).
inline bool replaces(int64_t cand, double d_cand, int64_t cur, double d_cur) {
  return replaces_assignment(cand, d_cand, cur, d_cur);
}

/// \brief Rows rows[c0 .. c0 + np) of the row-major queries `q` (width d) as one batch.
inline std::vector<float> gather_rows(const std::vector<float>& q, const std::vector<int64_t>& rows,
                                      size_t c0, int64_t np, int d) {
  std::vector<float> batch(static_cast<size_t>(np * d));
  for (int64_t p = 0; p < np; ++p)
    std::copy_n(&q[static_cast<size_t>(rows[c0 + static_cast<size_t>(p)] * d)], d,
                &batch[static_cast<size_t>(p * d)]);
  return batch;
}

}  // namespace micropolar_detail
}  // namespace dd
}  // namespace grainlab
