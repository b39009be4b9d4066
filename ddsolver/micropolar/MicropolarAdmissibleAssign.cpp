/// \file MicropolarAdmissibleAssign.cpp
/// \brief MicropolarIndexedAssigner::assign_admissible: the micropolar closest-point
///        projection with a history (the energy history of thesis section 6.4, restricting
///        the candidates, or the internal variables), both metrics.
#include <algorithm>
#include <chrono>
#include <cmath>

#include "ddsolver/micropolar/MicropolarAssignDetail.hpp"
#include "ddsolver/micropolar/MicropolarAssigners.hpp"
#include "host/common/Error.hpp"
#include "host/common/Timing.hpp"
#include "search/SearchError.hpp"

namespace grainlab {
namespace dd {
namespace {

using micropolar_detail::kFloatDistanceMargin;
using micropolar_detail::kMaxBatchPairs;
using micropolar_detail::kScanFraction;

/// Best admissible candidate of one material point: id (ties: lower id), total distance
/// (state + history term), mechanical part (Eq. 6.9) and block moduli.
struct Best {
  int64_t id = -1;
  double total = INFINITY;
  double mechanical = INFINITY;
  double a[6] = {0, 0, 0, 0, 0, 0};
  void offer(int64_t i, double t, double m, const double* blocks, int nb) {
    if (t < total || (t == total && i < id)) {
      id = i;
      total = t;
      mechanical = m;
      std::copy_n(blocks, nb, a);
    }
  }
};

}  // namespace

double MicropolarIndexedAssigner::history_term(int64_t e, int64_t id) const {
  double t = 0;
  if (energy_scale_ > 0) {
    const double d = energy_scale_ * (history_->data_dissipation(id) - history_->state(e).D);
    t += d * d;
  }
  for (size_t c = 0; c < internal_weight_.size(); ++c) {
    const double d = internal_weight_[c] * (internal_->data(id)[c] - internal_->state(e)[c]);
    t += d * d;
  }
  return t;
}

void MicropolarIndexedAssigner::assign_admissible(const std::vector<double>& states,
                                                  std::vector<int64_t>& ids,
                                                  std::vector<MicropolarModuli>& metric,
                                                  std::vector<double>& distance, int64_t initial_k) {
  require(history_ != nullptr || internal_ != nullptr,
          "internal: micropolar history assignment without a history");
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<double> qb;
  const std::vector<float> qf = make_queries(states, qb);
  const int w = layout().state();
  const int di = index().dims();
  const int nb = metric_.basis().blocks();
  const int64_t nq = static_cast<int64_t>(qb.size()) / w;
  const int64_t n = data_.n;
  const double r = parameter_free_ ? metric_.options().bound_ratio : 1.0;
  const bool exact = index().is_exact();
  prepare_outputs(nq, ids, metric, distance);
  stats_ = MicropolarAssignStats();
  stats_.queries = nq;
  stats_.certified = exact;

  // The energy history admits by Eq. 6.31; the internal variables admit every data point.
  const MicropolarEnergyHistory* hist = history_;
  auto admissible = [&](int64_t e, int64_t id) { return !hist || hist->admissible(e, data_.point(id), id); };
  // Exact distance of point e to data point id: Eq. 6.9 (fixed or minimised over the
  // metric; the history term does not depend on the metric) plus the history term.
  auto offer = [&](int64_t e, int64_t id, double* pb, Best& b) {
    double bx[6], by[6], a[6];
    data_blocks(id, pb);
    metric_.basis().block_norms(&qb[static_cast<size_t>(e * w)], pb, bx, by);
    double m;
    if (parameter_free_) {
      m = metric_.optimal_from_norms(bx, by, a);
    } else {
      m = metric_.fixed_from_norms(bx, by);
      std::copy_n(metric_.reference_blocks().begin(), nb, a);
    }
    b.offer(id, m + history_term(e, id), m, a, nb);
  };
  std::vector<Best> best(static_cast<size_t>(nq)), prev(static_cast<size_t>(nq));
  std::vector<int64_t> pending;
  {
    std::vector<double> pb(static_cast<size_t>(w));
    for (int64_t e = 0; e < nq; ++e) {
      pending.push_back(e);
      const int64_t cur = ids[static_cast<size_t>(e)];
      if (warm_ && cur >= 0 && admissible(e, cur)) offer(e, cur, pb.data(), prev[static_cast<size_t>(e)]);
    }
  }
  std::vector<double> q2(static_cast<size_t>(nq), 0.0);
  for (int64_t e = 0; e < nq; ++e)
    for (int j = 0; j < di; ++j)
      q2[static_cast<size_t>(e)] +=
          double(qf[static_cast<size_t>(e * di + j)]) * qf[static_cast<size_t>(e * di + j)];

  int64_t evaluated = 0, max_k = 0;
  const int64_t scan_k = std::max<int64_t>(initial_k, n / kScanFraction);
  for (int64_t k = std::min(std::max<int64_t>(initial_k, 1), n); !pending.empty(); k = std::min(2 * k, n)) {
    ++stats_.rounds;
    max_k = std::max(max_k, k);
    std::vector<int64_t> next;
    if (k > scan_k && exact) {
      // Exact scan over the admissible points (cheaper than a k-nearest search with such k).
      stats_.scanned += static_cast<int64_t>(pending.size());
      max_k = n;
#pragma omp parallel reduction(+ : evaluated)
      {
        std::vector<double> pb(static_cast<size_t>(w));
#pragma omp for schedule(dynamic, 1)
        for (size_t p = 0; p < pending.size(); ++p) {
          const int64_t e = pending[p];
          for (int64_t id = 0; id < n; ++id)
            if (admissible(e, id)) {
              offer(e, id, pb.data(), best[static_cast<size_t>(e)]);
              ++evaluated;
            }
        }
      }
      break;
    }
    const int64_t chunk = std::max<int64_t>(1, kMaxBatchPairs / k);
    for (size_t c0 = 0; c0 < pending.size(); c0 += static_cast<size_t>(chunk)) {
      const int64_t np = std::min<int64_t>(chunk, static_cast<int64_t>(pending.size() - c0));
      const std::vector<float> batch = micropolar_detail::gather_rows(qf, pending, c0, np, di);
      search::KnnResult res;
      search::RestrictedStats rs;
      try {
        res = index().query_admissible(
            batch.data(), np, k, [&](int64_t p, int64_t id) { return admissible(pending[c0 + p], id); },
            nullptr, &rs);
      } catch (const search::SearchError& err) {
        throw Error(cat("micropolar closest-point search (", index().name(), "): ", err.what()));
      }
      stats_.restricted.queries += rs.queries;
      stats_.restricted.first_pass += rs.first_pass;
      stats_.restricted.widened += rs.widened;
      stats_.restricted.exact_fallback += rs.exact_fallback;
      stats_.restricted.incomplete += rs.incomplete;
      std::vector<char> done(static_cast<size_t>(np), 0);
#pragma omp parallel reduction(+ : evaluated)
      {
        std::vector<double> pb(static_cast<size_t>(w));
#pragma omp for schedule(dynamic, 16)
        for (int64_t p = 0; p < np; ++p) {
          const int64_t e = pending[c0 + p];
          const size_t se = static_cast<size_t>(e);
          for (int64_t j = 0; j < k && res.id(p, j) >= 0; ++j, ++evaluated)
            offer(e, res.id(p, j), pb.data(), best[se]);
          // Every admissible point outside the list has a reference distance >= the k-th
          // one (exact kinds), hence an exact distance >= (that - float margin) / r.
          const double found = std::min(best[se].total, prev[se].total);
          const bool all_seen = res.id(p, k - 1) < 0 || k >= n;
          const double bound =
              (double(res.sq_distance(p, k - 1)) - kFloatDistanceMargin * (q2[se] + data_sq_radius_)) / r;
          done[static_cast<size_t>(p)] = all_seen || !exact || bound > found;
        }
      }
      for (int64_t p = 0; p < np; ++p)
        if (!done[static_cast<size_t>(p)]) next.push_back(pending[c0 + p]);
    }
    pending.swap(next);
  }

  int64_t changed = 0;
  for (int64_t e = 0; e < nq; ++e) {
    const size_t se = static_cast<size_t>(e);
    const Best& b = best[se];
    const Best& pv = prev[se];
    require(
        b.id >= 0 || pv.id >= 0,
        "micropolar data-driven solver: no admissible data point for material point ", e,
        " (every data point violates the dissipation inequality, thesis Eq. 6.31, from its converged state)");
    const Best& chosen = micropolar_detail::replaces(b.id, b.total, pv.id, pv.total) ? b : pv;
    changed += chosen.id != ids[se];
    ids[se] = chosen.id;
    distance[se] = chosen.mechanical;
    metric[se] = parameter_free_ ? metric_.basis().moduli_from_blocks(chosen.a, metric_.options().reference)
                                 : metric_.options().reference;
  }
  stats_.changed = changed;
  stats_.candidates = evaluated;
  stats_.max_candidates = max_k;
  stats_.search_ms = ms_since(t0);
}

}  // namespace dd
}  // namespace grainlab
