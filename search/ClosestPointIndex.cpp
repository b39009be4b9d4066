/// \file ClosestPointIndex.cpp
/// \brief Input validation, result normalization, the restricted (admissible) search
///        and saving, shared by all index kinds.
#include "search/ClosestPointIndex.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "search/FiniteCheck.hpp"
#include "search/IndexFile.hpp"
#include "search/SearchError.hpp"
#include "search/TopK.hpp"

namespace grainlab {
namespace search {
namespace detail {

void check_finite_rows(const float* rows, int64_t n, int d, const std::string& index, const char* what) {
  int64_t bad = n;
#pragma omp parallel for reduction(min : bad) schedule(static)
  for (int64_t i = 0; i < n; ++i) {
    for (int j = 0; j < d; ++j) {
      if (!std::isfinite(rows[i * d + j])) {
        bad = std::min(bad, i);
        break;
      }
    }
  }
  if (bad == n) return;
  int col = 0;
  while (std::isfinite(rows[bad * d + col])) ++col;
  fail("search index '", index, "': ", what, " row ", bad, " holds a non-finite value (", rows[bad * d + col],
       " in column ", col, ")");
}

}  // namespace detail

namespace {

/// Unfilled slots: id -1 and distance +infinity, whatever the backend wrote.
void normalize(KnnResult& r) {
  for (size_t i = 0; i < r.ids.size(); ++i)
    if (r.ids[i] < 0) {
      r.ids[i] = -1;
      r.sq_distances[i] = std::numeric_limits<float>::infinity();
    }
}

KnnResult empty_result(int64_t nq, int64_t k) {
  KnnResult r;
  r.k = k;
  r.ids.assign(static_cast<size_t>(nq * k), -1);
  r.sq_distances.assign(static_cast<size_t>(nq * k), std::numeric_limits<float>::infinity());
  return r;
}

/// Largest number of (query, candidate) pairs held at once by the restricted search.
constexpr int64_t kMaxCandidatePairs = int64_t(1) << 24;

}  // namespace

void ClosestPointIndex::build(const float* points, int64_t n) {
  check(n >= 1, "search index '", name(), "': build needs at least one data point, got ", n);
  check(points != nullptr, "search index '", name(), "': build got a null data pointer");
  check(n <= std::numeric_limits<int32_t>::max(), "search index '", name(), "': ", n,
        " data points exceed the 2^31-1 supported");
  detail::check_finite_rows(points, n, dims(), name(), "data");
  do_build(points, n);
}

KnnResult ClosestPointIndex::query(const float* queries, int64_t nq, int64_t k) const {
  check(k >= 1, "search index '", name(), "': k must be at least 1, got ", k);
  detail::check_finite_rows(queries, nq, dims(), name(), "query");
  KnnResult r = empty_result(nq, k);
  if (nq == 0 || size() == 0) return r;
  do_query(queries, nq, k, r.ids.data(), r.sq_distances.data());
  normalize(r);
  return r;
}

KnnResult ClosestPointIndex::query_exact(const float* queries, int64_t nq, int64_t k) const {
  check(k >= 1, "search index '", name(), "': k must be at least 1, got ", k);
  detail::check_finite_rows(queries, nq, dims(), name(), "query");
  KnnResult r = empty_result(nq, k);
  if (nq == 0 || size() == 0) return r;
  do_query_exact(queries, nq, k, r.ids.data(), r.sq_distances.data());
  normalize(r);
  return r;
}

KnnResult ClosestPointIndex::query_warm(const float* queries, int64_t nq, int64_t k, const int64_t* previous,
                                        WarmStats* stats) const {
  check(k >= 1, "search index '", name(), "': k must be at least 1, got ", k);
  check(previous != nullptr || nq == 0, "search index '", name(), "': query_warm needs the previous ids");
  detail::check_finite_rows(queries, nq, dims(), name(), "query");
  const int64_t n = size();
  for (int64_t q = 0; q < nq; ++q)
    check(previous[q] >= -1 && previous[q] < n, "search index '", name(), "': previous id ", previous[q],
          " of query row ", q, " is outside [-1, ", n, ")");
  WarmStats local;
  local.queries = nq;
  KnnResult r = empty_result(nq, k);
  if (nq > 0 && n > 0) {
    do_query_warm(queries, nq, k, previous, r.ids.data(), r.sq_distances.data(), local);
    normalize(r);
  }
  if (stats != nullptr) *stats = local;
  return r;
}

void ClosestPointIndex::do_query_warm(const float* queries, int64_t nq, int64_t k, const int64_t* previous,
                                      int64_t* ids, float* sqd, WarmStats& stats) const {
  do_query(queries, nq, k, ids, sqd);
  for (int64_t q = 0; q < nq; ++q) {
    if (previous[q] < 0) continue;
    ++stats.warm_started;
    if (ids[q * k] != previous[q]) ++stats.moved;
  }
}

int64_t ClosestPointIndex::do_scan_admissible(const float* query, int64_t query_row, int64_t k,
                                              const AdmissibleFn& admissible, int64_t* ids,
                                              float* sqd) const {
  const int64_t n = size();
  std::vector<int64_t> cid;
  std::vector<float> cd;
  for (int64_t kc = std::min(n, std::max<int64_t>(64, 16 * k));; kc = std::min(n, 4 * kc)) {
    cid.assign(static_cast<size_t>(kc), -1);
    cd.assign(static_cast<size_t>(kc), 0.0f);
    do_query_exact(query, 1, kc, cid.data(), cd.data());
    TopKRow row(k, ids, sqd);
    for (int64_t j = 0; j < kc && !row.full(); ++j)
      if (cid[j] >= 0 && admissible(query_row, cid[j])) row.insert(cd[j], cid[j]);
    if (row.full() || kc == n) return row.count();
  }
}

KnnResult ClosestPointIndex::query_admissible(const float* queries, int64_t nq, int64_t k,
                                              const AdmissibleFn& admissible, const int64_t* previous,
                                              RestrictedStats* stats) const {
  return restricted_search(queries, nq, k, admissible, previous, stats, false);
}

KnnResult ClosestPointIndex::query_admissible_exact(const float* queries, int64_t nq, int64_t k,
                                                    const AdmissibleFn& admissible,
                                                    RestrictedStats* stats) const {
  return restricted_search(queries, nq, k, admissible, nullptr, stats, true);
}

KnnResult ClosestPointIndex::restricted_search(const float* queries, int64_t nq, int64_t k,
                                               const AdmissibleFn& admissible, const int64_t* previous,
                                               RestrictedStats* stats, bool exact_candidates) const {
  check(k >= 1, "search index '", name(), "': k must be at least 1, got ", k);
  check(static_cast<bool>(admissible), "search index '", name(), "': query_admissible needs a predicate");
  detail::check_finite_rows(queries, nq, dims(), name(), "query");
  const int64_t n = size();
  const int d = dims();
  if (previous != nullptr)
    for (int64_t q = 0; q < nq; ++q)
      check(previous[q] >= -1 && previous[q] < n, "search index '", name(), "': previous id ", previous[q],
            " of query row ", q, " is outside [-1, ", n, ")");
  RestrictedStats st;
  st.queries = nq;
  KnnResult r = empty_result(nq, k);
  if (nq == 0 || n == 0) {
    if (stats != nullptr) *stats = st;
    return r;
  }

  std::vector<int64_t> pending(static_cast<size_t>(nq));
  for (int64_t q = 0; q < nq; ++q) pending[q] = q;
  std::vector<float> sub_q;
  std::vector<int64_t> sub_prev, cid;
  std::vector<float> cd;
  std::vector<char> complete;
  // Candidate rounds: k_c nearest by the index itself, filtered by the predicate. For
  // an exact index the first k admissible entries of an exact k_c-list are the exact
  // answer; approximate indices widen k_c x4 up to k_max before the exact fallback.
  const bool exact = exact_candidates || is_exact();
  const int64_t k_first = std::min(n, std::max<int64_t>(16, 4 * k));
  const int64_t k_max = exact ? k_first : std::min(n, std::max<int64_t>(1024, 64 * k));
  bool first_round = true;
  for (int64_t kc = k_first; !pending.empty();) {
    std::vector<int64_t> still;
    const int64_t chunk = std::max<int64_t>(1, kMaxCandidatePairs / kc);
    for (size_t c0 = 0; c0 < pending.size(); c0 += static_cast<size_t>(chunk)) {
      const size_t c1 = std::min(pending.size(), c0 + static_cast<size_t>(chunk));
      const int64_t m = static_cast<int64_t>(c1 - c0);
      sub_q.resize(static_cast<size_t>(m * d));
      for (int64_t i = 0; i < m; ++i) std::copy_n(queries + pending[c0 + i] * d, d, sub_q.data() + i * d);
      cid.assign(static_cast<size_t>(m * kc), -1);
      cd.assign(static_cast<size_t>(m * kc), 0.0f);
      if (exact_candidates) {
        do_query_exact(sub_q.data(), m, kc, cid.data(), cd.data());
      } else if (first_round && previous != nullptr) {
        sub_prev.resize(static_cast<size_t>(m));
        for (int64_t i = 0; i < m; ++i) sub_prev[i] = previous[pending[c0 + i]];
        WarmStats ignored;
        do_query_warm(sub_q.data(), m, kc, sub_prev.data(), cid.data(), cd.data(), ignored);
      } else {
        do_query(sub_q.data(), m, kc, cid.data(), cd.data());
      }
      complete.assign(static_cast<size_t>(m), 0);
      const bool exhaustive = exact && kc == n;
#pragma omp parallel for schedule(dynamic, 16)
      for (int64_t i = 0; i < m; ++i) {
        const int64_t q = pending[c0 + i];
        TopKRow row(k, r.ids.data() + q * k, r.sq_distances.data() + q * k);
        int64_t j = 0;
        for (; j < kc && !row.full(); ++j) {
          const int64_t id = cid[i * kc + j];
          if (id >= 0 && admissible(q, id)) row.insert(cd[i * kc + j], id);
        }
        // Approximate lists are least reliable in their tail: accept only when the k
        // admissible points lie in the first half, else widen (or fall back).
        complete[i] = (row.full() && (exact || 2 * j <= kc)) || exhaustive ? 1 : 0;
      }
      for (int64_t i = 0; i < m; ++i) {
        if (!complete[i]) {
          still.push_back(pending[c0 + i]);
          continue;
        }
        if (first_round)
          ++st.first_pass;
        else
          ++st.widened;
        if (r.ids[pending[c0 + i] * k + k - 1] < 0) ++st.incomplete;
      }
    }
    pending.swap(still);
    first_round = false;
    if (kc >= k_max) break;
    kc = std::min(k_max, 4 * kc);
  }

  // Exact fallback, query by query (the scans parallelize over the data inside).
  st.exact_fallback = static_cast<int64_t>(pending.size());
  for (const int64_t q : pending) {
    const int64_t found = do_scan_admissible(queries + q * d, q, k, admissible, r.ids.data() + q * k,
                                             r.sq_distances.data() + q * k);
    if (found < k) ++st.incomplete;
  }
  normalize(r);
  if (stats != nullptr) *stats = st;
  return r;
}

void ClosestPointIndex::get_point(int64_t id, float* out) const {
  check(id >= 0 && id < size(), "search index '", name(), "': point id ", id, " is outside [0, ", size(),
        ")");
  do_get_point(id, out);
}

void ClosestPointIndex::save(const std::string& path, const std::string& transform) const {
  SavedIndexInfo info;
  info.schema_version = detail::kIndexFileSchemaVersion;
  info.spec = name();
  info.dims = dims();
  info.size = size();
  info.metric = "L2";
  info.transform = transform;
  detail::AtomicOutputFile out(path);
  detail::write_index_header(out.get(), path, info);
  write_payload(out.get(), path);
  out.commit();
}

}  // namespace search
}  // namespace grainlab
