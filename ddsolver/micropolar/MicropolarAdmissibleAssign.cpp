/// \file MicropolarAdmissibleAssign.cpp
/// \brief MicropolarIndexedAssigner::assign_admissible: the micropolar closest-point
///        projection with a history (the energy history of thesis section 6.4, restricting
///        the candidates, or the internal variables), both metrics.
#include <algorithm>
#include <chrono>
#include <cmath>

#include "ddsolver/core/CertifiedSearch.hpp"
#include "ddsolver/micropolar/MicropolarAssigners.hpp"
#include "host/common/Error.hpp"
#include "host/common/Timing.hpp"

namespace grainlab {
namespace dd {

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
  auto offer = [&](int64_t e, int64_t id, AdmissibleCandidate& b) {
    double pb[36], bx[6], by[6], a[6];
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
  std::vector<AdmissibleCandidate> best(static_cast<size_t>(nq)), prev(static_cast<size_t>(nq));
  for (int64_t e = 0; e < nq; ++e) {
    const int64_t cur = ids[static_cast<size_t>(e)];
    if (warm_ && cur >= 0 && admissible(e, cur)) offer(e, cur, prev[static_cast<size_t>(e)]);
  }
  certified_admissible_search(index(), qf, di, n, r, data_sq_radius_, initial_k, admissible, offer, prev,
                              best, stats_, "micropolar closest-point search");

  int64_t changed = 0;
  for (int64_t e = 0; e < nq; ++e) {
    const size_t se = static_cast<size_t>(e);
    const AdmissibleCandidate& b = best[se];
    const AdmissibleCandidate& pv = prev[se];
    require(
        b.id >= 0 || pv.id >= 0,
        "micropolar data-driven solver: no admissible data point for material point ", e,
        " (every data point violates the dissipation inequality, thesis Eq. 6.31, from its converged state)");
    const AdmissibleCandidate& chosen = replaces_assignment(b.id, b.total, pv.id, pv.total) ? b : pv;
    changed += chosen.id != ids[se];
    ids[se] = chosen.id;
    distance[se] = chosen.mechanical;
    metric[se] = parameter_free_ ? metric_.basis().moduli_from_blocks(chosen.a, metric_.options().reference)
                                 : metric_.options().reference;
  }
  stats_.changed = changed;
  stats_.search_ms = ms_since(t0);
}

}  // namespace dd
}  // namespace grainlab
