/// \file NodeClusters.hpp
/// \brief Groups a grain's surface nodes into small spatially compact clusters (median
///        bisection along the longest extent), each with a bounding sphere, so that the
///        contact kernels reject whole clusters with one test.
#pragma once

#include <vector>

#include "host/morphology/LevelSetGrain.hpp"

namespace grainlab {
namespace dem {

/// \brief Clusters of one node set. Reordered node k is original node order[k]; cluster
///        c holds reordered nodes [offset[c], offset[c+1]), all within radius[c] of center[c].
struct NodeClusters {
  std::vector<int> order;
  std::vector<int> offset;
  std::vector<Vec3d> center;
  std::vector<double> radius;
};

/// \brief Cluster `nodes` into groups of at most `max_per_cluster` (deterministic).
NodeClusters cluster_nodes(const std::vector<Vec3d>& nodes, int max_per_cluster);

}  // namespace dem
}  // namespace grainlab
