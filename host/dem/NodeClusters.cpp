/// \file NodeClusters.cpp
#include "host/dem/NodeClusters.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "host/common/Error.hpp"

namespace grainlab {
namespace dem {

namespace {
void split(const std::vector<Vec3d>& nodes, std::vector<int>& idx, int b, int e, int max_per,
           NodeClusters& out) {
  if (e - b <= max_per) {
    Vec3d c{0, 0, 0};
    for (int k = b; k < e; ++k)
      for (int d = 0; d < 3; ++d) c[d] += nodes[idx[k]][d];
    for (int d = 0; d < 3; ++d) c[d] /= (e - b);
    double r = 0.0;
    for (int k = b; k < e; ++k) {
      double s = 0.0;
      for (int d = 0; d < 3; ++d) s += (nodes[idx[k]][d] - c[d]) * (nodes[idx[k]][d] - c[d]);
      r = std::max(r, std::sqrt(s));
    }
    out.center.push_back(c);
    out.radius.push_back(r);
    out.offset.push_back(e);
    return;
  }
  Vec3d lo = nodes[idx[b]], hi = nodes[idx[b]];
  for (int k = b; k < e; ++k)
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], nodes[idx[k]][d]);
      hi[d] = std::max(hi[d], nodes[idx[k]][d]);
    }
  int axis = 0;
  for (int d = 1; d < 3; ++d)
    if (hi[d] - lo[d] > hi[axis] - lo[axis]) axis = d;
  std::sort(idx.begin() + b, idx.begin() + e, [&](int u, int v) {
    return nodes[u][axis] < nodes[v][axis] || (nodes[u][axis] == nodes[v][axis] && u < v);
  });
  const int m = b + (e - b) / 2;
  split(nodes, idx, b, m, max_per, out);
  split(nodes, idx, m, e, max_per, out);
}
}  // namespace

NodeClusters cluster_nodes(const std::vector<Vec3d>& nodes, int max_per_cluster) {
  require(max_per_cluster >= 1, "cluster_nodes: max_per_cluster must be >= 1");
  NodeClusters out;
  out.order.resize(nodes.size());
  std::iota(out.order.begin(), out.order.end(), 0);
  out.offset.push_back(0);
  if (!nodes.empty()) split(nodes, out.order, 0, static_cast<int>(nodes.size()), max_per_cluster, out);
  return out;
}

}  // namespace dem
}  // namespace grainlab
