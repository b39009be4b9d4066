/// \file DataAssigner.hpp
/// \brief Closest-point assignment of Cauchy local states to data points (the projection
///        P_D of Algorithm 1, step iv) for all material points in one batched query, with
///        the history restriction of the chosen parametrization, under the fixed metric
///        (Eq. 4.5) or the parameter-free isotropic metric (Eq. 6.9 for the local
///        continuum, cauchy/IsotropicMetric.hpp) searched by the certified search of
///        core/CertifiedSearch.hpp that the micropolar assigners use.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "ddsolver/cauchy/IsotropicMetric.hpp"
#include "ddsolver/cauchy/PhaseSpace.hpp"
#include "ddsolver/core/Assigner.hpp"
#include "ddsolver/core/CertifiedSearch.hpp"
#include "ddsolver/core/DataPoints.hpp"
#include "search/ClosestPointIndex.hpp"
#include "search/ClosestPointTracker.hpp"

namespace grainlab {
namespace dd {

/// \brief The parameter-free metric of a Cauchy assigner.
struct ParameterFreeOptions {
  /// \brief r >= 1: 3K and 2G within a factor r of the reference metric's (r = 1: the
  ///        fixed metric, searched the certified way).
  double bound_ratio = 2.0;
  int64_t initial_candidates = 16;  ///< first candidate-list length of every material point
};

/// \brief Owns the index over the data coordinates of one phase space.
class DataAssigner final : public Assigner {
 public:
  /// \brief Build an index of kind `index_spec` (search::make_index) over the data.
  DataAssigner(const DataPoints& data, const Metric& metric, const HistorySpec& history,
               StateCoordinates state, const std::string& index_spec, bool warm_start = true);
  /// \brief Use an index loaded from a file; throws if its size or dimension does not
  ///        match the data and phase space.
  DataAssigner(const DataPoints& data, const Metric& metric, const HistorySpec& history,
               StateCoordinates state, std::unique_ptr<search::ClosestPointIndex> index,
               bool warm_start = true);

  /// \brief Assign to each material point e the data point closest to the query
  ///        (eps[e], sig[e]) with history state hist[e]; in energy mode only data points
  ///        admissible from hist[e] (Eq. 4.15) are considered. assignment[e] holds the
  ///        current id (-1: none) and is kept when the new candidate is not strictly
  ///        closer (ties never flip). sq_distance[e] receives the squared search distance
  ///        (double) to the assigned point. Returns the number of changed assignments.
  ///        Parameter-free metric (set_parameter_free): the closest data point under the
  ///        distance minimised over K, G (plus the history terms), certified exact on exact
  ///        index kinds; sq_distance is that distance, and `metric` (when given) receives
  ///        each point's minimising (K, G). With the fixed metric `metric` is cleared.
  int64_t assign(const std::vector<Vec6>& eps, const std::vector<Vec6>& sig,
                 const std::vector<HistoryState>& hist, std::vector<int64_t>& assignment,
                 std::vector<double>& sq_distance, AssignmentStats* stats = nullptr,
                 std::vector<CauchyModuli>* metric = nullptr);

  /// \brief Exact nearest data point of the same queries (query_exact), for measuring
  ///        the agreement of approximate indices. In energy mode the restricted query is
  ///        used, which is exact only on exact indices. Parameter-free metric: an exhaustive
  ///        scan of the admissible data points under that metric (plus the history terms).
  std::vector<int64_t> assign_exact(const std::vector<Vec6>& eps, const std::vector<Vec6>& sig,
                                    const std::vector<HistoryState>& hist, std::vector<double>& sq_distance);

  /// \brief Answer unrestricted assignments through a search::ClosestPointTracker
  ///        (certified warm start across iterations) with these options, or return to
  ///        plain (warm) index queries when `enabled` is false. Each call starts with empty
  ///        lists. Energy mode (restricted) always uses the index directly. Refused with the
  ///        parameter-free metric (its search certifies its own candidate lists).
  void set_tracker(bool enabled, const search::TrackerOptions& options = {}) override;

  /// \brief Search under the parameter-free isotropic metric from now on: the metric of the
  ///        phase space is the reference (it must be isotropic, C = 3K P_vol + 2G P_dev) and
  ///        the index over its coordinates gives the candidate lists. Needs the full state
  ///        (StateCoordinates::StrainStress) and no tracker; throws otherwise or for r < 1.
  void set_parameter_free(const ParameterFreeOptions& options);
  /// \brief Whether the parameter-free metric is used.
  bool parameter_free() const { return pf_ != nullptr; }
  /// \brief The parameter-free metric (parameter_free() must hold).
  const CauchyIsotropicMetric& parameter_free_metric() const;
  /// \brief Candidate counters of the last parameter-free assign() (zero otherwise).
  const CertifiedAssignStats& last_stats() const { return pf_stats_; }
  /// \brief Counters of the last tracked assignment (zero when the tracker is off).
  const search::TrackerStats& last_tracker_stats() const override { return search_.last_tracker_stats(); }

  /// \brief The search coordinates.
  const PhaseSpace& phase_space() const { return space_; }
  /// \brief The index over the data coordinates.
  const search::ClosestPointIndex& index() const { return search_.index(); }
  /// \brief The data points (outlive the assigner).
  const DataPoints& data() const { return data_; }
  /// \brief Number of data points.
  int64_t size() const override { return data_.n; }
  /// \brief The phase space's coordinates and the index.
  std::string description() const override;
  /// \brief Wall time of the index build [ms] (0 when loaded).
  double build_ms() const { return build_ms_; }
  /// \brief Whether history restricts the data (energy mode).
  bool restricted() const override { return history_.mode == HistoryMode::Energy; }

 private:
  std::vector<float> make_queries(const std::vector<Vec6>& eps, const std::vector<Vec6>& sig,
                                  const std::vector<HistoryState>& hist, std::vector<double>& qd) const;
  search::AdmissibleFn admissible_fn(const std::vector<HistoryState>& hist) const;
  int64_t assign_parameter_free(const std::vector<Vec6>& eps, const std::vector<Vec6>& sig,
                                const std::vector<HistoryState>& hist, std::vector<int64_t>& assignment,
                                std::vector<double>& sq_distance, AssignmentStats* stats,
                                std::vector<CauchyModuli>* metric);
  const DataPoints& data_;
  HistorySpec history_;
  PhaseSpace space_;
  IndexSearch search_{"closest-point search"};
  double build_ms_ = 0;
  bool tracker_ = false;
  std::unique_ptr<CauchyIsotropicMetric> pf_;       ///< parameter-free metric (null: fixed)
  std::unique_ptr<ParameterFreeSearch> pf_search_;  ///< its certified search
  double data_sq_radius_ = 0;  ///< largest squared norm of a data point in index coordinates
  CertifiedAssignStats pf_stats_;
};

}  // namespace dd
}  // namespace grainlab
