#include "ddsolver/cauchy/DataAssigner.hpp"

#include <chrono>
#include <cmath>

#include "host/common/Error.hpp"
#include "host/common/Timing.hpp"
#include "search/SearchError.hpp"

namespace grainlab {
namespace dd {

DataAssigner::DataAssigner(const DataPoints& data, const Metric& metric, const HistorySpec& history,
                           StateCoordinates state, const std::string& index_spec, bool warm_start)
    : data_(data), history_(history), space_(metric, history, data, state) {
  const auto t0 = std::chrono::steady_clock::now();
  try {
    // One float copy of the coordinates: the k-d tree adopts it, other kinds copy and free it.
    search_.reset(search::build_index(index_spec, space_.dims(), space_.data_coordinates(data)), warm_start);
  } catch (const search::SearchError& e) {
    throw Error(cat("closest-point index '", index_spec, "': ", e.what()));
  }
  build_ms_ = ms_since(t0);
}

DataAssigner::DataAssigner(const DataPoints& data, const Metric& metric, const HistorySpec& history,
                           StateCoordinates state, std::unique_ptr<search::ClosestPointIndex> index,
                           bool warm_start)
    : data_(data), history_(history), space_(metric, history, data, state) {
  require(index != nullptr, "internal: null index");
  require(index->dims() == space_.dims(), "closest-point index '", index->name(), "' has dimension ",
          index->dims(), ", the phase space (", space_.describe(), ") needs ", space_.dims());
  require(index->size() == data.n, "closest-point index '", index->name(), "' holds ", index->size(),
          " points, the material data set has ", data.n, " (index built from another data set?)");
  search_.reset(std::move(index), warm_start);
}

std::string DataAssigner::description() const {
  const std::string pf =
      pf_ ? cat("; parameter-free isotropic metric (Eq. 6.9), 3K and 2G within a factor ",
                pf_->options().bound_ratio, " of the reference (K=", pf_->options().reference.bulk,
                " G=", pf_->options().reference.shear, "), ",
                search_.index().is_exact() ? "certified exact" : "not certified")
          : std::string();
  return cat("Cauchy phase space (", space_.describe(), "), index ", search_.index().name(), pf);
}

void DataAssigner::set_tracker(bool enabled, const search::TrackerOptions& options) {
  require(!enabled || !pf_,
          "parameter-free Cauchy assigner: the certified tracker serves the fixed metric only (the "
          "parameter-free search certifies its own candidate lists); use the fixed metric or no tracker");
  search_.set_tracker(enabled, options);
  tracker_ = enabled;
}

void DataAssigner::set_parameter_free(const ParameterFreeOptions& options) {
  require(space_.state() == StateCoordinates::StrainStress,
          "parameter-free metric: needs the full state (strain and stress) in the search; the "
          "minimisation over the metric is degenerate on one half alone");
  require(!tracker_, "parameter-free metric: the certified tracker serves the fixed metric only; disable it");
  require(options.initial_candidates >= 1,
          "parameter-free assigner: initial candidate count must be >= 1, got ", options.initial_candidates);
  CauchyMetricOptions o;
  o.reference = CauchyIsotropicMetric::moduli_of(space_.metric(), "parameter-free metric");
  o.bound_ratio = options.bound_ratio;
  pf_ = std::make_unique<CauchyIsotropicMetric>(o);
  pf_search_ = std::make_unique<ParameterFreeSearch>("closest-point search", options.initial_candidates);
  const int d = space_.dims();
  const int64_t n = data_.n;
  double radius = 0;
#pragma omp parallel if (n > 4096) reduction(max : radius)
  {
    std::vector<double> c(static_cast<size_t>(d));
#pragma omp for schedule(static)
    for (int64_t i = 0; i < n; ++i) {
      space_.point(data_, i, c.data());
      double r2 = 0;
      for (int j = 0; j < d; ++j) r2 += c[static_cast<size_t>(j)] * c[static_cast<size_t>(j)];
      radius = std::max(radius, r2);
    }
  }
  data_sq_radius_ = radius;
}

const CauchyIsotropicMetric& DataAssigner::parameter_free_metric() const {
  require(pf_ != nullptr, "internal: the assigner uses the fixed metric");
  return *pf_;
}

std::vector<float> DataAssigner::make_queries(const std::vector<Vec6>& eps, const std::vector<Vec6>& sig,
                                              const std::vector<HistoryState>& hist,
                                              std::vector<double>& qd) const {
  const int64_t nq = static_cast<int64_t>(eps.size());
  const int d = space_.dims();
  require(sig.size() == eps.size() && hist.size() == eps.size(), "internal: query arrays of different sizes");
  qd.resize(static_cast<size_t>(nq * d));
  std::vector<float> qf(static_cast<size_t>(nq * d));
#pragma omp parallel for schedule(static) if (nq > 512)
  for (int64_t e = 0; e < nq; ++e) {
    space_.query(eps[static_cast<size_t>(e)], sig[static_cast<size_t>(e)], hist[static_cast<size_t>(e)],
                 &qd[static_cast<size_t>(e * d)]);
    for (int c = 0; c < d; ++c)
      qf[static_cast<size_t>(e * d + c)] = static_cast<float>(qd[static_cast<size_t>(e * d + c)]);
  }
  for (int64_t i = 0; i < nq * d; ++i)
    require(std::isfinite(qd[static_cast<size_t>(i)]), "data-driven solver: local state of material point ",
            i / d, " is not finite (diverged?)");
  return qf;
}

search::AdmissibleFn DataAssigner::admissible_fn(const std::vector<HistoryState>& hist) const {
  const DataPoints* data = &data_;
  const HistorySpec* h = &history_;
  const std::vector<HistoryState>* hs = &hist;
  return [data, h, hs](int64_t q, int64_t id) {
    const HistoryState& s = (*hs)[static_cast<size_t>(q)];
    return dissipation_admissible(*h, s.eps, s.sig, s.A, s.D, data->strain(id), data->stress(id),
                                  data->A[static_cast<size_t>(id)], data->D[static_cast<size_t>(id)]);
  };
}

int64_t DataAssigner::assign(const std::vector<Vec6>& eps, const std::vector<Vec6>& sig,
                             const std::vector<HistoryState>& hist, std::vector<int64_t>& assignment,
                             std::vector<double>& sq_distance, AssignmentStats* stats,
                             std::vector<CauchyModuli>* metric) {
  if (pf_) return assign_parameter_free(eps, sig, hist, assignment, sq_distance, stats, metric);
  if (metric) metric->clear();
  const auto t0 = std::chrono::steady_clock::now();
  const int64_t nq = static_cast<int64_t>(eps.size());
  require(static_cast<int64_t>(assignment.size()) == nq, "internal: assignment array of size ",
          assignment.size(), " for ", nq, " material points");
  std::vector<double> qd;
  const std::vector<float> qf = make_queries(eps, sig, hist, qd);
  AssignmentStats st;
  st.queries = nq;
  const search::KnnResult r = restricted() ? search_.nearest_admissible(qf.data(), nq, 1, admissible_fn(hist),
                                                                        assignment.data(), &st.restricted)
                                           : search_.nearest(qf.data(), nq, assignment.data());
  sq_distance.resize(static_cast<size_t>(nq));
  const int d = space_.dims();
  int64_t changed = 0;
  auto admissible = restricted() ? admissible_fn(hist) : search::AdmissibleFn();
#pragma omp parallel for schedule(static) reduction(+ : changed) if (nq > 512)
  for (int64_t e = 0; e < nq; ++e) {
    const double* q = &qd[static_cast<size_t>(e * d)];
    const int64_t cand = r.id(e);
    const int64_t cur = assignment[static_cast<size_t>(e)];
    const double dc = cand >= 0 ? space_.squared_distance(q, data_, cand) : INFINITY;
    double dcur = INFINITY;
    if (cur >= 0 && (!admissible || admissible(e, cur))) dcur = space_.squared_distance(q, data_, cur);
    if (replaces_assignment(cand, dc, cur, dcur)) {
      assignment[static_cast<size_t>(e)] = cand;
      sq_distance[static_cast<size_t>(e)] = dc;
      ++changed;
    } else {
      sq_distance[static_cast<size_t>(e)] = std::min(dc, dcur);
      if (cur < 0 && cand >= 0) {
        assignment[static_cast<size_t>(e)] = cand;
        ++changed;
      }
    }
  }
  for (int64_t e = 0; e < nq; ++e)
    require(assignment[static_cast<size_t>(e)] >= 0,
            "data-driven solver: no admissible data point for material point ", e,
            " (empty or fully inadmissible data set)");
  st.changed = changed;
  st.search_ms = ms_since(t0);
  if (stats) *stats = st;
  return changed;
}

int64_t DataAssigner::assign_parameter_free(const std::vector<Vec6>& eps, const std::vector<Vec6>& sig,
                                            const std::vector<HistoryState>& hist,
                                            std::vector<int64_t>& assignment,
                                            std::vector<double>& sq_distance, AssignmentStats* stats,
                                            std::vector<CauchyModuli>* metric) {
  const auto t0 = std::chrono::steady_clock::now();
  const int64_t nq = static_cast<int64_t>(eps.size());
  require(static_cast<int64_t>(assignment.size()) == nq, "internal: assignment array of size ",
          assignment.size(), " for ", nq, " material points");
  for (int64_t e = 0; e < nq; ++e)
    require(assignment[static_cast<size_t>(e)] >= -1 && assignment[static_cast<size_t>(e)] < data_.n,
            "closest-point search: current assignment ", assignment[static_cast<size_t>(e)],
            " of material point ", e, " outside [-1, ", data_.n, ")");
  std::vector<double> qd;
  const std::vector<float> qf = make_queries(eps, sig, hist, qd);
  const int d = space_.dims();
  constexpr int W = 2 * CauchyBlockBasis::kHalf;
  constexpr size_t B = kMaxMetricBlocks;
  std::vector<double> qb(static_cast<size_t>(nq * W));
  for (int64_t e = 0; e < nq; ++e)
    CauchyBlockBasis::coordinates(eps[static_cast<size_t>(e)], sig[static_cast<size_t>(e)],
                                  &qb[static_cast<size_t>(e * W)]);
  const double r = pf_->options().bound_ratio;
  const int nb = CauchyBlockBasis::kBlocks;
  // Eq. 6.9 for the local continuum: the metric distance minimised over K, G (and the
  // reference distance of the same pair).
  auto mechanical = [&](int64_t e, int64_t id, double* a, double* dref) {
    double pb[W];
    CauchyBlockBasis::coordinates(data_.strain(id), data_.stress(id), pb);
    return pf_->optimal_from_blocks(&qb[static_cast<size_t>(e * W)], pb, a, dref);
  };
  pf_stats_ = CertifiedAssignStats();
  pf_stats_.queries = nq;
  pf_stats_.certified = search_.index().is_exact();
  // Best candidate (ties: lower id) and the current assignment, with their block moduli.
  std::vector<int64_t> best(static_cast<size_t>(nq), -1);
  std::vector<double> best_d(static_cast<size_t>(nq), INFINITY), prev_d(static_cast<size_t>(nq), INFINITY);
  std::vector<double> best_a(static_cast<size_t>(nq) * B), prev_a(static_cast<size_t>(nq) * B);
  if (history_.mode == HistoryMode::None) {
    for (int64_t e = 0; e < nq; ++e) {
      const int64_t cur = assignment[static_cast<size_t>(e)];
      if (cur >= 0)
        prev_d[static_cast<size_t>(e)] = mechanical(e, cur, &prev_a[static_cast<size_t>(e) * B], nullptr);
    }
    pf_search_->run(search_.index(), qf, d, r, data_sq_radius_, nb, mechanical, prev_d, best, best_d, best_a,
                    pf_stats_);
  } else {
    // Energy mode admits by Eq. 4.15; internal variables admit every data point. The
    // history coordinates add their squared distance (independent of the metric).
    const search::AdmissibleFn admissible =
        restricted() ? admissible_fn(hist) : search::AdmissibleFn([](int64_t, int64_t) { return true; });
    auto offer = [&](int64_t e, int64_t id, AdmissibleCandidate& b) {
      double a[B];
      const double m = mechanical(e, id, a, nullptr);
      b.offer(id, m + space_.history_squared_distance(&qd[static_cast<size_t>(e * d)], data_, id), m, a, nb);
    };
    std::vector<AdmissibleCandidate> cand(static_cast<size_t>(nq)), prev(static_cast<size_t>(nq));
    for (int64_t e = 0; e < nq; ++e) {
      const int64_t cur = assignment[static_cast<size_t>(e)];
      if (cur >= 0 && admissible(e, cur)) offer(e, cur, prev[static_cast<size_t>(e)]);
    }
    certified_admissible_search(search_.index(), qf, d, data_.n, r, data_sq_radius_,
                                pf_search_->initial_candidates(), admissible, offer, prev, cand, pf_stats_,
                                "closest-point search");
    for (size_t e = 0; e < static_cast<size_t>(nq); ++e) {
      best[e] = cand[e].id;
      best_d[e] = cand[e].total;
      std::copy_n(cand[e].a, nb, &best_a[e * B]);
      prev_d[e] = prev[e].total;
      std::copy_n(prev[e].a, nb, &prev_a[e * B]);
    }
  }
  sq_distance.resize(static_cast<size_t>(nq));
  if (metric) metric->resize(static_cast<size_t>(nq));
  int64_t changed = 0;
  for (int64_t e = 0; e < nq; ++e) {
    const size_t se = static_cast<size_t>(e);
    const int64_t cur = assignment[se];
    const double* a = &prev_a[se * B];
    if (replaces_assignment(best[se], best_d[se], cur, prev_d[se])) {
      assignment[se] = best[se];
      sq_distance[se] = best_d[se];
      a = &best_a[se * B];
      ++changed;
    } else {
      sq_distance[se] = prev_d[se];
    }
    require(assignment[se] >= 0 && std::isfinite(sq_distance[se]),
            "data-driven solver: no admissible data point for material point ", e,
            " (empty or fully inadmissible data set)");
    if (metric) (*metric)[se] = CauchyBlockBasis::moduli_from_blocks(a);
  }
  pf_stats_.changed = changed;
  pf_stats_.search_ms = ms_since(t0);
  if (stats) *stats = pf_stats_;
  return changed;
}

std::vector<int64_t> DataAssigner::assign_exact(const std::vector<Vec6>& eps, const std::vector<Vec6>& sig,
                                                const std::vector<HistoryState>& hist,
                                                std::vector<double>& sq_distance) {
  const int64_t nq = static_cast<int64_t>(eps.size());
  std::vector<double> qd;
  const std::vector<float> qf = make_queries(eps, sig, hist, qd);
  if (pf_) {
    // Exhaustive scan of the admissible points (ties: lower id).
    const search::AdmissibleFn admissible = restricted() ? admissible_fn(hist) : search::AdmissibleFn();
    const int d = space_.dims();
    std::vector<int64_t> ids(static_cast<size_t>(nq), -1);
    sq_distance.assign(static_cast<size_t>(nq), INFINITY);
#pragma omp parallel for schedule(dynamic, 1) if (nq > 1)
    for (int64_t e = 0; e < nq; ++e) {
      const size_t se = static_cast<size_t>(e);
      for (int64_t id = 0; id < data_.n; ++id) {
        if (admissible && !admissible(e, id)) continue;
        const double t = pf_->optimal_distance(eps[se], sig[se], data_.strain(id), data_.stress(id)) +
                         space_.history_squared_distance(&qd[se * static_cast<size_t>(d)], data_, id);
        if (t < sq_distance[se]) sq_distance[se] = t, ids[se] = id;
      }
    }
    return ids;
  }
  // query_admissible is exact on exact indices; on approximate ones only the fallback
  // (queries whose candidates are all inadmissible) is exact.
  const search::KnnResult r =
      restricted() ? search_.nearest_admissible(qf.data(), nq, 1, admissible_fn(hist), nullptr, nullptr)
                   : search_.nearest_exact(qf.data(), nq, 1);
  std::vector<int64_t> ids(static_cast<size_t>(nq));
  sq_distance.resize(static_cast<size_t>(nq));
  const int d = space_.dims();
  for (int64_t e = 0; e < nq; ++e) {
    ids[static_cast<size_t>(e)] = r.id(e);
    sq_distance[static_cast<size_t>(e)] =
        r.id(e) >= 0 ? space_.squared_distance(&qd[static_cast<size_t>(e * d)], data_, r.id(e)) : INFINITY;
  }
  return ids;
}

}  // namespace dd
}  // namespace grainlab
