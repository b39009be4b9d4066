/// \file GraphWalk.cpp
/// \brief Beam search from a given entry node (HNSW "search_layer" on level 0).
#include "search/GraphWalk.hpp"

#include <algorithm>
#include <limits>

#include "search/Distance.hpp"

namespace grainlab {
namespace search {
namespace {

constexpr size_t kInitialSlots = 1024;

inline uint32_t slot_hash(int32_t id, size_t mask) {
  return static_cast<uint32_t>((static_cast<uint64_t>(static_cast<uint32_t>(id)) * 0x9E3779B1u) >> 7) &
         static_cast<uint32_t>(mask);
}

}  // namespace

GraphWalker::GraphWalker() : slots_(kInitialSlots, -1) {}

bool GraphWalker::visit(int32_t id) {
  if (2 * (touched_.size() + 1) > slots_.size()) grow_visited();
  const size_t mask = slots_.size() - 1;
  for (size_t s = slot_hash(id, mask);; s = (s + 1) & mask) {
    if (slots_[s] == id) return false;
    if (slots_[s] < 0) {
      slots_[s] = id;
      touched_.push_back(static_cast<int32_t>(s));
      return true;
    }
  }
}

void GraphWalker::clear_visited() {
  for (const int32_t s : touched_) slots_[static_cast<size_t>(s)] = -1;
  touched_.clear();
}

void GraphWalker::grow_visited() {
  std::vector<int32_t> ids;
  ids.reserve(touched_.size());
  for (const int32_t s : touched_) ids.push_back(slots_[static_cast<size_t>(s)]);
  slots_.assign(2 * slots_.size(), -1);
  touched_.clear();
  const size_t mask = slots_.size() - 1;
  for (const int32_t id : ids) {
    size_t s = slot_hash(id, mask);
    while (slots_[s] >= 0) s = (s + 1) & mask;
    slots_[s] = id;
    touched_.push_back(static_cast<int32_t>(s));
  }
}

template <int D>
void GraphWalker::search_dim(const Level0Graph& g, const float* query, int32_t start, int ef, int k,
                             int64_t* ids, float* sqd, WalkCounters& counters) {
  const int d = g.dims;
  auto cand_after = [](const Entry& a, const Entry& b) { return a.d > b.d; };  // min-heap
  auto res_before = [](const Entry& a, const Entry& b) { return a.d < b.d || (a.d == b.d && a.id < b.id); };
  candidates_.clear();
  results_.clear();
  clear_visited();
  visit(start);
  const Entry first{squared_distance_t<D>(query, g.data + static_cast<size_t>(start) * d, d), start};
  ++counters.distance_evaluations;
  candidates_.push_back(first);
  results_.push_back(first);
  while (!candidates_.empty()) {
    std::pop_heap(candidates_.begin(), candidates_.end(), cand_after);
    const Entry c = candidates_.back();
    candidates_.pop_back();
    if (static_cast<int>(results_.size()) >= ef && c.d > results_.front().d) break;
    ++counters.hops;
    const int32_t* nb = g.neighbors + g.offsets[c.id];
    fresh_.clear();
    for (int j = 0; j < g.degree && nb[j] >= 0; ++j) {
      if (!visit(nb[j])) continue;
      fresh_.push_back(nb[j]);
      __builtin_prefetch(g.data + static_cast<size_t>(nb[j]) * d);
    }
    counters.distance_evaluations += static_cast<int64_t>(fresh_.size());
    for (const int32_t id : fresh_) {
      const Entry e{squared_distance_t<D>(query, g.data + static_cast<size_t>(id) * d, d), id};
      if (static_cast<int>(results_.size()) < ef || res_before(e, results_.front())) {
        candidates_.push_back(e);
        std::push_heap(candidates_.begin(), candidates_.end(), cand_after);
        results_.push_back(e);
        std::push_heap(results_.begin(), results_.end(), res_before);
        if (static_cast<int>(results_.size()) > ef) {
          std::pop_heap(results_.begin(), results_.end(), res_before);
          results_.pop_back();
        }
      }
    }
  }
  std::sort(results_.begin(), results_.end(), res_before);
  for (int j = 0; j < k; ++j) {
    const bool have = j < static_cast<int>(results_.size());
    ids[j] = have ? results_[static_cast<size_t>(j)].id : -1;
    sqd[j] = have ? results_[static_cast<size_t>(j)].d : std::numeric_limits<float>::infinity();
  }
}

void GraphWalker::search(const Level0Graph& g, const float* query, int32_t start, int ef, int k, int64_t* ids,
                         float* sqd, WalkCounters& counters) {
  const int width = std::max(ef, k);
  dispatch_dims(g.dims, [&](auto dim) {
    search_dim<decltype(dim)::value>(g, query, start, width, k, ids, sqd, counters);
  });
}

}  // namespace search
}  // namespace grainlab
