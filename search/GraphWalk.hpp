/// \file GraphWalk.hpp
/// \brief Beam search over a proximity graph's base layer started from a given node:
///        the warm start of the HNSW index (the previous assignment is the entry point,
///        so a material point that moved a little is re-assigned in a few hops).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace grainlab {
namespace search {

/// \brief Read-only view of a base-layer graph over row-major float data: node i's
///        neighbours are neighbors[offsets[i] .. offsets[i] + degree), ended early by -1.
struct Level0Graph {
  const float* data = nullptr;
  int dims = 0;
  const int32_t* neighbors = nullptr;
  const size_t* offsets = nullptr;
  int degree = 0;
};

/// \brief Counters of the walks of one thread.
struct WalkCounters {
  int64_t hops = 0;
  int64_t distance_evaluations = 0;
};

/// \brief Per-thread scratch of the beam search (visited set, heaps); reused across
///        queries so that a walk allocates nothing.
class GraphWalker {
 public:
  GraphWalker();
  /// \brief The k nearest nodes to query found by a beam search of width ef >= k from
  ///        node `start`; writes k (internal) ids and squared distances sorted by
  ///        (distance, id), -1 / +inf where fewer were reached.
  void search(const Level0Graph& g, const float* query, int32_t start, int ef, int k, int64_t* ids,
              float* sqd, WalkCounters& counters);

 private:
  struct Entry {
    float d;
    int32_t id;
  };
  template <int D>
  void search_dim(const Level0Graph& g, const float* query, int32_t start, int ef, int k, int64_t* ids,
                  float* sqd, WalkCounters& counters);
  bool visit(int32_t id);
  void clear_visited();
  void grow_visited();

  std::vector<int32_t> slots_;     // open-addressing set of visited ids (-1: empty)
  std::vector<int32_t> touched_;   // occupied slots, for O(visited) clearing
  std::vector<Entry> candidates_;  // min-heap on d
  std::vector<Entry> results_;     // max-heap on (d, id), at most ef entries
  std::vector<int32_t> fresh_;     // unvisited neighbours of the node being expanded
};

}  // namespace search
}  // namespace grainlab
