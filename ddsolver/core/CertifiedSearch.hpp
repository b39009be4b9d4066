/// \file CertifiedSearch.hpp
/// \brief The exact closest-point search under the parameter-free metric (thesis Eq. 6.9),
///        and the closest ADMISSIBLE point under either metric with a history, written once
///        for both continua (cauchy/DataAssigner, micropolar/MicropolarAssigners).
///
/// The index holds the data in the coordinates of the reference metric, where the
/// reference distance d_ref is Euclidean. Every admissible metric has block moduli within
/// a factor r of the reference ones, so d_ref / r <= d_opt <= d_ref: the k nearest points
/// of the index are re-ranked by the exact distance, and a query is certified once its
/// k-th reference distance (minus the float32 margin) over r exceeds the best exact
/// distance found; else k doubles. The continuum supplies the exact distances (its block
/// basis and history terms) through callbacks.
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "ddsolver/core/Assigner.hpp"
#include "ddsolver/core/BlockMetric.hpp"
#include "search/ClosestPointIndex.hpp"

namespace grainlab {
namespace dd {

/// \brief Bound on the float32 error of a squared distance of the index, relative to
///        |q'|^2 + |p'|^2 (coordinate rounding ~6e-8 and the |q|^2 + |p|^2 - 2 q.p expansion
///        of up to 37 float terms stay below 3e-6): candidate lists are certified with it.
inline constexpr double kFloatDistanceMargin = 1e-5;

/// \brief A query whose candidate list would exceed 1/kScanFraction of the data scans all points.
inline constexpr int64_t kScanFraction = 32;

/// \brief Largest number of (query, candidate) pairs of one index call.
inline constexpr int64_t kMaxBatchPairs = int64_t(1) << 24;

/// \brief Counters and timing of the last certified assignment: those of both continua
///        (queries, changed, search_ms = the whole call, restricted = how the restricted
///        index queries of the energy history were completed, summed over rounds) and the
///        candidate lists.
struct CertifiedAssignStats : AssignmentStats {
  int64_t candidates = 0;      ///< exact distances evaluated (summed over the queries)
  int64_t max_candidates = 0;  ///< largest candidate list of one query
  int rounds = 0;              ///< candidate-list doublings + 1 (parameter-free)
  bool certified = true;       ///< every answer certified exact (exact index kinds)
  int64_t scanned = 0;         ///< energy history: queries answered by the exact admissible scan
};

/// \brief Rows rows[c0 .. c0 + np) of the row-major queries `q` (width d) as one batch.
std::vector<float> gather_rows(const std::vector<float>& q, const std::vector<int64_t>& rows, size_t c0,
                               int64_t np, int d);

/// \brief Exact parameter-free distance of query e to data point id [Pa]; the minimising
///        block moduli go to a (kMaxMetricBlocks room); with dref non-null, also the
///        reference-metric distance of the same pair. Called concurrently.
using OptimalDistanceFn = std::function<double(int64_t e, int64_t id, double* a, double* dref)>;

/// \brief The unrestricted certified search of the parameter-free metric, with the list
///        length of every material point kept from one call to the next: each query starts
///        at the length that certified it in the previous call (or the shortest halving of
///        it that would have), lists double until certified, and queries of equal length
///        share one index call. A query whose list would exceed 1/32 of the data is answered
///        by an exact scan of d_opt over all points instead (exact indices). Exact whenever
///        the index kind is exact; with approximate kinds the candidate lists are trusted
///        and stats.certified is false. Ties go to the lower id.
class ParameterFreeSearch {
 public:
  /// \brief `what` prefixes search errors; initial_candidates >= 1 (checked by the caller).
  ParameterFreeSearch(std::string what, int64_t initial_candidates)
      : what_(std::move(what)), initial_k_(initial_candidates) {}
  int64_t initial_candidates() const { return initial_k_; }

  /// \brief For the nq = queries.size() / dims queries of the index (reference
  ///        coordinates, float): best[e], best_d[e] and best_a[e * kMaxMetricBlocks ..] of
  ///        the closest data point under `distance` (best[e] = -1 and best_d[e] = inf on
  ///        entry). previous[e]: the exact distance of the current assignment (inf: none),
  ///        which a query must beat to need more candidates. `blocks`: moduli per answer;
  ///        `data_sq_radius`: largest squared norm of a data point in index coordinates.
  ///        Fills stats' rounds, candidates and max_candidates.
  void run(const search::ClosestPointIndex& index, const std::vector<float>& queries, int dims,
           double bound_ratio, double data_sq_radius, int blocks, const OptimalDistanceFn& distance,
           const std::vector<double>& previous, std::vector<int64_t>& best, std::vector<double>& best_d,
           std::vector<double>& best_a, CertifiedAssignStats& stats);

 private:
  std::string what_;
  int64_t initial_k_;
  std::vector<int64_t> start_k_;  ///< per material point: list length of the next call
};

/// \brief Best admissible candidate of one material point: id (ties: lower id), total
///        distance (state + history term), mechanical part (the metric's distance) and
///        block moduli.
struct AdmissibleCandidate {
  int64_t id = -1;
  double total = INFINITY;
  double mechanical = INFINITY;
  double a[kMaxMetricBlocks] = {0, 0, 0, 0, 0, 0};
  void offer(int64_t i, double t, double m, const double* blocks, int nb);
};

/// \brief Offer data point id to query e's best candidate (exact distance plus history term).
using OfferFn = std::function<void(int64_t e, int64_t id, AdmissibleCandidate& best)>;

/// \brief The assignment with a history (energy or internal variables; both metrics): for
///        every query the closest admissible data point, exact on exact index kinds.
///        Candidates are the k nearest ADMISSIBLE points under the reference metric
///        (query_admissible, exact on exact kinds), re-ranked by `offer`; a query is
///        certified once its k-th candidate's reference distance (minus the float32
///        margin) over r (r = 1 for the fixed metric) exceeds the best total found
///        (including prev[e], the current assignment), or when fewer than k admissible
///        points exist; else k doubles. Lists beyond 1/32 of the data become an exact scan
///        over the admissible points. Fills stats' rounds, candidates, max_candidates,
///        scanned and restricted.
void certified_admissible_search(const search::ClosestPointIndex& index, const std::vector<float>& queries,
                                 int dims, int64_t data_points, double bound_ratio, double data_sq_radius,
                                 int64_t initial_k, const search::AdmissibleFn& admissible,
                                 const OfferFn& offer, const std::vector<AdmissibleCandidate>& prev,
                                 std::vector<AdmissibleCandidate>& best, CertifiedAssignStats& stats,
                                 const std::string& what);

}  // namespace dd
}  // namespace grainlab
