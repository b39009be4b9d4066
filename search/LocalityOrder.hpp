/// \file LocalityOrder.hpp
/// \brief A locality-preserving order of data points (k-d tree leaf order), so that
///        points close in phase space are close in memory: the graph walks of the
///        warm-started search then touch few cache lines and pages.
#pragma once

#include <cstdint>
#include <vector>

namespace grainlab {
namespace search {

/// \brief Permutation p of [0, n): position i of the new order holds original row p[i].
///        Recursive median split along the dimension of largest extent (estimated on a
///        strided sample), down to leaves of `leaf_size` rows. Deterministic: ties are
///        broken by row index, and the result does not depend on the thread count.
std::vector<int64_t> locality_order(const float* rows, int64_t n, int d, int64_t leaf_size = 32);

}  // namespace search
}  // namespace grainlab
