/// \file Assigner.hpp
/// \brief The closest-point projection P_D of the fixed-point iteration (Algorithm 1 and
///        Algorithm 5, step iv), the part shared by both continua: the replacement rule,
///        the counters, the queries of the index over the data coordinates (plain,
///        warm-started, through the certified tracker, restricted to the data points a
///        history admits) and the interface every assigner implements
///        (cauchy/DataAssigner, micropolar/MicropolarAssigners).
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "search/ClosestPointIndex.hpp"
#include "search/ClosestPointTracker.hpp"

namespace grainlab {
namespace dd {

/// \brief Relative margin by which a new data point must be closer than the current
///        assignment to replace it: float search distances are re-evaluated in double, and
///        equidistant points (regular grids) must not flip from one fixed-point iteration
///        to the next.
inline constexpr double kAssignmentTieMargin = 1e-9;

/// \brief Whether candidate `cand` at squared distance d_cand replaces the current
///        assignment `cur` at d_cur: closer by the relative kAssignmentTieMargin, or no
///        current assignment (cur < 0).
inline bool replaces_assignment(int64_t cand, double d_cand, int64_t cur, double d_cur) {
  return cand >= 0 && cand != cur && (cur < 0 || d_cand < d_cur * (1.0 - kAssignmentTieMargin));
}

/// \brief Counters and timing of one batched assignment.
struct AssignmentStats {
  int64_t queries = 0;
  int64_t changed = 0;                 ///< material points whose data point changed
  double search_ms = 0;                ///< building the queries, the index queries and the update
  search::RestrictedStats restricted;  ///< history: how the restricted queries were completed
};

/// \brief The index over the data coordinates of one assigner and its nearest-point
///        queries: through a search::ClosestPointTracker (certified warm start across
///        iterations) when enabled, else warm-started from the current assignment or plain;
///        restricted queries go to the index directly. Search errors become grainlab::Error
///        prefixed with `what` and the index name.
class IndexSearch {
 public:
  explicit IndexSearch(std::string what) : what_(std::move(what)) {}
  /// \brief Install the index (built or loaded by the assigner) and the warm-start choice.
  void reset(std::unique_ptr<search::ClosestPointIndex> index, bool warm_start);

  /// \brief Nearest data point of each of the nq queries; `current`: the current
  ///        assignment (-1: none), the warm start of warm queries.
  search::KnnResult nearest(const float* queries, int64_t nq, const int64_t* current);
  /// \brief The k nearest data points admissible(query, id) (query_admissible: exact on
  ///        exact index kinds); warm-started from `current` (may be null) when warm.
  search::KnnResult nearest_admissible(const float* queries, int64_t nq, int64_t k,
                                       const search::AdmissibleFn& admissible, const int64_t* current,
                                       search::RestrictedStats* stats);
  /// \brief The k nearest data points by an exact search (query_exact).
  search::KnnResult nearest_exact(const float* queries, int64_t nq, int64_t k) const;

  /// \brief Answer nearest() through a certified tracker with these options (k must be
  ///        1), or return to plain (warm) index queries when `enabled` is false. Each call
  ///        starts with empty lists.
  void set_tracker(bool enabled, const search::TrackerOptions& options = {});
  /// \brief Counters of the last tracked query (zero when the tracker is off).
  const search::TrackerStats& last_tracker_stats() const { return tracker_stats_; }

  /// \brief The index (reset() must have been called).
  const search::ClosestPointIndex& index() const { return *index_; }
  /// \brief Whether nearest() starts at the current assignment.
  bool warm_start() const { return warm_; }

 private:
  std::string what_;
  std::unique_ptr<search::ClosestPointIndex> index_;
  bool warm_ = true;
  bool use_tracker_ = false;
  search::TrackerOptions tracker_options_;
  std::unique_ptr<search::ClosestPointTracker> tracker_;
  search::TrackerStats tracker_stats_;
};

/// \brief What every assigner offers besides the assign() of its continuum's states.
class Assigner {
 public:
  virtual ~Assigner() = default;
  /// \brief Number of data points.
  virtual int64_t size() const = 0;
  /// \brief One-line description (metric, index, history).
  virtual std::string description() const = 0;
  /// \brief Whether a history restricts the candidates (energy-based history); default no.
  virtual bool restricted() const { return false; }
  /// \brief Answer unrestricted assignments through the certified tracker (see
  ///        IndexSearch::set_tracker), or not. Default: no tracker (enabling it throws);
  ///        the indexed assigners of both continua have one, except where the search is
  ///        not a plain nearest-point search (parameter-free metric).
  virtual void set_tracker(bool enabled, const search::TrackerOptions& options = {});
  /// \brief Counters of the last tracked assignment (zero when the tracker is off).
  virtual const search::TrackerStats& last_tracker_stats() const { return no_tracker_stats_; }

 private:
  search::TrackerStats no_tracker_stats_;
};

}  // namespace dd
}  // namespace grainlab
