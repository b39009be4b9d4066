#include "ddsolver/micropolar/MicropolarAssigners.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

#include "ddsolver/cauchy/DataAssigner.hpp"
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

bool replaces(int64_t cand, double d_cand, int64_t cur, double d_cur) {
  return replaces_assignment(cand, d_cand, cur, d_cur);
}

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
      search_pf_("micropolar closest-point search", initial_candidates) {
  require(initial_candidates >= 1, "parameter-free assigner: initial candidate count must be >= 1, got ",
          initial_candidates);
}

void ParameterFreeAssigner::assign(const std::vector<double>& states, std::vector<int64_t>& ids,
                                   std::vector<MicropolarModuli>& metric, std::vector<double>& distance) {
  if (history_ || internal_)
    return assign_admissible(states, ids, metric, distance, search_pf_.initial_candidates());
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<double> qb;
  const std::vector<float> qf = make_queries(states, qb);
  const int w = layout().state();
  const int nb = metric_.basis().blocks();
  const int64_t nq = static_cast<int64_t>(qf.size()) / w;
  prepare_outputs(nq, ids, metric, distance);
  stats_ = MicropolarAssignStats();
  stats_.queries = nq;
  stats_.certified = index().is_exact();

  // Best candidate (ties: lower id) and the previous assignment, with their block moduli.
  constexpr size_t B = kMaxMetricBlocks;
  std::vector<int64_t> best(static_cast<size_t>(nq), -1);
  std::vector<double> best_d(static_cast<size_t>(nq), INFINITY), prev_d(static_cast<size_t>(nq), INFINITY);
  std::vector<double> best_a(static_cast<size_t>(nq) * B), prev_a(static_cast<size_t>(nq) * B);
  // Eq. 6.9 minimised over the metric (and the reference distance of the same pair).
  auto optimal = [&](int64_t e, int64_t id, double* a, double* dref) {
    double pb[36], bx[6], by[6];
    data_blocks(id, pb);
    metric_.basis().block_norms(&qb[static_cast<size_t>(e * w)], pb, bx, by);
    if (dref) *dref = metric_.fixed_from_norms(bx, by);
    return metric_.optimal_from_norms(bx, by, a);
  };
  for (int64_t e = 0; e < nq; ++e) {
    const int64_t cur = ids[static_cast<size_t>(e)];
    if (warm_ && cur >= 0)
      prev_d[static_cast<size_t>(e)] = optimal(e, cur, &prev_a[static_cast<size_t>(e) * B], nullptr);
  }
  search_pf_.run(index(), qf, w, metric_.options().bound_ratio, data_sq_radius_, nb, optimal, prev_d, best,
                 best_d, best_a, stats_);
  int64_t changed = 0;
  for (int64_t e = 0; e < nq; ++e) {
    const int64_t cur = ids[static_cast<size_t>(e)];
    const size_t se = static_cast<size_t>(e);
    const double dcur = cur >= 0 && warm_ ? prev_d[se] : INFINITY;
    const double* a = &prev_a[se * B];
    if (replaces(best[se], best_d[se], warm_ ? cur : -1, dcur)) {
      changed += best[se] != cur;
      ids[se] = best[se];
      distance[se] = best_d[se];
      a = &best_a[se * B];
    } else {
      distance[se] = dcur;
    }
    metric[se] = metric_.basis().moduli_from_blocks(a, metric_.options().reference);
  }
  stats_.changed = changed;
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
