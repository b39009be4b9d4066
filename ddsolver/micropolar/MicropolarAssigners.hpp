/// \file MicropolarAssigners.hpp
/// \brief Closest-point projections P_D of the micropolar solver (Algorithm 5, step iv):
///        FixedMetricAssigner (one isotropic metric for all points, plain Euclidean search
///        in the coordinates x' = M^{1/2} x, y' = M^{-1/2} y) and ParameterFreeAssigner
///        (the exact closest point under the parameter-free metric of Eq. 6.9, certified
///        by the bound d_opt >= d_ref / r on candidates of the reference metric; the
///        search of core/CertifiedSearch.hpp, shared with the Cauchy DataAssigner).
///        Both search any search::ClosestPointIndex built by spec string. With an energy
///        history (thesis section 6.4) both return the closest ADMISSIBLE data point
///        (Eq. 6.31 with the Cauchy admissibility rule), found by the restricted search of
///        search/ (ClosestPointIndex::query_admissible) and certified the same way.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ddsolver/core/CertifiedSearch.hpp"
#include "ddsolver/micropolar/MicropolarData.hpp"
#include "ddsolver/micropolar/MicropolarHistory.hpp"
#include "ddsolver/micropolar/MicropolarMetric.hpp"
#include "ddsolver/micropolar/MicropolarState.hpp"
#include "search/ClosestPointIndex.hpp"

namespace grainlab {
namespace dd {

/// \brief Counters and timing of the last assign() call (core/CertifiedSearch.hpp).
using MicropolarAssignStats = CertifiedAssignStats;

/// \brief Shared part of the two assigners: the data, the metric and an index over the
///        data in reference-metric coordinates (float32).
class MicropolarIndexedAssigner : public MicropolarAssigner {
 public:
  MicropolarLayout layout() const override { return metric_.basis().layout(); }
  int64_t size() const override { return data_.n; }
  std::vector<double> data_point(int64_t id) const override;
  const MicropolarMetric& metric() const { return metric_; }
  const search::ClosestPointIndex& index() const { return search_.index(); }
  /// \brief Whether the energy history restricts the candidates.
  bool restricted() const override { return history_ != nullptr; }
  /// \brief The certified tracker answers the unrestricted assignments of the fixed
  ///        metric (FixedMetricAssigner); see IndexSearch::set_tracker.
  void set_tracker(bool enabled, const search::TrackerOptions& options = {}) override {
    search_.set_tracker(enabled, options);
  }
  const search::TrackerStats& last_tracker_stats() const override { return search_.last_tracker_stats(); }
  /// \brief Counters of the last assign().
  const MicropolarAssignStats& last_stats() const { return stats_; }
  /// \brief Wall time of the index build [ms].
  double build_ms() const { return build_ms_; }

 protected:
  /// \brief Validates the data (width, finite values, naming the row) and the metric
  ///        (its 2D family must be the solver's: plane-strain form of Eq. 6.10), builds
  ///        the index of kind `index_spec`. `data` must outlive the assigner. With
  ///        `history` (same data points, must outlive the assigner) every assignment is
  ///        restricted to the points it admits, and with history->spec().energy_weight > 0
  ///        the index holds the dissipation coordinate w D / sqrt(c) after the state
  ///        (c = MicropolarMetric::strain_scale(), as the Cauchy PhaseSpace). With
  ///        `internal` (same data points, must outlive the assigner; not with `history`)
  ///        the index holds the weighted internal variables w_c q_c after the state
  ///        (weight <= 0: sqrt(c), as the Cauchy PhaseSpace) and every assignment is the
  ///        one of the energy history with every data point admissible.
  ///        `parameter_free`: distances of Eq. 6.9 minimised over the metric (else fixed).
  MicropolarIndexedAssigner(const MicropolarDataPoints& data, const MicropolarMetricOptions& metric,
                            const std::string& index_spec, bool warm_start,
                            const MicropolarEnergyHistory* history, bool parameter_free,
                            const MicropolarInternalVariables* internal = nullptr);
  /// \brief Queries in index coordinates (float, index().dims() per state: with a history,
  ///        its coordinates of the point's converged state) and
  ///        block coordinates (double, for the exact distances); refuses a wrong size or a
  ///        non-finite state naming the point.
  std::vector<float> make_queries(const std::vector<double>& states, std::vector<double>& blocks) const;
  /// \brief The assignment with a history (energy or internal variables; both metrics): for every
  ///        material point the closest admissible data point, exact on exact index kinds.
  ///        Candidates are the k nearest ADMISSIBLE points under the reference metric
  ///        (query_admissible, exact on exact kinds), re-ranked by the exact distance
  ///        (reference or parameter-free, plus the history term); a query is certified
  ///        once its k-th candidate's reference distance (minus the float32 margin) over r
  ///        (r = 1 for the fixed metric) exceeds the best, or when fewer than k admissible
  ///        points exist; else k doubles. Lists beyond 1/32 of the data become an exact
  ///        scan over the admissible points. The previous point is kept while admissible
  ///        unless a new one is closer by kAssignmentTieMargin. Throws grainlab::Error
  ///        naming the material point when no data point is admissible from its state.
  void assign_admissible(const std::vector<double>& states, std::vector<int64_t>& ids,
                         std::vector<MicropolarModuli>& metric, std::vector<double>& distance,
                         int64_t initial_k);
  /// \brief Squared distance of data point id from material point e's converged state in
  ///        the history coordinates (dissipation coordinate, internal variables; 0 without)
  ///        [Pa].
  double history_term(int64_t e, int64_t id) const;
  /// \brief Number of history coordinates after the state in the index.
  int history_dims() const;
  /// \brief The history coordinates of material point e's converged state (e >= 0) or of
  ///        data point id (e < 0) into out[0 .. history_dims()).
  void history_coordinates(int64_t e, int64_t id, double* out) const;
  /// \brief "" or "; energy history (...)" / "; internal-variable history (...)" for description().
  std::string history_description() const;
  /// \brief Block coordinates of data point id.
  void data_blocks(int64_t id, double* out) const { metric_.basis().coordinates(data_.point(id), out); }
  /// \brief Resize and check the output arrays of assign() for nq states.
  void prepare_outputs(int64_t nq, std::vector<int64_t>& ids, std::vector<MicropolarModuli>& metric,
                       std::vector<double>& distance) const;

  const MicropolarDataPoints& data_;
  MicropolarMetric metric_;
  IndexSearch search_{"micropolar closest-point search"};
  bool warm_;
  double build_ms_ = 0;
  MicropolarAssignStats stats_;
  const MicropolarEnergyHistory* history_;
  const MicropolarInternalVariables* internal_;
  std::vector<double> internal_weight_;  ///< effective weight of each internal variable [sqrt(Pa)]
  bool parameter_free_;
  double energy_scale_ = 0;    ///< w / sqrt(c) of the dissipation coordinate (0: none)
  double data_sq_radius_ = 0;  ///< largest squared norm of a data point in index coordinates
};

/// \brief Closest point under the fixed (reference) metric; metric output = the reference
///        moduli for every point. Warm start from the previous ids, or the certified
///        tracker (set_tracker), as the Cauchy DataAssigner does; the previous point is kept
///        unless the new one is closer by a relative 1e-9 (equidistant grid points never
///        flip).
class FixedMetricAssigner final : public MicropolarIndexedAssigner {
 public:
  /// \brief `metric.bound_ratio` is ignored. `history`, `internal`: see MicropolarIndexedAssigner.
  FixedMetricAssigner(const MicropolarDataPoints& data, const MicropolarMetricOptions& metric,
                      const std::string& index_spec = "flat", bool warm_start = true,
                      const MicropolarEnergyHistory* history = nullptr,
                      const MicropolarInternalVariables* internal = nullptr);
  void assign(const std::vector<double>& states, std::vector<int64_t>& ids,
              std::vector<MicropolarModuli>& metric, std::vector<double>& distance) override;
  std::string description() const override;
};

/// \brief Exact closest point under the parameter-free metric (Eq. 6.9 minimised over
///        the isotropic coefficients within [a_ref / r, a_ref r]). Since
///        d_ref / r <= d_opt <= d_ref, the k nearest points under the reference metric are
///        re-ranked by d_opt, and a query is certified once its k-th reference distance
///        over r exceeds the best d_opt found (with a float32 round-off margin); otherwise
///        k doubles (up to all points). Each material point starts at the length that
///        certified it in the previous call (or the shortest halving of it that would have). A query
///        whose list would exceed 1/32 of the data is answered by an exact scan of d_opt over
///        all points instead (exact indices). Exact whenever
///        the index kind is exact (flat, kdtree, bruteforce, ivf with nprobe >= nlist); with approximate
///        kinds the candidate lists are trusted and last_stats().certified is false. Ties go to the lower id;
///        the previous point is kept unless the new one is closer by a relative 1e-9.
class ParameterFreeAssigner final : public MicropolarIndexedAssigner {
 public:
  /// \brief `history`, `internal`: see MicropolarIndexedAssigner.
  ParameterFreeAssigner(const MicropolarDataPoints& data, const MicropolarMetricOptions& metric,
                        const std::string& index_spec = "flat", bool warm_start = true,
                        int64_t initial_candidates = 16, const MicropolarEnergyHistory* history = nullptr,
                        const MicropolarInternalVariables* internal = nullptr);
  void assign(const std::vector<double>& states, std::vector<int64_t>& ids,
              std::vector<MicropolarModuli>& metric, std::vector<double>& distance) override;
  std::string description() const override;
  /// \brief Refuses to enable the tracker: the parameter-free search certifies its own
  ///        candidate lists (the tracker keeps nearest points of the reference metric only).
  void set_tracker(bool enabled, const search::TrackerOptions& options = {}) override;

 private:
  ParameterFreeSearch search_pf_;  ///< the certified search and its list lengths per material point
};

}  // namespace dd
}  // namespace grainlab
