/// \file MicropolarAssigners.hpp
/// \brief Closest-point projections P_D of the micropolar solver (Algorithm 5, step iv):
///        FixedMetricAssigner (one isotropic metric for all points, plain Euclidean search
///        in the coordinates x' = M^{1/2} x, y' = M^{-1/2} y) and ParameterFreeAssigner
///        (the exact closest point under the parameter-free metric of Eq. 6.9, certified
///        by the bound d_opt >= d_ref / r on candidates of the reference metric).
///        Both search any search::ClosestPointIndex built by spec string.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ddsolver/MicropolarData.hpp"
#include "ddsolver/MicropolarMetric.hpp"
#include "ddsolver/MicropolarState.hpp"
#include "search/ClosestPointIndex.hpp"

namespace grainlab {
namespace dd {

/// \brief Counters and timing of the last assign() call.
struct MicropolarAssignStats {
  int64_t queries = 0;
  int64_t changed = 0;         ///< material points whose data point changed
  int64_t candidates = 0;      ///< exact distances evaluated (summed over the queries)
  int64_t max_candidates = 0;  ///< largest candidate list of one query
  int rounds = 0;              ///< candidate-list doublings + 1 (parameter-free)
  bool certified = true;       ///< every answer certified exact (exact index kinds)
  double search_ms = 0;        ///< whole assign() call
};

/// \brief Shared part of the two assigners: the data, the metric and an index over the
///        data in reference-metric coordinates (float32).
class MicropolarIndexedAssigner : public MicropolarAssigner {
 public:
  MicropolarLayout layout() const override { return metric_.basis().layout(); }
  int64_t size() const override { return data_.n; }
  std::vector<double> data_point(int64_t id) const override;
  const MicropolarMetric& metric() const { return metric_; }
  const search::ClosestPointIndex& index() const { return *index_; }
  /// \brief Counters of the last assign().
  const MicropolarAssignStats& last_stats() const { return stats_; }
  /// \brief Wall time of the index build [ms].
  double build_ms() const { return build_ms_; }

 protected:
  /// \brief Validates the data (width, finite values, naming the row) and the metric
  ///        (its 2D family must be the solver's: plane-strain form of Eq. 6.10), builds
  ///        the index of kind `index_spec`. `data` must outlive the assigner.
  MicropolarIndexedAssigner(const MicropolarDataPoints& data, const MicropolarMetricOptions& metric,
                            const std::string& index_spec, bool warm_start);
  /// \brief Queries in index coordinates (float) and block coordinates (double, for the
  ///        exact distances); refuses a wrong size or a non-finite state naming the point.
  std::vector<float> make_queries(const std::vector<double>& states, std::vector<double>& blocks) const;
  /// \brief Block coordinates of data point id.
  void data_blocks(int64_t id, double* out) const { metric_.basis().coordinates(data_.point(id), out); }
  /// \brief Resize and check the output arrays of assign() for nq states.
  void prepare_outputs(int64_t nq, std::vector<int64_t>& ids, std::vector<MicropolarModuli>& metric,
                       std::vector<double>& distance) const;

  const MicropolarDataPoints& data_;
  MicropolarMetric metric_;
  std::unique_ptr<search::ClosestPointIndex> index_;
  bool warm_;
  double build_ms_ = 0;
  MicropolarAssignStats stats_;
};

/// \brief Closest point under the fixed (reference) metric; metric output = the reference
///        moduli for every point. Warm start from the previous ids as the Cauchy
///        DataAssigner does; the previous point is kept unless the new one is closer by a
///        relative 1e-9 (equidistant grid points never flip).
class FixedMetricAssigner final : public MicropolarIndexedAssigner {
 public:
  /// \brief `metric.bound_ratio` is ignored.
  FixedMetricAssigner(const MicropolarDataPoints& data, const MicropolarMetricOptions& metric,
                      const std::string& index_spec = "flat", bool warm_start = true);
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
  ParameterFreeAssigner(const MicropolarDataPoints& data, const MicropolarMetricOptions& metric,
                        const std::string& index_spec = "flat", bool warm_start = true,
                        int64_t initial_candidates = 16);
  void assign(const std::vector<double>& states, std::vector<int64_t>& ids,
              std::vector<MicropolarModuli>& metric, std::vector<double>& distance) override;
  std::string description() const override;

 private:
  int64_t initial_k_;
  std::vector<int64_t> start_k_;  ///< per material point: list length of the next call
  double data_sq_radius_ = 0;     ///< largest squared norm of a data point in index coordinates
};

}  // namespace dd
}  // namespace grainlab
