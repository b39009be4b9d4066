/// \file ClosestPointTracker.cpp
/// \brief Certified reuse of per-query candidate lists across fixed-point iterations.
#include "search/ClosestPointTracker.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "search/SearchError.hpp"
#include "search/TopK.hpp"

namespace grainlab {
namespace search {
namespace {

double distance_d(const float* a, const float* b, int d) {
  double s = 0.0;
  for (int j = 0; j < d; ++j) {
    const double t = static_cast<double>(a[j]) - static_cast<double>(b[j]);
    s += t * t;
  }
  return std::sqrt(s);
}

}  // namespace

ClosestPointTracker::ClosestPointTracker(const ClosestPointIndex& index, int64_t nq,
                                         const TrackerOptions& options)
    : index_(index), nq_(nq), d_(index.dims()), opt_(options) {
  check(nq >= 0, "closest-point tracker: negative query count ", nq);
  check(opt_.k >= 1 && opt_.list_size >= opt_.k,
        "closest-point tracker: need 1 <= k <= list_size, got k = ", opt_.k,
        ", list_size = ", opt_.list_size);
  check(opt_.relative_margin >= 0.0 && opt_.relative_margin < 0.5,
        "closest-point tracker: relative_margin must lie in [0, 0.5), got ", opt_.relative_margin);
  const size_t K = static_cast<size_t>(opt_.list_size);
  anchors_.assign(static_cast<size_t>(nq) * d_, 0.0f);
  lists_.assign(static_cast<size_t>(nq) * K, -1);
  list_points_.assign(static_cast<size_t>(nq) * K * d_, 0.0f);
  radius_.assign(static_cast<size_t>(nq), 0.0);
  valid_.assign(static_cast<size_t>(nq), 0);
  last_.assign(static_cast<size_t>(nq), -1);
}

void ClosestPointTracker::reset() {
  std::fill(valid_.begin(), valid_.end(), 0);
  std::fill(last_.begin(), last_.end(), -1);
}

KnnResult ClosestPointTracker::assign(const float* queries, TrackerStats* stats) {
  return assign_impl(queries, nullptr, stats);
}

KnnResult ClosestPointTracker::assign_admissible(const float* queries, const AdmissibleFn& admissible,
                                                 TrackerStats* stats) {
  check(static_cast<bool>(admissible), "closest-point tracker: assign_admissible needs a predicate");
  return assign_impl(queries, &admissible, stats);
}

KnnResult ClosestPointTracker::assign_impl(const float* queries, const AdmissibleFn* admissible,
                                           TrackerStats* stats) {
  const int mode = admissible != nullptr ? 2 : 1;
  if (mode != mode_) std::fill(valid_.begin(), valid_.end(), 0);
  mode_ = mode;
  const int64_t k = opt_.k;
  const int64_t K = opt_.list_size;
  const int d = d_;
  KnnResult out;
  out.k = k;
  out.ids.assign(static_cast<size_t>(nq_ * k), -1);
  out.sq_distances.assign(static_cast<size_t>(nq_ * k), std::numeric_limits<float>::infinity());
  TrackerStats st;
  st.queries = nq_;
  for (int64_t i = 0; i < nq_ * d; ++i)
    check(std::isfinite(queries[i]), "closest-point tracker: query row ", i / d, " holds a non-finite value");

  std::vector<char> certified(static_cast<size_t>(nq_), 0);
  const double shrink = 1.0 - opt_.relative_margin;
  int64_t evals = 0;
#pragma omp parallel for schedule(dynamic, 256) reduction(+ : evals)
  for (int64_t q = 0; q < nq_; ++q) {
    if (!valid_[q]) continue;
    const float* x = queries + q * d;
    const double delta = distance_d(x, anchors_.data() + q * d, d);
    const double bound = radius_[q] * shrink - delta;
    if (!(bound > 0.0)) continue;
    TopKRow row(k, out.ids.data() + q * k, out.sq_distances.data() + q * k);
    double kth = 0.0;
    for (int64_t j = 0; j < K; ++j) {
      const int64_t id = lists_[q * K + j];
      if (id < 0) continue;
      const double dist = distance_d(x, list_points_.data() + (q * K + j) * d, d);
      ++evals;
      const float sq = static_cast<float>(dist * dist);
      if (row.accepts(sq, id)) row.insert(sq, id);
    }
    if (!row.full() && !std::isinf(radius_[q])) continue;
    for (int64_t j = 0; j < row.count(); ++j) {
      // Exact double distance of the selected entries (the float key only orders them).
      for (int64_t m = 0; m < K; ++m)
        if (lists_[q * K + m] == out.ids[q * k + j])
          kth = std::max(kth, distance_d(x, list_points_.data() + (q * K + m) * d, d));
    }
    certified[q] = kth < bound ? 1 : 0;
  }
  st.distance_evaluations = evals;

  std::vector<int64_t> rows;
  for (int64_t q = 0; q < nq_; ++q)
    if (!certified[q]) rows.push_back(q);
  st.certified = nq_ - static_cast<int64_t>(rows.size());
  st.refreshed = static_cast<int64_t>(rows.size());
  if (!rows.empty()) refresh_rows(queries, rows, admissible, out);

  for (int64_t q = 0; q < nq_; ++q) {
    if (out.ids[q * k] != last_[q]) ++st.moved;
    last_[q] = out.ids[q * k];
  }
  if (stats != nullptr) *stats = st;
  return out;
}

void ClosestPointTracker::refresh_rows(const float* queries, const std::vector<int64_t>& rows,
                                       const AdmissibleFn* admissible, KnnResult& out) {
  const int64_t k = opt_.k;
  const int64_t K = opt_.list_size;
  const int d = d_;
  const int64_t n = index_.size();
  const int64_t m = static_cast<int64_t>(rows.size());
  std::vector<float> sub(static_cast<size_t>(m) * d);
  std::vector<int64_t> start(static_cast<size_t>(m), -1);
  for (int64_t i = 0; i < m; ++i) {
    const int64_t q = rows[i];
    std::copy_n(queries + q * d, d, sub.data() + i * d);
    if (valid_[q]) {  // warm start from the old candidate nearest to the moved query
      double best = std::numeric_limits<double>::infinity();
      for (int64_t j = 0; j < K; ++j) {
        if (lists_[q * K + j] < 0) continue;
        const double dist = distance_d(queries + q * d, list_points_.data() + (q * K + j) * d, d);
        if (dist < best) {
          best = dist;
          start[i] = lists_[q * K + j];
        }
      }
    }
  }
  KnnResult r;
  if (admissible != nullptr) {
    const AdmissibleFn& ok = *admissible;
    const AdmissibleFn sub_ok = [&ok, &rows](int64_t i, int64_t id) {
      return ok(rows[static_cast<size_t>(i)], id);
    };
    switch (opt_.refresh) {
      case TrackerRefresh::exact:
        r = index_.query_admissible_exact(sub.data(), m, K, sub_ok);
        break;
      case TrackerRefresh::warm:
        r = index_.query_admissible(sub.data(), m, K, sub_ok, start.data());
        break;
      case TrackerRefresh::cold:
        r = index_.query_admissible(sub.data(), m, K, sub_ok);
        break;
    }
  } else {
    switch (opt_.refresh) {
      case TrackerRefresh::exact:
        r = index_.query_exact(sub.data(), m, K);
        break;
      case TrackerRefresh::warm:
        r = index_.query_warm(sub.data(), m, K, start.data());
        break;
      case TrackerRefresh::cold:
        r = index_.query(sub.data(), m, K);
        break;
    }
  }
#pragma omp parallel for schedule(dynamic, 64)
  for (int64_t i = 0; i < m; ++i) {
    const int64_t q = rows[i];
    const float* x = queries + q * d;
    std::copy_n(x, d, anchors_.data() + q * d);
    double radius = 0.0;
    int64_t filled = 0;
    TopKRow row(k, out.ids.data() + q * k, out.sq_distances.data() + q * k);
    for (int64_t j = 0; j < K; ++j) {
      const int64_t id = r.id(i, j);
      lists_[q * K + j] = id;
      if (id < 0) continue;
      ++filled;
      float* p = list_points_.data() + (q * K + j) * d;
      index_.get_point(id, p);
      const double dist = distance_d(x, p, d);
      radius = std::max(radius, dist);
      const float sq = static_cast<float>(dist * dist);
      if (row.accepts(sq, id)) row.insert(sq, id);
    }
    // A list holding every (admissible) data point leaves nothing outside to bound:
    // unrestricted, when it holds all n points; restricted, when fewer than K were
    // found, since the restricted search ends with an exhaustive scan.
    const bool complete = admissible != nullptr ? filled < K : filled == n;
    radius_[q] = complete ? std::numeric_limits<double>::infinity() : radius;
    valid_[q] = 1;
  }
}

}  // namespace search
}  // namespace grainlab
