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
  return cat("Cauchy phase space (", space_.describe(), "), index ", search_.index().name());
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
                             std::vector<double>& sq_distance, AssignmentStats* stats) {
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

std::vector<int64_t> DataAssigner::assign_exact(const std::vector<Vec6>& eps, const std::vector<Vec6>& sig,
                                                const std::vector<HistoryState>& hist,
                                                std::vector<double>& sq_distance) {
  const int64_t nq = static_cast<int64_t>(eps.size());
  std::vector<double> qd;
  const std::vector<float> qf = make_queries(eps, sig, hist, qd);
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
