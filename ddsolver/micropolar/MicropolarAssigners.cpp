#include "ddsolver/micropolar/MicropolarAssigners.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

#include "ddsolver/cauchy/DataAssigner.hpp"
#include "ddsolver/micropolar/MicropolarAssignDetail.hpp"
#include "host/common/Error.hpp"
#include "host/common/Timing.hpp"
#include "search/SearchError.hpp"

namespace grainlab {
namespace dd {
namespace {

std::string moduli_string(const MicropolarModuli& m) {
  return cat("lambda=", m.lambda, " mu=", m.mu, " kappa=", m.kappa, " alpha=", m.alpha, " beta=", m.beta,
             " gamma=", m.gamma);
}

using micropolar_detail::kFloatDistanceMargin;
using micropolar_detail::kMaxBatchPairs;
using micropolar_detail::kScanFraction;
using micropolar_detail::replaces;

}  // namespace

MicropolarIndexedAssigner::MicropolarIndexedAssigner(const MicropolarDataPoints& data,
                                                     const MicropolarMetricOptions& metric,
                                                     const std::string& index_spec, bool warm_start,
                                                     const MicropolarEnergyHistory* history,
                                                     bool parameter_free,
                                                     const MicropolarInternalVariables* internal)
    : data_(data),
      metric_(metric),
      warm_(warm_start),
      history_(history),
      internal_(internal),
      parameter_free_(parameter_free) {
  require(data.dimension == metric.dimension, "micropolar assigner: the data are ",
          data.dimension == MicropolarDimension::Plane ? "2D" : "3D", " states, the metric is ",
          metric.dimension == MicropolarDimension::Plane ? "2D" : "3D");
  require(metric.dimension == MicropolarDimension::Spatial || metric.plane == PlaneCondition::Strain,
          "micropolar assigner: the solver's metric family in 2D is Eq. 6.10 restricted to the plane ",
          "(plane-strain form, micropolar_block); a plane-stress metric would measure other distances");
  data.validate("micropolar assigner");
  const int w = layout().state();
  if (history) {
    require(history->data_points() == data.n, "micropolar assigner: the energy history holds ",
            history->data_points(), " free energies / dissipations, the data set ", data.n, " points");
    require(history->layout().state() == w, "micropolar assigner: the energy history's states have ",
            history->layout().state(), " values, the data's ", w);
    const double wgt = history->spec().energy_weight;
    require(std::isfinite(wgt) && wgt >= 0, "energy-based history: energy_weight must be >= 0, got ", wgt);
    energy_scale_ = wgt / std::sqrt(metric_.strain_scale());
  }
  if (internal) {
    require(!history,
            "micropolar assigner: one history parametrization at a time (energy or internal variables)");
    require(internal->data_points() == data.n, "micropolar assigner: the internal variables hold ",
            internal->data_points(), " data points, the data set ", data.n);
    // As the Cauchy PhaseSpace: weight <= 0 prices a unit change of q like a unit strain.
    for (int c = 0; c < internal->components(); ++c)
      internal_weight_.push_back(internal->weight(c) > 0 ? internal->weight(c)
                                                         : std::sqrt(metric_.strain_scale()));
  }
  const int di = w + history_dims();
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<float> x(static_cast<size_t>(data.n * di));
  double radius = 0;
#pragma omp parallel if (data.n > 4096) reduction(max : radius)
  {
    std::vector<double> c(static_cast<size_t>(di));
#pragma omp for schedule(static)
    for (int64_t i = 0; i < data.n; ++i) {
      metric_.reference_coordinates(data.point(i), c.data());
      history_coordinates(-1, i, c.data() + w);
      double r2 = 0;
      for (int j = 0; j < di; ++j) {
        x[static_cast<size_t>(i * di + j)] = static_cast<float>(c[static_cast<size_t>(j)]);
        r2 += c[static_cast<size_t>(j)] * c[static_cast<size_t>(j)];
      }
      radius = std::max(radius, r2);
    }
  }
  data_sq_radius_ = radius;
  try {
    search_.reset(search::build_index(index_spec, di, std::move(x)), warm_start);
  } catch (const search::SearchError& e) {
    throw Error(cat("micropolar closest-point index '", index_spec, "': ", e.what()));
  }
  build_ms_ = ms_since(t0);
}

int MicropolarIndexedAssigner::history_dims() const {
  return (energy_scale_ > 0 ? 1 : 0) + static_cast<int>(internal_weight_.size());
}

void MicropolarIndexedAssigner::history_coordinates(int64_t e, int64_t id, double* out) const {
  if (energy_scale_ > 0)
    *out++ = energy_scale_ * (e >= 0 ? history_->state(e).D : history_->data_dissipation(id));
  for (size_t c = 0; c < internal_weight_.size(); ++c)
    out[c] = internal_weight_[c] * (e >= 0 ? internal_->state(e)[c] : internal_->data(id)[c]);
}

std::string MicropolarIndexedAssigner::history_description() const {
  if (internal_)
    return cat("; internal-variable history (", internal_weight_.size(),
               " components appended to the search)");
  if (!history_) return "";
  return cat("; energy history (admissible data points only, Eq. 6.31",
             energy_scale_ > 0 ? cat(", dissipation coordinate weight ", history_->spec().energy_weight) : "",
             ")");
}

std::vector<double> MicropolarIndexedAssigner::data_point(int64_t id) const {
  require(id >= 0 && id < data_.n, "micropolar assigner: data point ", id, " outside [0, ", data_.n, ")");
  const double* p = data_.point(id);
  return std::vector<double>(p, p + layout().state());
}

std::vector<float> MicropolarIndexedAssigner::make_queries(const std::vector<double>& states,
                                                           std::vector<double>& blocks) const {
  const int w = layout().state();
  require(states.size() % static_cast<size_t>(w) == 0, "micropolar assigner: ", states.size(),
          " state values are not whole states of ", w, " components");
  const int64_t nq = static_cast<int64_t>(states.size()) / w;
  for (int64_t i = 0; i < nq * w; ++i)
    require(std::isfinite(states[static_cast<size_t>(i)]),
            "micropolar data-driven solver: local state of material point ", i / w,
            " is not finite (component ", i % w, "; diverged?)");
  if (history_)
    require(nq == history_->points(), "micropolar assigner: ", nq, " local states for an energy history of ",
            history_->points(), " material points");
  if (internal_)
    require(nq == internal_->points(), "micropolar assigner: ", nq,
            " local states for an internal-variable history of ", internal_->points(), " material points");
  const int di = index().dims();
  blocks.resize(states.size());
  std::vector<float> q(static_cast<size_t>(nq * di));
#pragma omp parallel if (nq > 512)
  {
    std::vector<double> c(static_cast<size_t>(di));
#pragma omp for schedule(static)
    for (int64_t e = 0; e < nq; ++e) {
      const double* s = &states[static_cast<size_t>(e * w)];
      metric_.basis().coordinates(s, &blocks[static_cast<size_t>(e * w)]);
      metric_.reference_coordinates(s, c.data());
      history_coordinates(e, -1, c.data() + w);
      for (int j = 0; j < di; ++j)
        q[static_cast<size_t>(e * di + j)] = static_cast<float>(c[static_cast<size_t>(j)]);
    }
  }
  return q;
}

void MicropolarIndexedAssigner::prepare_outputs(int64_t nq, std::vector<int64_t>& ids,
                                                std::vector<MicropolarModuli>& metric,
                                                std::vector<double>& distance) const {
  if (ids.empty()) ids.assign(static_cast<size_t>(nq), -1);
  require(static_cast<int64_t>(ids.size()) == nq, "micropolar assigner: ", ids.size(), " previous ids for ",
          nq, " material points");
  for (int64_t e = 0; e < nq; ++e)
    require(ids[static_cast<size_t>(e)] >= -1 && ids[static_cast<size_t>(e)] < data_.n,
            "micropolar assigner: previous id ", ids[static_cast<size_t>(e)], " of material point ", e,
            " outside [-1, ", data_.n, ")");
  metric.resize(static_cast<size_t>(nq));
  distance.resize(static_cast<size_t>(nq));
}

FixedMetricAssigner::FixedMetricAssigner(const MicropolarDataPoints& data,
                                         const MicropolarMetricOptions& metric, const std::string& index_spec,
                                         bool warm_start, const MicropolarEnergyHistory* history,
                                         const MicropolarInternalVariables* internal)
    : MicropolarIndexedAssigner(data, metric, index_spec, warm_start, history, false, internal) {}

void FixedMetricAssigner::assign(const std::vector<double>& states, std::vector<int64_t>& ids,
                                 std::vector<MicropolarModuli>& metric, std::vector<double>& distance) {
  if (history_ || internal_) return assign_admissible(states, ids, metric, distance, 4);
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<double> qb;
  const std::vector<float> qf = make_queries(states, qb);
  const int w = layout().state();
  const int64_t nq = static_cast<int64_t>(qf.size()) / w;
  prepare_outputs(nq, ids, metric, distance);
  const search::KnnResult r = search_.nearest(qf.data(), nq, ids.data());
  int64_t changed = 0;
#pragma omp parallel if (nq > 512)
  {
    std::vector<double> pb(static_cast<size_t>(w));
    double bx[6], by[6];
#pragma omp for schedule(static) reduction(+ : changed)
    for (int64_t e = 0; e < nq; ++e) {
      auto dist = [&](int64_t id) {
        data_blocks(id, pb.data());
        metric_.basis().block_norms(&qb[static_cast<size_t>(e * w)], pb.data(), bx, by);
        return metric_.fixed_from_norms(bx, by);
      };
      const int64_t cand = r.id(e), cur = ids[static_cast<size_t>(e)];
      const double dc = cand >= 0 ? dist(cand) : INFINITY;
      const double dcur = cur >= 0 ? dist(cur) : INFINITY;
      if (replaces(cand, dc, cur, dcur)) {
        ids[static_cast<size_t>(e)] = cand;
        distance[static_cast<size_t>(e)] = dc;
        ++changed;
      } else {
        distance[static_cast<size_t>(e)] = dcur;
      }
      metric[static_cast<size_t>(e)] = metric_.options().reference;
    }
  }
  stats_ = MicropolarAssignStats();
  stats_.queries = nq;
  stats_.changed = changed;
  stats_.candidates = nq;
  stats_.max_candidates = nq > 0 ? 1 : 0;
  stats_.rounds = 1;
  stats_.certified = index().is_exact();
  stats_.search_ms = ms_since(t0);
}

std::string FixedMetricAssigner::description() const {
  return cat("fixed isotropic micropolar metric (", moduli_string(metric_.options().reference), "), index ",
             index().name(), history_description());
}

ParameterFreeAssigner::ParameterFreeAssigner(const MicropolarDataPoints& data,
                                             const MicropolarMetricOptions& metric,
                                             const std::string& index_spec, bool warm_start,
                                             int64_t initial_candidates,
                                             const MicropolarEnergyHistory* history,
                                             const MicropolarInternalVariables* internal)
    : MicropolarIndexedAssigner(data, metric, index_spec, warm_start, history, true, internal),
      initial_k_(initial_candidates) {
  require(initial_candidates >= 1, "parameter-free assigner: initial candidate count must be >= 1, got ",
          initial_candidates);
}

void ParameterFreeAssigner::assign(const std::vector<double>& states, std::vector<int64_t>& ids,
                                   std::vector<MicropolarModuli>& metric, std::vector<double>& distance) {
  if (history_ || internal_) return assign_admissible(states, ids, metric, distance, initial_k_);
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<double> qb;
  const std::vector<float> qf = make_queries(states, qb);
  const int w = layout().state();
  const int nb = metric_.basis().blocks();
  const int64_t nq = static_cast<int64_t>(qf.size()) / w;
  const double r = metric_.options().bound_ratio;
  prepare_outputs(nq, ids, metric, distance);
  stats_ = MicropolarAssignStats();
  stats_.queries = nq;
  stats_.certified = index().is_exact();

  // Best candidate (ties: lower id) and the previous assignment, with their block moduli.
  std::vector<int64_t> best(static_cast<size_t>(nq), -1);
  std::vector<double> best_d(static_cast<size_t>(nq), INFINITY), prev_d(static_cast<size_t>(nq), INFINITY);
  std::vector<double> best_a(static_cast<size_t>(nq * 6)), prev_a(static_cast<size_t>(nq * 6));
  auto optimal = [&](int64_t e, int64_t id, double* pb, double* a) {
    double bx[6], by[6];
    data_blocks(id, pb);
    metric_.basis().block_norms(&qb[static_cast<size_t>(e * w)], pb, bx, by);
    return metric_.optimal_from_norms(bx, by, a);
  };
  std::vector<int64_t> pending;
  for (int64_t e = 0; e < nq; ++e) {
    pending.push_back(e);
    const int64_t cur = ids[static_cast<size_t>(e)];
    if (warm_ && cur >= 0) {
      std::vector<double> pb(static_cast<size_t>(w));
      prev_d[static_cast<size_t>(e)] = optimal(e, cur, pb.data(), &prev_a[static_cast<size_t>(e * 6)]);
    }
  }
  // Each query starts at the list length that certified it last time (same material
  // point count), halved when half of that list already sufficed; lists double until
  // certified. Queries of equal length share one index call.
  if (static_cast<int64_t>(start_k_.size()) != nq) start_k_.assign(static_cast<size_t>(nq), initial_k_);
  std::vector<int64_t> kq(static_cast<size_t>(nq));
  for (int64_t e = 0; e < nq; ++e)
    kq[static_cast<size_t>(e)] = std::min(start_k_[static_cast<size_t>(e)], data_.n);
  int64_t evaluated = 0, max_k = 0;
  auto bound_at = [&](const search::KnnResult& res, int64_t p, int64_t j, double q2) {
    return (double(res.sq_distance(p, j)) - kFloatDistanceMargin * (q2 + data_sq_radius_)) / r;
  };
  auto run_group = [&](int64_t k, const std::vector<int64_t>& group, std::vector<int64_t>& next) {
    const int64_t chunk = std::max<int64_t>(1, kMaxBatchPairs / k);
    for (size_t c0 = 0; c0 < group.size(); c0 += static_cast<size_t>(chunk)) {
      const int64_t np = std::min<int64_t>(chunk, static_cast<int64_t>(group.size() - c0));
      const std::vector<float> batch = micropolar_detail::gather_rows(qf, group, c0, np, w);
      search::KnnResult res;
      try {
        res = index().query(batch.data(), np, k);
      } catch (const search::SearchError& e) {
        throw Error(cat("micropolar closest-point search (", index().name(), "): ", e.what()));
      }
      std::vector<char> done(static_cast<size_t>(np), 0);
#pragma omp parallel reduction(+ : evaluated)
      {
        std::vector<double> pb(static_cast<size_t>(w));
        double a[6];
#pragma omp for schedule(dynamic, 16)
        for (int64_t p = 0; p < np; ++p) {
          const size_t e = static_cast<size_t>(group[c0 + p]);
          for (int64_t j = 0; j < k; ++j) {
            const int64_t id = res.id(p, j);
            if (id < 0) break;
            ++evaluated;
            const double d = optimal(static_cast<int64_t>(e), id, pb.data(), a);
            if (d < best_d[e] || (d == best_d[e] && id < best[e])) {
              best_d[e] = d;
              best[e] = id;
              std::copy_n(a, nb, &best_a[e * 6]);
            }
          }
          // Certified when every point outside the list has d_opt >= d_ref / r > the best.
          double q2 = 0;
          for (int j = 0; j < w; ++j)
            q2 += double(batch[static_cast<size_t>(p * w + j)]) * batch[static_cast<size_t>(p * w + j)];
          const double found = std::min(best_d[e], prev_d[e]);
          done[static_cast<size_t>(p)] = k >= data_.n || res.id(p, k - 1) < 0 ||
                                         bound_at(res, p, k - 1, q2) > found || !index().is_exact();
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
  const int64_t scan_k = std::max<int64_t>(initial_k_, data_.n / kScanFraction);
  auto scan_group = [&](const std::vector<int64_t>& group) {
#pragma omp parallel reduction(+ : evaluated)
    {
      std::vector<double> pb(static_cast<size_t>(w));
      double a[6], bx[6], by[6];
#pragma omp for schedule(dynamic, 1)
      for (size_t p = 0; p < group.size(); ++p) {
        const size_t e = static_cast<size_t>(group[p]);
        const double* q = &qb[e * static_cast<size_t>(w)];
        std::vector<double> dref(static_cast<size_t>(data_.n));
        for (int64_t id = 0; id < data_.n; ++id) {
          data_blocks(id, pb.data());
          metric_.basis().block_norms(q, pb.data(), bx, by);
          dref[static_cast<size_t>(id)] = metric_.fixed_from_norms(bx, by);
          const double d = metric_.optimal_from_norms(bx, by, a);
          if (d < best_d[e] || (d == best_d[e] && id < best[e])) {
            best_d[e] = d;
            best[e] = id;
            std::copy_n(a, nb, &best_a[e * 6]);
          }
        }
        evaluated += data_.n;
        double q2 = 0;
        for (int j = 0; j < w; ++j)
          q2 += double(qf[e * static_cast<size_t>(w) + j]) * qf[e * static_cast<size_t>(w) + j];
        const double reach =
            r * std::min(best_d[e], prev_d[e]) + kFloatDistanceMargin * (q2 + data_sq_radius_);
        int64_t needed = 1;
        for (double v : dref) needed += v <= reach;
        int64_t kk = initial_k_;
        while (kk < needed && kk < data_.n) kk *= 2;
        start_k_[e] = std::min(kk, data_.n);
      }
    }
    max_k = data_.n;
  };
  while (!pending.empty()) {
    ++stats_.rounds;
    std::map<int64_t, std::vector<int64_t>> groups;
    std::vector<int64_t> scan;
    for (int64_t e : pending) {
      if (kq[static_cast<size_t>(e)] > scan_k && index().is_exact())
        scan.push_back(e);
      else
        groups[kq[static_cast<size_t>(e)]].push_back(e);
    }
    std::vector<int64_t> next;
    if (!scan.empty()) scan_group(scan);
    for (const auto& g : groups) run_group(g.first, g.second, next);
    for (int64_t e : next) kq[static_cast<size_t>(e)] = std::min(2 * kq[static_cast<size_t>(e)], data_.n);
    pending.swap(next);
  }
  int64_t changed = 0;
  for (int64_t e = 0; e < nq; ++e) {
    const int64_t cur = ids[static_cast<size_t>(e)];
    const size_t se = static_cast<size_t>(e);
    const double dcur = cur >= 0 && warm_ ? prev_d[se] : INFINITY;
    const double* a = &prev_a[se * 6];
    if (replaces(best[se], best_d[se], warm_ ? cur : -1, dcur)) {
      changed += best[se] != cur;
      ids[se] = best[se];
      distance[se] = best_d[se];
      a = &best_a[se * 6];
    } else {
      distance[se] = dcur;
    }
    metric[se] = metric_.basis().moduli_from_blocks(a, metric_.options().reference);
  }
  stats_.changed = changed;
  stats_.candidates = evaluated;
  stats_.max_candidates = max_k;
  stats_.search_ms = ms_since(t0);
}

void ParameterFreeAssigner::set_tracker(bool enabled, const search::TrackerOptions& options) {
  require(!enabled,
          "parameter-free micropolar assigner: the certified tracker serves the fixed metric only (the "
          "parameter-free search certifies its own candidate lists); use the fixed metric or no tracker");
  MicropolarIndexedAssigner::set_tracker(false, options);
}

std::string ParameterFreeAssigner::description() const {
  return cat("parameter-free isotropic micropolar metric (Eq. 6.9), block moduli within a factor ",
             metric_.options().bound_ratio, " of the reference (", moduli_string(metric_.options().reference),
             "), candidates of index ", index().name(),
             index().is_exact() ? ", certified exact" : ", not certified", history_description());
}

}  // namespace dd
}  // namespace grainlab
