/// \file KdTreeIndex.hpp
/// \brief Building the exact k-d tree index ("kdtree[:leaf=32]") without a second copy
///        of the data: the caller hands over its coordinate array, which the tree
///        permutes in place into leaf order (for data sets of 10^8 points, where the
///        usual build(const float*, n) would hold the caller's and the index's copy).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "search/ClosestPointIndex.hpp"

namespace grainlab {
namespace search {

/// \brief Default leaf size of "kdtree" (points per leaf).
constexpr int64_t kKdTreeDefaultLeaf = 32;

/// \brief Exact k-d tree over `points` (row-major n x dims floats, n = points.size() / dims),
///        taking ownership of the vector (no copy; ids are the original row numbers).
///        leaf_size as the spec's "leaf". Throws SearchError naming the first non-finite
///        row, an empty data set or a size that is not a multiple of dims.
std::unique_ptr<ClosestPointIndex> build_kdtree_index(std::vector<float>&& points, int dims,
                                                      int64_t leaf_size = kKdTreeDefaultLeaf);

}  // namespace search
}  // namespace grainlab
