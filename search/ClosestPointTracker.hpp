/// \file ClosestPointTracker.hpp
/// \brief Warm start across fixed-point iterations with a proof of exactness: each
///        material point keeps an anchor (the query where its candidate list was
///        computed), the K nearest data points of the anchor and the K-th distance R.
///        A point x outside the list has |a - x| >= R, hence |q - x| >= R - |q - a| for
///        the moved query q; so when the k-th best list distance to q is below
///        R - |q - a|, the k nearest of q are in the list and are found by K distance
///        evaluations. Only queries that fail this test are searched again.
#pragma once

#include <cstdint>
#include <vector>

#include "search/ClosestPointIndex.hpp"

namespace grainlab {
namespace search {

/// \brief How uncertified queries get a new candidate list.
enum class TrackerRefresh {
  exact,  ///< index.query_exact: every answer is the exact k nearest (certified or recomputed)
  warm,   ///< index.query_warm from the best old candidate (graph walk for HNSW)
  cold,   ///< index.query (the index's own accuracy)
};

/// \brief Options of a ClosestPointTracker.
struct TrackerOptions {
  int64_t k = 1;           ///< nearest points returned per query
  int64_t list_size = 16;  ///< K: candidates kept per query (>= k)
  TrackerRefresh refresh = TrackerRefresh::warm;
  double relative_margin = 1e-5;  ///< R is shrunk by this relative amount (float rounding of the search)
};

/// \brief Counters of one assign() call.
struct TrackerStats {
  int64_t queries = 0;
  int64_t certified = 0;             ///< answered from the kept list, proven to be the list's true k nearest
  int64_t refreshed = 0;             ///< searched again (first call: all)
  int64_t moved = 0;                 ///< nearest id differs from the previous call's
  int64_t distance_evaluations = 0;  ///< distances computed for the certificates
};

/// \brief Tracks the closest data points of a fixed set of nq material points while
///        they move from iteration to iteration. The answers are exact when the kept
///        lists are exact (refresh = exact, or an exact index); with an approximate
///        refresh they are as accurate as that refresh. The index must outlive the
///        tracker and must not be rebuilt while it is used.
class ClosestPointTracker {
 public:
  /// \brief Tracker for nq queries over `index`.
  ClosestPointTracker(const ClosestPointIndex& index, int64_t nq, const TrackerOptions& options = {});

  /// \brief k nearest data points of the current queries (nq x dims() floats).
  KnnResult assign(const float* queries, TrackerStats* stats = nullptr);

  /// \brief k nearest admissible data points (admissible(query_row, id), see
  ///        ClosestPointIndex::query_admissible). The kept lists then hold admissible
  ///        points only, and the certificate bounds the admissible points outside them.
  ///        The predicate must stay the same between calls (e.g. within one load step
  ///        of the energy-based history): call reset() when it changes. Switching
  ///        between assign and assign_admissible resets automatically.
  KnnResult assign_admissible(const float* queries, const AdmissibleFn& admissible,
                              TrackerStats* stats = nullptr);

  /// \brief Forget all lists (the next assign() searches every query).
  void reset();

  /// \brief Number of tracked queries.
  int64_t queries() const { return nq_; }

 private:
  KnnResult assign_impl(const float* queries, const AdmissibleFn* admissible, TrackerStats* stats);
  void refresh_rows(const float* queries, const std::vector<int64_t>& rows, const AdmissibleFn* admissible,
                    KnnResult& out);

  const ClosestPointIndex& index_;
  int64_t nq_;
  int d_;
  TrackerOptions opt_;
  std::vector<float> anchors_;      // nq x d: query where the list was computed
  std::vector<int64_t> lists_;      // nq x K candidate ids (-1: unused)
  std::vector<float> list_points_;  // nq x K x d coordinates of the candidates (cache-friendly certificates)
  std::vector<double>
      radius_;               // nq: lower bound on |anchor - x| for x outside the list (+inf: list holds all)
  std::vector<char> valid_;  // nq: list present
  std::vector<int64_t> last_;  // nq: previous nearest id (-1: none)
  int mode_ = 0;               // lists made by: 0 nothing, 1 assign, 2 assign_admissible
};

}  // namespace search
}  // namespace grainlab
