#include "ddsolver/core/Assigner.hpp"

#include "host/common/Error.hpp"
#include "search/SearchError.hpp"

namespace grainlab {
namespace dd {

void IndexSearch::reset(std::unique_ptr<search::ClosestPointIndex> index, bool warm_start) {
  require(index != nullptr, "internal: null index");
  index_ = std::move(index);
  warm_ = warm_start;
  tracker_.reset();
  tracker_stats_ = search::TrackerStats();
}

search::KnnResult IndexSearch::nearest(const float* queries, int64_t nq, const int64_t* current) {
  try {
    if (use_tracker_) {
      if (!tracker_ || tracker_->queries() != nq)
        tracker_ = std::make_unique<search::ClosestPointTracker>(*index_, nq, tracker_options_);
      return tracker_->assign(queries, &tracker_stats_);
    }
    if (warm_) return index_->query_warm(queries, nq, 1, current);
    return index_->query(queries, nq, 1);
  } catch (const search::SearchError& e) {
    throw Error(cat(what_, " (", index_->name(), "): ", e.what()));
  }
}

search::KnnResult IndexSearch::nearest_admissible(const float* queries, int64_t nq, int64_t k,
                                                  const search::AdmissibleFn& admissible,
                                                  const int64_t* current, search::RestrictedStats* stats) {
  try {
    return index_->query_admissible(queries, nq, k, admissible, warm_ ? current : nullptr, stats);
  } catch (const search::SearchError& e) {
    throw Error(cat(what_, " (", index_->name(), "): ", e.what()));
  }
}

search::KnnResult IndexSearch::nearest_exact(const float* queries, int64_t nq, int64_t k) const {
  try {
    return index_->query_exact(queries, nq, k);
  } catch (const search::SearchError& e) {
    throw Error(cat(what_, " (", index_->name(), "): ", e.what()));
  }
}

void IndexSearch::set_tracker(bool enabled, const search::TrackerOptions& options) {
  require(options.k == 1,
          "data-driven solver: the tracker assigns one data point per material point (k = 1), got k = ",
          options.k);
  use_tracker_ = enabled;
  tracker_options_ = options;
  tracker_.reset();
  tracker_stats_ = search::TrackerStats();
}

void Assigner::set_tracker(bool enabled, const search::TrackerOptions& options) {
  (void)options;
  require(!enabled, "assigner '", description(), "' has no certified tracker");
}

}  // namespace dd
}  // namespace grainlab
