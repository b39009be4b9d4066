#include "ddsolver/core/CertifiedSearch.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "host/common/Error.hpp"
#include "search/SearchError.hpp"

namespace grainlab {
namespace dd {

std::vector<float> gather_rows(const std::vector<float>& q, const std::vector<int64_t>& rows, size_t c0,
                               int64_t np, int d) {
  std::vector<float> batch(static_cast<size_t>(np * d));
  for (int64_t p = 0; p < np; ++p)
    std::copy_n(&q[static_cast<size_t>(rows[c0 + static_cast<size_t>(p)] * d)], d,
                &batch[static_cast<size_t>(p * d)]);
  return batch;
}

void AdmissibleCandidate::offer(int64_t i, double t, double m, const double* blocks, int nb) {
  if (t < total || (t == total && i < id)) {
    id = i;
    total = t;
    mechanical = m;
    std::copy_n(blocks, nb, a);
  }
}

void ParameterFreeSearch::run(const search::ClosestPointIndex& index, const std::vector<float>& qf, int w,
                              double r, double data_sq_radius, int nb, const OptimalDistanceFn& optimal,
                              const std::vector<double>& prev_d, std::vector<int64_t>& best,
                              std::vector<double>& best_d, std::vector<double>& best_a,
                              CertifiedAssignStats& stats) {
  constexpr size_t B = kMaxMetricBlocks;
  const int64_t n = index.size();
  const int64_t nq = static_cast<int64_t>(qf.size()) / w;
  std::vector<int64_t> pending;
  for (int64_t e = 0; e < nq; ++e) pending.push_back(e);
  // Each query starts at the list length that certified it last time (same material
  // point count), halved when half of that list already sufficed; lists double until
  // certified. Queries of equal length share one index call.
  if (static_cast<int64_t>(start_k_.size()) != nq) start_k_.assign(static_cast<size_t>(nq), initial_k_);
  std::vector<int64_t> kq(static_cast<size_t>(nq));
  for (int64_t e = 0; e < nq; ++e) kq[static_cast<size_t>(e)] = std::min(start_k_[static_cast<size_t>(e)], n);
  int64_t evaluated = 0, max_k = 0;
  auto bound_at = [&](const search::KnnResult& res, int64_t p, int64_t j, double q2) {
    return (double(res.sq_distance(p, j)) - kFloatDistanceMargin * (q2 + data_sq_radius)) / r;
  };
  auto run_group = [&](int64_t k, const std::vector<int64_t>& group, std::vector<int64_t>& next) {
    const int64_t chunk = std::max<int64_t>(1, kMaxBatchPairs / k);
    for (size_t c0 = 0; c0 < group.size(); c0 += static_cast<size_t>(chunk)) {
      const int64_t np = std::min<int64_t>(chunk, static_cast<int64_t>(group.size() - c0));
      const std::vector<float> batch = gather_rows(qf, group, c0, np, w);
      search::KnnResult res;
      try {
        res = index.query(batch.data(), np, k);
      } catch (const search::SearchError& e) {
        throw Error(cat(what_, " (", index.name(), "): ", e.what()));
      }
      std::vector<char> done(static_cast<size_t>(np), 0);
#pragma omp parallel reduction(+ : evaluated)
      {
        double a[B];
#pragma omp for schedule(dynamic, 16)
        for (int64_t p = 0; p < np; ++p) {
          const size_t e = static_cast<size_t>(group[c0 + p]);
          for (int64_t j = 0; j < k; ++j) {
            const int64_t id = res.id(p, j);
            if (id < 0) break;
            ++evaluated;
            const double d = optimal(static_cast<int64_t>(e), id, a, nullptr);
            if (d < best_d[e] || (d == best_d[e] && id < best[e])) {
              best_d[e] = d;
              best[e] = id;
              std::copy_n(a, nb, &best_a[e * B]);
            }
          }
          // Certified when every point outside the list has d_opt >= d_ref / r > the best.
          double q2 = 0;
          for (int j = 0; j < w; ++j)
            q2 += double(batch[static_cast<size_t>(p * w + j)]) * batch[static_cast<size_t>(p * w + j)];
          const double found = std::min(best_d[e], prev_d[e]);
          done[static_cast<size_t>(p)] =
              k >= n || res.id(p, k - 1) < 0 || bound_at(res, p, k - 1, q2) > found || !index.is_exact();
          if (done[static_cast<size_t>(p)]) {
            // Next call: the shortest halving of this list that would have certified it.
            int64_t kk = k;
            while (kk / 2 >= initial_k_ && res.id(p, kk / 2 - 1) >= 0 &&
                   bound_at(res, p, kk / 2 - 1, q2) > found)
              kk /= 2;
            start_k_[e] = kk;
          }
        }
      }
      for (int64_t p = 0; p < np; ++p)
        if (!done[static_cast<size_t>(p)]) next.push_back(group[c0 + p]);
    }
    max_k = std::max(max_k, k);
  };
  // Queries whose list would hold more than 1/32 of the data are answered by an exact
  // scan of d_opt over all points (cheaper than a k-nearest search with such k); the scan
  // also counts the points with d_ref <= r d_opt (+ margin) to size the next call's list.
  const int64_t scan_k = std::max<int64_t>(initial_k_, n / kScanFraction);
  auto scan_group = [&](const std::vector<int64_t>& group) {
#pragma omp parallel reduction(+ : evaluated)
    {
      double a[B];
#pragma omp for schedule(dynamic, 1)
      for (size_t p = 0; p < group.size(); ++p) {
        const size_t e = static_cast<size_t>(group[p]);
        std::vector<double> dref(static_cast<size_t>(n));
        for (int64_t id = 0; id < n; ++id) {
          const double d = optimal(static_cast<int64_t>(e), id, a, &dref[static_cast<size_t>(id)]);
          if (d < best_d[e] || (d == best_d[e] && id < best[e])) {
            best_d[e] = d;
            best[e] = id;
            std::copy_n(a, nb, &best_a[e * B]);
          }
        }
        evaluated += n;
        double q2 = 0;
        for (int j = 0; j < w; ++j)
          q2 += double(qf[e * static_cast<size_t>(w) + j]) * qf[e * static_cast<size_t>(w) + j];
        const double reach =
            r * std::min(best_d[e], prev_d[e]) + kFloatDistanceMargin * (q2 + data_sq_radius);
        int64_t needed = 1;
        for (double v : dref) needed += v <= reach;
        int64_t kk = initial_k_;
        while (kk < needed && kk < n) kk *= 2;
        start_k_[e] = std::min(kk, n);
      }
    }
    max_k = n;
  };
  while (!pending.empty()) {
    ++stats.rounds;
    std::map<int64_t, std::vector<int64_t>> groups;
    std::vector<int64_t> scan;
    for (int64_t e : pending) {
      if (kq[static_cast<size_t>(e)] > scan_k && index.is_exact())
        scan.push_back(e);
      else
        groups[kq[static_cast<size_t>(e)]].push_back(e);
    }
    std::vector<int64_t> next;
    if (!scan.empty()) scan_group(scan);
    for (const auto& g : groups) run_group(g.first, g.second, next);
    for (int64_t e : next) kq[static_cast<size_t>(e)] = std::min(2 * kq[static_cast<size_t>(e)], n);
    pending.swap(next);
  }
  stats.candidates = evaluated;
  stats.max_candidates = max_k;
}

void certified_admissible_search(const search::ClosestPointIndex& index, const std::vector<float>& qf, int di,
                                 int64_t n, double r, double data_sq_radius, int64_t initial_k,
                                 const search::AdmissibleFn& admissible, const OfferFn& offer,
                                 const std::vector<AdmissibleCandidate>& prev,
                                 std::vector<AdmissibleCandidate>& best, CertifiedAssignStats& stats,
                                 const std::string& what) {
  const bool exact = index.is_exact();
  const int64_t nq = static_cast<int64_t>(qf.size()) / di;
  std::vector<int64_t> pending;
  for (int64_t e = 0; e < nq; ++e) pending.push_back(e);
  std::vector<double> q2(static_cast<size_t>(nq), 0.0);
  for (int64_t e = 0; e < nq; ++e)
    for (int j = 0; j < di; ++j)
      q2[static_cast<size_t>(e)] +=
          double(qf[static_cast<size_t>(e * di + j)]) * qf[static_cast<size_t>(e * di + j)];

  int64_t evaluated = 0, max_k = 0;
  const int64_t scan_k = std::max<int64_t>(initial_k, n / kScanFraction);
  for (int64_t k = std::min(std::max<int64_t>(initial_k, 1), n); !pending.empty(); k = std::min(2 * k, n)) {
    ++stats.rounds;
    max_k = std::max(max_k, k);
    std::vector<int64_t> next;
    if (k > scan_k && exact) {
      // Exact scan over the admissible points (cheaper than a k-nearest search with such k).
      stats.scanned += static_cast<int64_t>(pending.size());
      max_k = n;
#pragma omp parallel for schedule(dynamic, 1) reduction(+ : evaluated)
      for (size_t p = 0; p < pending.size(); ++p) {
        const int64_t e = pending[p];
        for (int64_t id = 0; id < n; ++id)
          if (admissible(e, id)) {
            offer(e, id, best[static_cast<size_t>(e)]);
            ++evaluated;
          }
      }
      break;
    }
    const int64_t chunk = std::max<int64_t>(1, kMaxBatchPairs / k);
    for (size_t c0 = 0; c0 < pending.size(); c0 += static_cast<size_t>(chunk)) {
      const int64_t np = std::min<int64_t>(chunk, static_cast<int64_t>(pending.size() - c0));
      const std::vector<float> batch = gather_rows(qf, pending, c0, np, di);
      search::KnnResult res;
      search::RestrictedStats rs;
      try {
        res = index.query_admissible(
            batch.data(), np, k, [&](int64_t p, int64_t id) { return admissible(pending[c0 + p], id); },
            nullptr, &rs);
      } catch (const search::SearchError& err) {
        throw Error(cat(what, " (", index.name(), "): ", err.what()));
      }
      stats.restricted.queries += rs.queries;
      stats.restricted.first_pass += rs.first_pass;
      stats.restricted.widened += rs.widened;
      stats.restricted.exact_fallback += rs.exact_fallback;
      stats.restricted.incomplete += rs.incomplete;
      std::vector<char> done(static_cast<size_t>(np), 0);
#pragma omp parallel for schedule(dynamic, 16) reduction(+ : evaluated)
      for (int64_t p = 0; p < np; ++p) {
        const int64_t e = pending[c0 + p];
        const size_t se = static_cast<size_t>(e);
        for (int64_t j = 0; j < k && res.id(p, j) >= 0; ++j, ++evaluated) offer(e, res.id(p, j), best[se]);
        // Every admissible point outside the list has a reference distance >= the k-th
        // one (exact kinds), hence an exact distance >= (that - float margin) / r.
        const double found = std::min(best[se].total, prev[se].total);
        const bool all_seen = res.id(p, k - 1) < 0 || k >= n;
        const double bound =
            (double(res.sq_distance(p, k - 1)) - kFloatDistanceMargin * (q2[se] + data_sq_radius)) / r;
        done[static_cast<size_t>(p)] = all_seen || !exact || bound > found;
      }
      for (int64_t p = 0; p < np; ++p)
        if (!done[static_cast<size_t>(p)]) next.push_back(pending[c0 + p]);
    }
    pending.swap(next);
  }
  stats.candidates = evaluated;
  stats.max_candidates = max_k;
}

}  // namespace dd
}  // namespace grainlab
